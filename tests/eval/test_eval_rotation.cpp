// The rotated evaluation's pieces (no network): seeded rotations, the box frame's symmetries and the
// angular error, a DeepCAD fixture loaded turned (aligned back, ground truth turned alike), the
// record fields and the table section; --align auto on a part whose file frame is not its own (the
// input made as prismcad reconstruct makes it, the fine input from its surface).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/eval/eval_inputs.h"
#include "core/eval/eval_rotation.h"
#include "core/eval/summary_table.h"
#include "core/mesh/mesh_io.h"
#include "core/voxel/occupancy.h"

using namespace prismcad;

namespace {

const std::string kLug = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/deepcad_lug.json";
const std::string kGrid = std::string(PRISMCAD_ASSETS_DIR) + "/samples/bracket.npy";

double orthonormality_error(const Mat3d& r) {
  const Mat3d p = r * r.transposed();
  double e = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) e = std::max(e, std::abs(p(a, b) - (a == b ? 1.0 : 0.0)));
  return e;
}

size_t inside(const Grid3u8& g) {
  size_t n = 0;
  for (uint8_t v : g.values()) n += v != 0;
  return n;
}

}  // namespace

TEST(EvalRotation, SeededRotationsAreProperDeterministicAndSpread) {
  const Mat3d a = seeded_rotation(1, "dir/part.json");
  EXPECT_LT(orthonormality_error(a), 1e-12);
  EXPECT_NEAR(a.determinant(), 1.0, 1e-12);
  EXPECT_EQ(a, seeded_rotation(1, "other/dir/part.json"));  // the file name, not the folder
  EXPECT_NE(a, seeded_rotation(2, "dir/part.json"));
  EXPECT_NE(a, seeded_rotation(1, "dir/part2.json"));
  // Uniform over SO(3): the mean of the rotated z axis is near 0 and the angles spread over [0, 180].
  Vec3d mean{0, 0, 0};
  double big = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Mat3d r = seeded_rotation(7, "p" + std::to_string(i));
    mean = mean + r.col(2) / double(n);
    big += rotation_angle(r) > 3.14159265358979 / 2;
  }
  EXPECT_LT(norm(mean), 0.06);
  // P(angle > 90°) = 1/2 + 2/π ≈ 0.818 for the uniform (Haar) measure.
  EXPECT_NEAR(big / n, 0.818, 0.03);
}

TEST(EvalRotation, FrameErrorIsModuloTheBoxSymmetries) {
  const auto& sym = box_symmetries();
  std::set<std::array<double, 9>> distinct;
  for (const Mat3d& s : sym) {
    EXPECT_NEAR(s.determinant(), 1.0, 0);
    distinct.insert(s.m);
  }
  EXPECT_EQ(distinct.size(), 24u);
  EXPECT_EQ(sym[0], Mat3d::identity());
  const Mat3d turn = seeded_rotation(3, "x");
  // Undoing the turn exactly, or up to any axis permutation with signs, is no error.
  for (const Mat3d& s : sym) EXPECT_NEAR(frame_error_degrees(s * turn.transposed(), turn), 0.0, 1e-9);
  // A frame off by 5 degrees about some axis is 5 degrees off, whatever symmetry it lands on.
  const Mat3d off = Mat3d::rotation({1, 2, -1}, 5.0 * 3.14159265358979323846 / 180);
  EXPECT_NEAR(frame_error_degrees(sym[7] * off * turn.transposed(), turn), 5.0, 1e-9);
  // 45 degrees about z is as far from the box frame as a turn about one axis can be.
  const Mat3d half = Mat3d::rotation({0, 0, 1}, 3.14159265358979323846 / 4);
  EXPECT_NEAR(frame_error_degrees(half, Mat3d::identity()), 45.0, 1e-9);
}

TEST(EvalRotation, TurnedDeepCadPartIsAlignedBackAndScoredTurned) {
  EvalJob plain{kLug, 0, true, std::nullopt};
  EvalJob turned{kLug, 0, true, 5};
  auto a = load_eval_input(plain);
  auto b = load_eval_input(turned);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  ASSERT_TRUE(b->rotation);
  EXPECT_EQ(*b->rotation, seeded_rotation(5, kLug));
  EXPECT_GT(rotation_angle(*b->rotation), 0.1);
  ASSERT_TRUE(b->align_error_degrees);
  EXPECT_LT(*b->align_error_degrees, 0.5);  // a CAD tessellation: the frame is found exactly
  EXPECT_TRUE(b->alignment.rotated);
  EXPECT_EQ(b->ground_truth, "solid");
  // The ground truth turned, not changed: the same volume, another box.
  EXPECT_NEAR(b->gt_solid.volume(), a->gt_solid.volume(), 1e-9 * a->gt_solid.volume());
  EXPECT_GT(norm((b->gt_solid.bounds().hi - b->gt_solid.bounds().lo) - (a->gt_solid.bounds().hi - a->gt_solid.bounds().lo)), 1e-3);
  // The canonical grids hold the same part back in a box frame: about the same inside voxels.
  const double na = double(inside(a->target)), nb = double(inside(b->target));
  EXPECT_NEAR(nb / na, 1.0, 0.05);
  // to_source takes the canonical grid onto the turned ground truth: the canonical centre of the part
  // lands at the centre of the turned solid's box.
  Box3d cb;
  for (int i = 0; i < b->target.nx(); ++i)
    for (int j = 0; j < b->target.ny(); ++j)
      for (int k = 0; k < b->target.nz(); ++k)
        if (b->target(i, j, k)) cb.add({i + 0.5, j + 0.5, k + 0.5});
  const Vec3d c = b->to_source.to_world(cb.center());
  const Box3d gb = b->gt_solid.bounds();
  EXPECT_LT(norm(c - gb.center()), 0.05 * norm(gb.hi - gb.lo));
  EXPECT_FALSE(a->rotation);
  EXPECT_FALSE(a->align_error_degrees);
}

TEST(EvalRotation, GridsAndSamplesHaveNothingToTurn) {
  auto g = load_eval_input(EvalJob{kGrid, 0, true, 1});
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("--rotate"), std::string::npos) << g.error().message;
  EXPECT_NE(g.error().message.find("bracket.npy"), std::string::npos);
}

TEST(EvalRotation, RecordFieldsRoundTripAndKeepTurnedLinesApart) {
  EvalRecord r;
  r.input = "a.json";
  r.rotate = 9;
  r.rotation = seeded_rotation(9, "a.json").m;
  r.align_error = 0.25;
  r.align_angle = 40.5;
  r.align_method = "normals";
  r.align_axes = 3;
  auto back = record_from_json_line(record_to_json_line(r));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->rotate, r.rotate);
  ASSERT_TRUE(back->rotation);
  for (size_t k = 0; k < 9; ++k) EXPECT_DOUBLE_EQ((*back->rotation)[k], (*r.rotation)[k]);
  EXPECT_DOUBLE_EQ(*back->align_error, 0.25);
  EXPECT_DOUBLE_EQ(*back->align_angle, 40.5);
  EXPECT_EQ(back->align_method, "normals");
  EXPECT_EQ(back->align_axes, 3);
  EXPECT_NE(record_key(r), record_key("a.json", 0));
  EXPECT_EQ(record_key(r), record_key("a.json", 0, 9));
  EvalRecord plain;
  plain.input = "a.json";
  auto p = record_from_json_line(record_to_json_line(plain));
  ASSERT_TRUE(p);
  EXPECT_FALSE(p->rotate);
  EXPECT_FALSE(p->rotation);
}

TEST(EvalRotation, TableComparesTurnedWithUnturnedLines) {
  std::vector<EvalRecord> recs;
  for (int i = 0; i < 4; ++i) {
    EvalRecord u;
    u.input = "p" + std::to_string(i) + ".json";
    u.source = "deepcad";
    u.ground_truth = "solid";
    u.valid = true;
    u.exact_iou = 0.9;
    u.gt_axis_aligned = true;
    EvalRecord t = u;
    t.rotate = 1;
    t.exact_iou = 0.8;
    t.valid = i != 3;  // one turned line failed: 0 in the mean
    t.align_error = double(i);
    t.align_axes = 3;
    recs.push_back(u);
    recs.push_back(t);
  }
  EXPECT_EQ(rotation_summary_markdown(std::vector<EvalRecord>(recs.begin(), recs.begin() + 1)), "");
  const std::string md = summary_markdown(recs);
  ASSERT_NE(md.find("Turned inputs"), std::string::npos) << md;
  // seed 1: 4 turned, 4 paired; turned mean (0.8 * 3 + 0) / 4 = 0.6, median 0.8; unturned 0.9, 0.9;
  // 4 box frames with errors 0, 1, 2, 3: median 1.5, p90 3, within 1°: 2 of 4.
  EXPECT_NE(md.find("| 1 | 4 | 4 | 0.600 | 0.800 | 0.900 | 0.900 | 4 | 1.50° | 3.00° | 50.0% |"), std::string::npos) << md;
  EXPECT_NE(md.find("| turned (--rotate) |"), std::string::npos);
  EXPECT_NE(md.find("| not turned |"), std::string::npos);
}

TEST(EvalAlign, AutoTurnsAPartIntoItsOwnFrameAndScoresItInItsPose) {
  // A 40 x 24 x 0.6 mm sheet (0.9 voxels at 64³: a thin part) turned 20 degrees about z in its file.
  // --align none voxelizes it as it lies (a staircase); --align auto turns it into its own frame, as
  // prismcad reconstruct does, gives it the fine input of its surface (with the exact faces) and maps
  // the canonical grid back onto the part's pose.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "prismcad_test_eval_align";
  std::filesystem::create_directories(dir);
  TriMesh m;
  for (int c = 0; c < 8; ++c) m.vertices.push_back({(c & 1) ? 40.0 : 0.0, (c & 2) ? 24.0 : 0.0, (c & 4) ? 0.6 : 0.0});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& f : q) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  const Mat3d turn = Mat3d::rotation({0, 0, 1}, 20.0 * 3.14159265358979323846 / 180);
  for (Vec3d& v : m.vertices) v = turn * v;
  const std::string path = (dir / "turned_sheet.stl").string();
  ASSERT_TRUE(write_mesh(path, m));
  EvalInputOptions none, autoalign;
  autoalign.align = AlignMode::Auto;
  auto a = load_eval_input(EvalJob{path, 0, true, std::nullopt}, none);
  auto b = load_eval_input(EvalJob{path, 0, true, std::nullopt}, autoalign);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_FALSE(a->alignment.rotated);
  EXPECT_TRUE(b->alignment.rotated);
  EXPECT_NEAR(b->alignment.angle_degrees, 20.0, 0.1);
  EXPECT_FALSE(b->rotation);  // not a rotated job
  ASSERT_TRUE(b->fine);
  EXPECT_TRUE(b->thin);
  // In its own frame the sheet's faces are axis faces: six of them, two per axis.
  size_t faces = 0;
  for (const auto& f : b->fine->faces) faces += f.size();
  EXPECT_EQ(faces, 6u);
  // to_source takes the canonical part back onto the turned one.
  Box3d cb;
  for (int i = 0; i < b->target.nx(); ++i)
    for (int j = 0; j < b->target.ny(); ++j)
      for (int k = 0; k < b->target.nz(); ++k)
        if (b->target(i, j, k)) cb.add({i + 0.5, j + 0.5, k + 0.5});
  const Vec3d centre = turn * Vec3d{20, 12, 0.3};
  EXPECT_LT(norm(b->to_source.to_world(cb.center()) - centre), 0.5);
  std::filesystem::remove_all(dir);
}
