// load_input's fine input (core/input/load_input.h): a 128³ .npy read with its own cells as the fine
// input, a sheet thinner than a voxel that reaches the canonical grid, the fine input in the aligned
// canonical frame of a turned STEP, and fine_resolution 0 as before.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <unistd.h>

#include "core/input/load_input.h"
#include "core/voxel/occupancy.h"

using namespace prismcad;
namespace fs = std::filesystem;

namespace {

const std::string kPlate = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/step/plate_holes.step";
const std::string kSheet = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/mesh/thin_sheet.stl";

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("prismcad_fine_input_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

long inside(const Grid3f& g) {
  long n = 0;
  for (float v : g.values()) n += v < 0;
  return n;
}

/// IoU of the fine input with the trilinear inside of the 64³ canonical grid at the same cells: the
/// two agree up to the 64³ grid's interpolation error when they are in the same frame.
double fine_vs_canonical_iou(const LoadedInput& in) {
  auto t = fine_from_sdf(in.canonical->sdf, in.fine->n);
  long both = 0, any = 0;
  for (size_t w = 0; w < t->bits.size(); ++w) {
    both += __builtin_popcountll(t->bits[w] & in.fine->bits[w]);
    any += __builtin_popcountll(t->bits[w] | in.fine->bits[w]);
  }
  return any ? double(both) / double(any) : 1.0;
}

/// A 128³ grid, spacing 0.5 mm, origin (-10, 5, 0), +-0.25 mm (the surface half way between centres),
/// inside on cells [i0, i1) x [j0, j1) x [k0, k1).
Grid3f block_grid(int i0, int i1, int j0, int j1, int k0, int k1) {
  Grid3f g(128, 128, 128, 0.25f);
  g.set_origin({-10, 5, 0});
  g.set_spacing(0.5);
  for (int i = i0; i < i1; ++i)
    for (int j = j0; j < j1; ++j)
      for (int k = k0; k < k1; ++k) g(i, j, k) = -0.25f;
  return g;
}

}  // namespace

TEST(FineInput, HighResolutionNpyIsReadWithItsOwnCells) {
  const fs::path path = temp_dir() / "block128.npy";
  // 60 x 40 x 20 mm (120 x 80 x 40 cells): 60 mm span 60 canonical voxels, so a cell is half a voxel.
  ASSERT_TRUE(write_grid(path.string(), block_grid(4, 124, 20, 100, 40, 80)));
  auto in = load_input(path.string());
  ASSERT_TRUE(in) << in.error().message;
  ASSERT_TRUE(in->canonical);
  ASSERT_TRUE(in->fine);
  EXPECT_EQ(in->fine->n, 256);
  EXPECT_FALSE(in->thin.thin);
  // The fine input is the file's block in the canonical frame: 60 x 40 x 20 voxels of 4³ cells each.
  EXPECT_NEAR(double(in->fine->count()), 240.0 * 160 * 80, 240.0 * 160 * 80 * 0.01);
  EXPECT_GT(fine_vs_canonical_iou(*in), 0.97);
  // Without a fine input: nothing made, and the canonical grid is the same one.
  InputOptions off;
  off.fine_resolution = 0;
  auto plain = load_input(path.string(), off);
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_FALSE(plain->canonical);
  EXPECT_FALSE(plain->fine);
  auto a = canonical_grid(*in), b = canonical_grid(*plain);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->sdf.values(), b->sdf.values());
  EXPECT_EQ(a->transform.scale, b->transform.scale);
}

TEST(FineInput, ThinHighResolutionGridGetsAGridFromItsCells) {
  const fs::path path = temp_dir() / "sheet128.npy";
  // 50 x 40 mm, one cell (0.5 mm, 0.6 canonical voxels) thick.
  ASSERT_TRUE(write_grid(path.string(), block_grid(10, 110, 20, 100, 63, 64)));
  auto in = load_input(path.string());
  ASSERT_TRUE(in) << in.error().message;
  ASSERT_TRUE(in->fine);
  EXPECT_TRUE(in->thin.thin);
  EXPECT_GT(inside(in->canonical->sdf), 60L * 48);
  EXPECT_GT(inside(in->sdf), 0);  // `sdf` is the thin part's grid in the file's units
  EXPECT_NEAR(in->thin.thinnest_extent, 0.5 * 60.0 / 50.0, 0.26);
}

TEST(FineInput, SheetThinnerThanAVoxelReachesTheCanonicalGrid) {
  // 100 x 60 x 0.8 mm: 0.48 canonical voxels thick, nothing inside at 64³.
  auto in = load_input(kSheet);
  ASSERT_TRUE(in) << in.error().message;
  ASSERT_TRUE(in->fine && in->canonical);
  EXPECT_TRUE(in->thin.thin);
  EXPECT_EQ(in->thin.reason, "nothing is inside at 64³");
  EXPECT_GT(in->fine->count(), 0);
  EXPECT_GE(inside(in->canonical->sdf), 60L * 36);
  // The fine input holds the sheet's volume: 4800 mm³ in canonical voxels³.
  const double s = in->canonical->transform.scale;
  EXPECT_NEAR(in->thin.fine_volume * s * s * s, 4800.0, 4800.0 * 0.25);  // 2 or 3 cells of 0.27 mm for 0.8 mm
  bool said = false;
  for (const auto& w : in->warnings) said = said || w.find("thin part") != std::string::npos;
  EXPECT_TRUE(said);
  InputOptions off;
  off.fine_resolution = 0;
  auto plain = load_input(kSheet, off);
  ASSERT_FALSE(plain);
  EXPECT_NE(plain.error().message.find("nothing inside"), std::string::npos);
}

TEST(FineInput, TurnedStepHasItsFineInputInTheAlignedFrame) {
  InputOptions io;
  io.align = AlignMode::Given;
  io.rotation = Mat3d::rotation({0, 0, 1}, 20.0 * 3.14159265358979323846 / 180.0);
  io.fine_resolution = 128;
  auto in = load_input(kPlate, io);
  ASSERT_TRUE(in) << in.error().message;
  ASSERT_TRUE(in->alignment.rotated);
  ASSERT_TRUE(in->fine);
  EXPECT_EQ(in->fine->n, 128);
  EXPECT_FALSE(in->thin.thin);
  EXPECT_GT(fine_vs_canonical_iou(*in), 0.95);
}
