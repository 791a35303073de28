#include "core/input/load_input.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "core/mesh/mesh_io.h"
#include "core/voxel/rounding.h"
#include "tests/common/external_data.h"

using namespace prismcad;
namespace fs = std::filesystem;

namespace {
const std::string kSample = std::string(PRISMCAD_ASSETS_DIR) + "/samples/bracket.npy";
// 180 x 150 x 20 mm with five through holes (tests/data/step/README.md).
const std::string kPlate = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/step/plate_holes.step";
// The CAx-IF plate of the same size (optional, third-party: tests/common/external_data.h).
const char* kThirdPartyPlate = "step/bug3883_xr2-ct-214_plate.stp";

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("prismcad_input_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(LoadInput, DetectsFormatsFromContentNotExtension) {
  auto d = temp_dir();
  // An .npy saved under a misleading extension is still read as .npy.
  fs::copy_file(kSample, d / "model.stl", fs::copy_options::overwrite_existing);
  auto f = detect_input_format((d / "model.stl").string());
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->name, "npy");
  EXPECT_EQ(f->kind, InputKind::VoxelGrid);
  auto s = detect_input_format(kPlate);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->kind, InputKind::Step);
}

TEST(LoadInput, VoxelGridKeepsItsFrame) {
  auto in = load_input(kSample);
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->kind, InputKind::VoxelGrid);
  EXPECT_EQ(in->sdf.nx(), 64);
  EXPECT_EQ(in->sdf.origin(), (Vec3d{0, 0, 0}));
  EXPECT_EQ(in->sdf.spacing(), (Vec3d{1, 1, 1}));
  EXPECT_TRUE(in->mesh.empty());
}

TEST(LoadInput, StepIsVoxelizedIntoTheCanonicalFrameInWorldUnits) {
  auto in = load_input(kPlate);
  ASSERT_TRUE(in) << in.error().message;
  ASSERT_TRUE(in->solid_volume);
  // The plate is 180 x 150 x 20 mm: its longest side spans 64 - 2 * 2 voxels.
  EXPECT_NEAR(in->sdf.spacing().x, 180.0 / 60.0, 1e-6);
  Box3d b = in->sdf.bounds();
  EXPECT_NEAR(b.center().x, 90.0, 1e-6);
  EXPECT_NEAR(b.center().z, 10.0, 1e-6);
  // The signed distance is in world units (mm): its sub-voxel volume matches the solid's.
  EXPECT_NEAR(*in->solid_volume / (540000.0 - 16000.0 * M_PI), 1.0, 1e-6);
  EXPECT_NEAR(sdf_volume(in->sdf) / *in->solid_volume, 1.0, 0.02);
  EXPECT_TRUE(in->warnings.empty()) << in->warnings.front();
}

TEST(LoadInput, ThirdPartyStepPlateIsVoxelizedInTheCanonicalFrame) {
  const std::string p = prismcad::testing::external_data_file(kThirdPartyPlate);
  if (p.empty()) GTEST_SKIP() << prismcad::testing::external_data_missing(kThirdPartyPlate);
  auto in = load_input(p);
  ASSERT_TRUE(in) << in.error().message;
  ASSERT_TRUE(in->solid_volume);
  EXPECT_NEAR(in->sdf.spacing().x, 180.0 / 60.0, 1e-6);
  EXPECT_NEAR(in->sdf.bounds().center().x, 90.0, 1e-6);
  EXPECT_NEAR(sdf_volume(in->sdf) / *in->solid_volume, 1.0, 0.02);
}

// Fusion 360's unset rendering methods: the solid loads, the skipped styling is a warning.
TEST(LoadInput, StepWithSkippedStylingLoadsWithAWarning) {
  auto in = load_input(std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/step/fusion_style_unset_rendering.step");
  ASSERT_TRUE(in) << in.error().message;
  ASSERT_TRUE(in->solid_volume);
  EXPECT_NEAR(*in->solid_volume / (60.0 * 40 * 10 - M_PI * 8 * 8 * 10), 1.0, 1e-6);
  ASSERT_EQ(in->warnings.size(), 1u);
  EXPECT_EQ(in->warnings[0].rfind("skipped 2 entities that no solid uses", 0), 0u) << in->warnings[0];
}

TEST(LoadInput, ExplicitBoundsGiveTheRequestedFrame) {
  InputOptions opt;
  Box3d box;
  box.add({-10, -10, -10});
  box.add({190, 190, 190});
  opt.bounds = box;
  opt.resolution = 40;
  auto in = load_input(kPlate, opt);
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->sdf.nx(), 40);
  EXPECT_NEAR(in->sdf.spacing().y, 5.0, 1e-9);
  EXPECT_NEAR(in->sdf.origin().z, -10.0, 1e-9);
}

TEST(LoadInput, AlignIsParsedFromAutoNoneAMatrixOrAxisAngle) {
  Mat3d r;
  ASSERT_TRUE(parse_align("auto", &r));
  EXPECT_EQ(*parse_align("AUTO", &r), AlignMode::Auto);
  EXPECT_EQ(*parse_align("none", &r), AlignMode::None);
  ASSERT_EQ(*parse_align("0,0,1,90", &r), AlignMode::Given);
  const Vec3d x = r * Vec3d{1, 0, 0};
  EXPECT_NEAR(x.x, 0, 1e-12);
  EXPECT_NEAR(x.y, 1, 1e-12);
  ASSERT_EQ(*parse_align("0 -1 0  1 0 0  0 0 1", &r), AlignMode::Given);
  EXPECT_NEAR((r * Vec3d{1, 0, 0}).y, 1, 1e-12);
  for (const char* bad : {"", "sideways", "1,0,0", "1,0,0,0,1,0,0,0,2", "1,0,0,0,1,0,0,0,-1", "0,0,0,30", "1,0,0,nan"}) {
    auto e = parse_align(bad, &r);
    ASSERT_FALSE(e) << bad;
    EXPECT_NE(e.error().message.find("--align"), std::string::npos);
  }
}

TEST(LoadInput, AlignAutoTurnsARotatedStepAndLeavesAnAlignedOneAlone) {
  // The plate is axis-aligned: Auto finds the identity and voxelizes as before, bit for bit.
  InputOptions io;
  io.align = AlignMode::Auto;
  auto a = load_input(kPlate, io);
  auto b = load_input(kPlate);
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(a->alignment.rotated);
  EXPECT_EQ(a->alignment.mode, AlignMode::Auto);
  EXPECT_GT(a->alignment.agreeing_share, 0.9);
  ASSERT_EQ(a->sdf.size(), b->sdf.size());
  EXPECT_TRUE(std::equal(a->sdf.data(), a->sdf.data() + a->sdf.size(), b->sdf.data()));
  EXPECT_TRUE(a->alignment.aligned_to_input().axis_aligned());
  // The same plate's mesh turned by 30° about (1, 2, 3): Auto turns it back, and the way back maps
  // the aligned grid's frame onto the input's pose.
  const Mat3d q = Mat3d::rotation({1, 2, 3}, 30 * M_PI / 180);
  TriMesh turned = a->mesh;
  const Vec3d c = mesh_bounds(turned).center();
  for (auto& v : turned.vertices) v = c + q * (v - c);
  const std::string path = (std::filesystem::temp_directory_path() / ("pc_align_" + std::to_string(::getpid()) + ".stl")).string();
  ASSERT_TRUE(write_mesh(path, turned));
  auto t = load_input(path, io);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_TRUE(t->alignment.rotated);
  EXPECT_NEAR(t->alignment.angle_degrees, 30, 0.05);
  // The voxelized part has the plate's extent again (180 x 150 x 20 mm): the grid is in the aligned frame.
  EXPECT_NEAR(t->sdf.spacing().x, 180.0 / 60.0, 0.01);
  EXPECT_NEAR(sdf_volume(t->sdf) / *b->solid_volume, 1.0, 0.02);
  const CanonicalTransform back = t->alignment.aligned_to_input();
  const Vec3d aligned = t->alignment.centre + t->alignment.rotation * (turned.vertices[0] - t->alignment.centre);
  EXPECT_NEAR(norm(back.to_world(aligned) - turned.vertices[0]), 0, 1e-9);
  // None leaves it turned (the staircase); explicit bounds ignore the alignment with a warning.
  auto none = load_input(path);
  ASSERT_TRUE(none);
  EXPECT_FALSE(none->alignment.rotated);
  io.bounds = b->sdf.bounds();
  auto inb = load_input(path, io);
  ASSERT_TRUE(inb);
  EXPECT_FALSE(inb->alignment.rotated);
  EXPECT_FALSE(inb->warnings.empty());
  // A given rotation turns the mesh by exactly that.
  InputOptions given;
  given.align = AlignMode::Given;
  given.rotation = q.transposed();
  auto g = load_input(path, given);
  ASSERT_TRUE(g);
  EXPECT_TRUE(g->alignment.rotated);
  EXPECT_NEAR(g->alignment.angle_degrees, 30, 1e-9);
  EXPECT_NEAR(sdf_volume(g->sdf) / *b->solid_volume, 1.0, 0.02);
  // Below min_align_degrees (0.1°) a frame is noise: found and said, but the mesh is not turned.
  TriMesh nudged = a->mesh;
  const Mat3d small = Mat3d::rotation({0, 1, 1}, 0.05 * M_PI / 180);
  for (auto& v : nudged.vertices) v = c + small * (v - c);
  ASSERT_TRUE(write_mesh(path, nudged));
  InputOptions automatic;
  automatic.align = AlignMode::Auto;
  auto s = load_input(path, automatic);
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->alignment.rotated);
  EXPECT_NEAR(s->alignment.angle_degrees, 0.05, 0.005);
  EXPECT_TRUE(s->alignment.aligned_to_input().axis_aligned());
  automatic.min_align_degrees = 0.01;  // the threshold decides
  auto s2 = load_input(path, automatic);
  ASSERT_TRUE(s2);
  EXPECT_TRUE(s2->alignment.rotated);
  std::filesystem::remove(path);
}

TEST(LoadInput, ErrorsNameTheFile) {
  auto d = temp_dir();
  auto empty = (d / "empty.npy").string();
  std::ofstream(empty).close();
  auto e = load_input(empty);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find(empty + ": the file is empty"), std::string::npos) << e.error().message;
  auto dir = load_input(d.string());
  ASSERT_FALSE(dir);
  EXPECT_NE(dir.error().message.find("is a directory"), std::string::npos);
}

TEST(LoadInput, WriteGridRoundTripsEveryFormatWithItsFrame) {
  auto in = load_input(kPlate);
  ASSERT_TRUE(in);
  auto d = temp_dir();
  for (const char* ext : {".npy", ".vti"}) {
    auto p = (d / (std::string("plate") + ext)).string();
    ASSERT_TRUE(write_grid(p, in->sdf)) << ext;
    auto back = load_input(p);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_NEAR(back->sdf.origin().x, in->sdf.origin().x, 1e-4) << ext;
    EXPECT_NEAR(back->sdf.spacing().x, in->sdf.spacing().x, 1e-6) << ext;
    EXPECT_EQ(back->sdf.values(), in->sdf.values()) << ext;
  }
  auto bad = write_grid((d / "x.txt").string(), in->sdf);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().kind, ErrorKind::Unsupported);
}

// --align on a voxel grid (InputOptions::align_grids): the frame is found on the grid's surface and the
// grid resampled into it; without align_grids a grid keeps its frame whatever `align` says.
TEST(LoadInput, GridAlignsOnlyWhenAskedAndThenResamplesIntoItsFrame) {
  // A grid of a part lying 25 degrees off (the turned L-bracket of the screenshot fixtures, voxelized
  // in its pose), written with its frame.
  const std::string stl = std::string(PRISMCAD_SOURCE_DIR) + "/tests/screenshots/data/turned_bracket.stl";
  auto posed = load_input(stl);
  ASSERT_TRUE(posed) << posed.error().message;
  const std::string npy = (std::filesystem::temp_directory_path() / "prismcad_turned_grid.npy").string();
  ASSERT_TRUE(write_grid(npy, posed->sdf));

  InputOptions io;
  io.align = AlignMode::Auto;
  auto kept = load_input(npy, io);
  ASSERT_TRUE(kept) << kept.error().message;
  EXPECT_FALSE(kept->alignment.rotated);
  EXPECT_EQ(kept->sdf.dims(), posed->sdf.dims());

  io.align_grids = true;
  auto turned = load_input(npy, io);
  ASSERT_TRUE(turned) << turned.error().message;
  const InputAlignment& al = turned->alignment;
  EXPECT_EQ(al.mode, AlignMode::Auto);
  ASSERT_TRUE(al.rotated);
  EXPECT_NEAR(al.angle_degrees, 25.0, 1.5);  // from a voxel surface: within a degree or so
  EXPECT_TRUE(turned->sdf.isotropic());
  EXPECT_DOUBLE_EQ(turned->sdf.spacing().x, posed->sdf.spacing().x);
  // The same part, in its own box: about the same inside volume, and a tight box of 40 x 24 x 16.
  auto inside_volume = [](const Grid3f& g) {
    size_t n = 0;
    for (float v : g.values()) n += v < 0;
    return double(n) * g.spacing().x * g.spacing().y * g.spacing().z;
  };
  EXPECT_NEAR(inside_volume(turned->sdf) / inside_volume(posed->sdf), 1.0, 0.03);
  Box3d box;
  for (int i = 0; i < turned->sdf.nx(); ++i)
    for (int j = 0; j < turned->sdf.ny(); ++j)
      for (int k = 0; k < turned->sdf.nz(); ++k)
        if (turned->sdf(i, j, k) < 0) box.add(turned->sdf.voxel_center(i, j, k));
  double e[3] = {box.hi.x - box.lo.x, box.hi.y - box.lo.y, box.hi.z - box.lo.z};
  std::sort(e, e + 3);
  const double h = turned->sdf.spacing().x;
  EXPECT_NEAR(e[0], 16, 2 * h);
  EXPECT_NEAR(e[1], 24, 2 * h);
  EXPECT_NEAR(e[2], 40, 2 * h);
  // The way back: the aligned part's centroid (inside voxel centres) returns to the posed part's.
  auto centroid = [](const Grid3f& g) {
    Vec3d sum{0, 0, 0};
    double n = 0;
    for (int i = 0; i < g.nx(); ++i)
      for (int j = 0; j < g.ny(); ++j)
        for (int k = 0; k < g.nz(); ++k)
          if (g(i, j, k) < 0) sum = sum + g.voxel_center(i, j, k), n += 1;
    return sum / n;
  };
  const Vec3d back = input_transform(*turned, CanonicalTransform{}).to_world(centroid(turned->sdf));
  EXPECT_LT(norm(back - centroid(posed->sdf)), 0.5 * h);
  std::filesystem::remove(npy);
  std::filesystem::remove(npy + ".json");
}
