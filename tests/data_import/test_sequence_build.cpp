// Building imported sequences into OCCT solids and canonical grids (core/cad/sequence_build.h): the
// repository's DeepCAD and Fusion 360 Gallery fixtures (tests/data/cad_json) against their analytic
// volumes, areas and boxes and their stored properties, hand-made sequences for extents and tilted
// frames, STEP round trip, voxelized target volume. The *External suite repeats the file checks on the
// real third-party samples when PRISMCAD_EXTERNAL_DATA names a folder holding them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/cad/sequence_build.h"
#include "core/cad/step_read.h"
#include "core/data/import_cad_json.h"
#include "core/voxel/occupancy.h"
#include "tests/common/external_data.h"

using namespace prismcad;

namespace {

const double kPi = 3.14159265358979323846;
using prismcad::testing::external_data_file;
using prismcad::testing::external_data_missing;

std::string fixture(const char* n) { return std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/" + n; }

// The third-party sample `rel` (under PRISMCAD_EXTERNAL_DATA), or GTEST_SKIP with the reason.
#define EXTERNAL_SAMPLE(var, rel)                                          \
  const std::string var = external_data_file(rel);                        \
  if (var.empty()) GTEST_SKIP() << external_data_missing(rel)

SequenceSolid build_file(const std::string& path, CadJsonFormat f, CadSequence* seq_out = nullptr) {
  auto seq = read_cad_json(path, f);
  EXPECT_TRUE(seq) << (seq ? "" : seq.error().message);
  if (!seq) return {};
  auto solid = build_sequence(*seq);
  EXPECT_TRUE(solid) << (solid ? "" : solid.error().message);
  if (!solid) return {};
  EXPECT_TRUE(solid->valid) << solid->failed_check;
  EXPECT_TRUE(solid->edges.closed()) << solid->edges.summary();
  if (seq_out) *seq_out = *seq;
  return *solid;
}

void expect_box(const Box3d& got, const Box3d& want, double tol) {
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(got.lo[a], want.lo[a], tol) << "axis " << a;
    EXPECT_NEAR(got.hi[a], want.hi[a], tol) << "axis " << a;
  }
}

Box3d scaled(const Box3d& b, double s) {
  Box3d o;
  o.add(b.lo * s);
  o.add(b.hi * s);
  return o;
}

// A square [0, w]² on `frame`, extruded with `extent` and distances d1, d2.
CadSequence square_sequence(const SketchFrame& frame, ExtentType extent, double d1, double d2, double w = 1.0) {
  SequenceLoop loop;
  const Vec2d c[4] = {{0, 0}, {w, 0}, {w, w}, {0, w}};
  for (int i = 0; i < 4; ++i) {
    ProfileCurve l;
    l.start = c[i];
    l.end = c[(i + 1) % 4];
    loop.curves.push_back(l);
  }
  loop.signed_area = w * w;
  SequenceProfile p;
  p.frame = frame;
  p.loops.push_back(loop);
  ExtrudeFeature f;
  f.name = "square";
  f.id = "sq";
  f.extent = extent;
  f.distance_one = d1;
  f.distance_two = d2;
  f.profiles.push_back(p);
  CadSequence s;
  s.source = "square";
  s.length_unit = "mm";
  s.mm_per_unit = 1.0;
  s.extrudes.push_back(f);
  return s;
}

}  // namespace

namespace {
Box3d box(Vec3d lo, Vec3d hi) {
  Box3d b;
  b.add(lo);
  b.add(hi);
  return b;
}
}  // namespace

TEST(SequenceBuild, FusionSymmetricBlockMatchesStoredProperties) {
  CadSequence seq;
  const SequenceSolid s = build_file(fixture("fusion_block_symmetric.json"), CadJsonFormat::Fusion360, &seq);
  ASSERT_TRUE(seq.reference.volume && seq.reference.area && seq.reference.bounding_box && seq.reference.face_count);
  // 4 x 3 x 2 cm: 24 cm³ = 24000 mm³, 52 cm² = 5200 mm²; y in [-15, 15] mm (3 cm in total, full length).
  EXPECT_NEAR(s.volume, 24000.0, 1e-6 * 24000.0);
  EXPECT_NEAR(s.area, 5200.0, 1e-6 * 5200.0);
  expect_box(s.bounds, box({0, -15, 0}, {40, 15, 20}), 1e-6);
  EXPECT_NEAR(s.volume, *seq.reference.volume * 1000.0, 1e-6 * s.volume);
  EXPECT_NEAR(s.area, *seq.reference.area * 100.0, 1e-6 * s.area);
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 10.0), 1e-6);
  EXPECT_EQ(s.face_count, *seq.reference.face_count);
  EXPECT_EQ(s.face_count, 6);
}

TEST(SequenceBuild, FusionBracketCutAndJoinMatchStoredProperties) {
  CadSequence seq;
  const SequenceSolid s = build_file(fixture("fusion_bracket.json"), CadJsonFormat::Fusion360, &seq);
  EXPECT_EQ(s.features_built, 3);
  // Plate 5.5 x 4 x 2 cm minus the bore (r = 1) and the 1.5 x 2 x 1 pocket, plus the 0.5 x 2 x 1 boss.
  EXPECT_NEAR(s.volume, (42 - 2 * kPi) * 1000.0, 1e-6 * s.volume);
  EXPECT_NEAR(s.area, (92 + 2 * kPi) * 100.0, 1e-6 * s.area);
  expect_box(s.bounds, box({0, 0, 0}, {60, 40, 20}), 1e-6);
  EXPECT_NEAR(s.volume, *seq.reference.volume * 1000.0, 1e-6 * s.volume);
  EXPECT_NEAR(s.area, *seq.reference.area * 100.0, 1e-6 * s.area);
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 10.0), 1e-6);
  EXPECT_EQ(s.face_count, *seq.reference.face_count);  // 17 after merging coplanar faces
  EXPECT_EQ(s.face_count, 17);
  EXPECT_EQ(s.solid_count, 1);
}

TEST(SequenceBuild, DeepCadBushingAnalyticVolumeAndBox) {
  CadSequence seq;
  const SequenceSolid s = build_file(fixture("deepcad_bushing.json"), CadJsonFormat::DeepCad, &seq);
  // Cylinder r = 0.014 over 0.030, flange ring 0.014..0.020 over 0.003, minus the blind bore r = 0.010 over 0.024.
  const double v = kPi * 0.014 * 0.014 * 0.030 + kPi * (0.020 * 0.020 - 0.014 * 0.014) * 0.003 - kPi * 0.010 * 0.010 * 0.024;
  EXPECT_NEAR(s.volume, v * 1e9, 1e-6 * s.volume);  // m³ -> mm³
  expect_box(s.bounds, box({-20, -20, 0}, {20, 20, 30}), 1e-6);
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 1000.0), 1e-6);
  EXPECT_EQ(s.solid_count, 1);
}

TEST(SequenceBuild, DeepCadLugArcsSymmetricExtrudesAndCut) {
  CadSequence seq;
  const SequenceSolid s = build_file(fixture("deepcad_lug.json"), CadJsonFormat::DeepCad, &seq);
  // Plate (z in [0, 0.01]): rectangle minus two half disks (the notch arcs bulge inward) plus two rings
  // 0.005..0.01; the rib triangle (base 0.016, height 0.024, half width 0.008 - z / 3) over |y| <= 0.005,
  // minus its part inside the plate; minus the symmetric cut |x| <= 0.002, z >= 0.014 of the rib's tip
  // (the horns left end at z = 0.018, where the half width is 0.002).
  const double plate = (0.04 * 0.04 - kPi * 0.01 * 0.01 + 2 * kPi * (0.01 * 0.01 - 0.005 * 0.005)) * 0.01;
  const double rib = 0.5 * 0.016 * 0.024 * 0.01, overlap = (0.016 * 0.01 - 0.01 * 0.01 / 3) * 0.01;
  const double cut = (0.004 * 0.004 + 0.5 * 0.004 * 0.006) * 0.01;
  EXPECT_NEAR(s.volume, (plate + rib - overlap - cut) * 1e9, 1e-6 * s.volume);
  expect_box(s.bounds, box({-30, -20, 0}, {30, 20, 18}), 1e-6);
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 1000.0), 1e-6);
  EXPECT_EQ(s.solid_count, 1);
}

TEST(SequenceBuild, DeepCadKeyholeArcGoesTheLongWay) {
  // The arc sweeps 4.996 rad over the top of the circle; the short way round would end the part at
  // y = -0.008 instead of 0.01.
  CadSequence seq;
  const SequenceSolid s = build_file(fixture("deepcad_keyhole.json"), CadJsonFormat::DeepCad, &seq);
  expect_box(s.bounds, box({-10, -20, -2}, {10, 10, 3}), 1e-6);
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 1000.0), 1e-6);
  const double area = kPi * 1e-4 - (1e-4 * std::acos(0.8) - 0.008 * 0.006) + 0.012 * 0.012;
  EXPECT_NEAR(s.volume, area * 0.005 * 1e9, 1e-6 * s.volume);
  EXPECT_NEAR(s.volume, seq.extrudes[0].profiles[0].loops[0].signed_area * 0.005 * 1e9, 1e-6 * s.volume);
  bool warned = false;
  for (const auto& w : s.warnings) warned = warned || w.find("'Extrude 1'") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(SequenceBuild, SymmetricTwoSidedAndTiltedExtents) {
  SketchFrame xy;
  auto two = build_sequence(square_sequence(xy, ExtentType::TwoSides, 2.0, 3.0));
  ASSERT_TRUE(two) << two.error().message;
  EXPECT_NEAR(two->volume, 5.0, 1e-9);
  EXPECT_NEAR(two->bounds.lo.z, -3.0, 1e-7);
  EXPECT_NEAR(two->bounds.hi.z, 2.0, 1e-7);
  auto sym = build_sequence(square_sequence(xy, ExtentType::Symmetric, -1.5, 0));
  ASSERT_TRUE(sym) << sym.error().message;
  EXPECT_NEAR(sym->volume, 3.0, 1e-9);
  EXPECT_NEAR(sym->bounds.lo.z, -1.5, 1e-7);
  EXPECT_NEAR(sym->bounds.hi.z, 1.5, 1e-7);
  auto neg = build_sequence(square_sequence(xy, ExtentType::OneSide, -2.0, 0));
  ASSERT_TRUE(neg) << neg.error().message;
  EXPECT_NEAR(neg->bounds.lo.z, -2.0, 1e-7);
  EXPECT_NEAR(neg->bounds.hi.z, 0.0, 1e-7);
  // A left-handed frame (normal = -(x × y)): the extrusion follows z_axis, the solid stays valid.
  SketchFrame left;
  left.z_axis = {0, 0, -1};
  auto lh = build_sequence(square_sequence(left, ExtentType::OneSide, 2.0, 0));
  ASSERT_TRUE(lh) << lh.error().message;
  EXPECT_TRUE(lh->valid) << lh->failed_check;
  EXPECT_NEAR(lh->volume, 2.0, 1e-9);
  EXPECT_NEAR(lh->bounds.lo.z, -2.0, 1e-7);
  EXPECT_NEAR(lh->bounds.hi.z, 0.0, 1e-7);
  // A tilted plane (normal (1, 0, 1)/sqrt 2): same volume, and the far corner where the frame puts it.
  SketchFrame tilted;
  const double r = std::sqrt(0.5);
  tilted.origin = {1, 2, 3};
  tilted.x_axis = {r, 0, -r};
  tilted.y_axis = {0, 1, 0};
  tilted.z_axis = {r, 0, r};
  auto t = build_sequence(square_sequence(tilted, ExtentType::OneSide, 2.0, 0));
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_TRUE(t->valid);
  EXPECT_NEAR(t->volume, 2.0, 1e-9);
  EXPECT_NEAR(t->bounds.hi.y, 3.0, 1e-7);
  EXPECT_NEAR(t->bounds.hi.x, 1 + r * 1 + r * 2, 1e-7);
}

TEST(SequenceBuild, CutWithoutBodyAndCutAwayEverythingAreErrors) {
  SketchFrame xy;
  CadSequence s = square_sequence(xy, ExtentType::OneSide, 1.0, 0);
  s.extrudes[0].operation = ExtrudeOperation::Cut;
  auto e = build_sequence(s);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("square: extrude 'square' (sq): cut with no body before it"), std::string::npos) << e.error().message;

  CadSequence all = square_sequence(xy, ExtentType::OneSide, 1.0, 0);
  ExtrudeFeature cut = square_sequence(xy, ExtentType::OneSide, 2.0, 0, 2.0).extrudes[0];
  cut.operation = ExtrudeOperation::Cut;
  all.extrudes.push_back(cut);
  auto gone = build_sequence(all);
  ASSERT_FALSE(gone);
  EXPECT_NE(gone.error().message.find("the result has no solid"), std::string::npos) << gone.error().message;
}

TEST(SequenceBuild, StepRoundTrip) {
  const SequenceSolid s = build_file(fixture("fusion_bracket.json"), CadJsonFormat::Fusion360);
  const std::string dir = ::testing::TempDir() + "/seq_step";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/bracket.step";
  ASSERT_TRUE(write_sequence_step(s, path));
  auto back = read_step(path);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_NEAR(back->volume, s.volume, 1e-6 * s.volume);
  EXPECT_EQ(back->face_count, s.face_count);
  std::filesystem::remove_all(dir);
}

namespace {
void expect_canonical_target(const std::string& path, CadJsonFormat fmt) {
  const SequenceSolid s = build_file(path, fmt);
  ImportGridOptions o;
  auto g = voxelize_sequence_solid(s, o);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->target.nx(), 64);
  EXPECT_EQ(g->input_sdf.origin(), (Vec3d{0, 0, 0}));
  EXPECT_EQ(g->input_sdf.spacing(), (Vec3d{1, 1, 1}));
  const double inside = inside_fraction(g->target) * 64.0 * 64 * 64;
  EXPECT_NEAR(inside / g->solid_volume_voxels, 1.0, 0.02) << path;
  // Longest side spans 60 voxels: the solid's box maps into [2, 62].
  const Vec3d lo = g->transform.to_canonical(s.bounds.lo), hi = g->transform.to_canonical(s.bounds.hi);
  EXPECT_NEAR(std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}), 60.0, 1e-3);
  // Rounding removes material at convex edges only: the input shrinks, the target stays.
  o.round_radius_voxels = 2.0;
  auto r = voxelize_sequence_solid(s, o);
  ASSERT_TRUE(r) << r.error().message;
  const double rounded = inside_fraction(r->input_sdf) * 64.0 * 64 * 64;
  EXPECT_LT(rounded, inside);
  EXPECT_GT(rounded, 0.8 * inside);
  EXPECT_EQ(r->target.data()[0], g->target.data()[0]);
  EXPECT_NEAR(inside_fraction(r->target), inside_fraction(g->target), 1e-12);
}
}  // namespace

TEST(SequenceBuild, CanonicalTargetMatchesSolidVolume) {
  expect_canonical_target(fixture("fusion_bracket.json"), CadJsonFormat::Fusion360);
  expect_canonical_target(fixture("deepcad_lug.json"), CadJsonFormat::DeepCad);
}

// --- Optional: the real third-party samples (PRISMCAD_EXTERNAL_DATA) -------------------------------------

TEST(SequenceBuildExternal, FusionSingleSketchExtrudeMatchesStoredProperties) {
  EXTERNAL_SAMPLE(path, "fusion360/SingleSketchExtrude.json");
  CadSequence seq;
  const SequenceSolid s = build_file(path, CadJsonFormat::Fusion360, &seq);
  ASSERT_TRUE(seq.reference.volume && seq.reference.area && seq.reference.bounding_box);
  // Fusion stores cm: 12.5 cm³ = 12500 mm³, 40 cm² = 4000 mm².
  EXPECT_NEAR(s.volume, *seq.reference.volume * 1000.0, 1e-6 * s.volume);
  EXPECT_NEAR(s.area, *seq.reference.area * 100.0, 1e-6 * s.area);
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 10.0), 1e-6);
  EXPECT_EQ(s.face_count, *seq.reference.face_count);
}

TEST(SequenceBuildExternal, FusionHexagonCutAndJoinMatchStoredProperties) {
  EXTERNAL_SAMPLE(path, "fusion360/Hexagon.json");
  CadSequence seq;
  const SequenceSolid s = build_file(path, CadJsonFormat::Fusion360, &seq);
  EXPECT_EQ(s.features_built, 3);
  EXPECT_NEAR(s.volume, *seq.reference.volume * 1000.0, 1e-6 * s.volume);  // 20.648 cm³
  EXPECT_NEAR(s.area, *seq.reference.area * 100.0, 1e-6 * s.area);
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 10.0), 1e-6);
  EXPECT_EQ(s.face_count, *seq.reference.face_count);  // 19 after merging coplanar faces
  EXPECT_EQ(s.solid_count, 1);
}

TEST(SequenceBuildExternal, DeepCad00500129BushingAnalyticVolumeAndBox) {
  EXTERNAL_SAMPLE(path, "deepcad/00500129.json");
  CadSequence seq;
  const SequenceSolid s = build_file(path, CadJsonFormat::DeepCad, &seq);
  const double v = kPi * 0.0131 * 0.0131 * 0.025 + kPi * (0.019 * 0.019 - 0.0131 * 0.0131) * 0.002 - kPi * 0.0115 * 0.0115 * 0.023;
  EXPECT_NEAR(s.volume, v * 1e9, 1e-6 * s.volume);  // m³ -> mm³
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 1000.0), 1e-6);
}

TEST(SequenceBuildExternal, DeepCad00100030LugArcsSymmetricExtrudesAndCut) {
  EXTERNAL_SAMPLE(path, "deepcad/00100030.json");
  CadSequence seq;
  const SequenceSolid s = build_file(path, CadJsonFormat::DeepCad, &seq);
  // Plate (z in [0, 0.015]): rectangle minus two half disks (arcs bulge inward) plus two rings;
  // triangle in XZ extruded symmetrically over y in [-0.04, 0.04]; minus their overlap; minus the
  // symmetric cut of the triangle's top over |y| < 0.018.
  const double h = 0.05196152, z0 = 0.02196152;
  const double plate = 0.11 * 0.05 - kPi * 0.025 * 0.025 + 2 * kPi * (0.025 * 0.025 - 0.01 * 0.01);
  const double v = plate * 0.015 + 0.03 * h * 0.08 - 0.06 * (0.015 - 0.015 * 0.015 / (2 * h)) * 0.05 -
                   0.03 * (1 - z0 / h) * (h - z0) * 0.036;
  EXPECT_NEAR(s.volume, v * 1e9, 1e-5 * s.volume);
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 1000.0), 1e-3);
  EXPECT_EQ(s.solid_count, 1);
}

TEST(SequenceBuildExternal, DeepCad00100029BigArcGoesTheLongWay) {
  // 00100029: the arc of profile JIC sweeps 5.98 rad; the short way round the box would end at
  // y = -0.018 instead of the file's -0.0331.
  EXTERNAL_SAMPLE(path, "deepcad/00100029.json");
  CadSequence seq;
  const SequenceSolid s = build_file(path, CadJsonFormat::DeepCad, &seq);
  expect_box(s.bounds, scaled(*seq.reference.bounding_box, 1000.0), 1e-3);
  EXPECT_NEAR(s.volume, seq.extrudes[0].profiles[0].loops[0].signed_area * 0.00381 * 1e9, 1e-6 * s.volume);
  bool warned = false;
  for (const auto& w : s.warnings) warned = warned || w.find("'Extrude 2'") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(SequenceBuildExternal, HexagonStepRoundTrip) {
  EXTERNAL_SAMPLE(path, "fusion360/Hexagon.json");
  const SequenceSolid s = build_file(path, CadJsonFormat::Fusion360);
  const std::string dir = ::testing::TempDir() + "/seq_step_ext";
  std::filesystem::create_directories(dir);
  const std::string step = dir + "/hexagon.step";
  ASSERT_TRUE(write_sequence_step(s, step));
  auto back = read_step(step);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_NEAR(back->volume, s.volume, 1e-6 * s.volume);
  EXPECT_EQ(back->face_count, s.face_count);
  std::filesystem::remove_all(dir);
}

TEST(SequenceBuildExternal, CanonicalTargetMatchesSolidVolume) {
  EXTERNAL_SAMPLE(hexagon, "fusion360/Hexagon.json");
  EXTERNAL_SAMPLE(lug, "deepcad/00100030.json");
  expect_canonical_target(hexagon, CadJsonFormat::Fusion360);
  expect_canonical_target(lug, CadJsonFormat::DeepCad);
}
