// The fine input from grids (core/voxel/fine_grid.h): trilinear from a 64³ SDF (exact for a linear
// field, within the field's curvature for a sphere), a finer grid's own cells resampled into the
// canonical frame, the downsample, and the thin-part checks and grids.

#include <gtest/gtest.h>

#include <cmath>

#include "core/voxel/fine_grid.h"

using namespace prismcad;

namespace {

constexpr double kPi = 3.14159265358979323846;

template <class F>
Grid3f canonical_grid(F f) {
  Grid3f g(64, 64, 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) g(i, j, k) = float(f(g.voxel_center(i, j, k)));
  return g;
}

Vec3d centre(const FineOccupancy& f, int i, int j, int k) {
  const double h = f.cell();
  return {(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h};
}

}  // namespace

TEST(FineGrid, TrilinearIsExactForALinearField) {
  // The half space x + 0.5 y < 40.3 (a plane at an angle): trilinear interpolation of a linear field is
  // the field, so every cell centre between the outer sample centres is classified exactly.
  auto field = [](const Vec3d& p) { return (p.x + 0.5 * p.y - 40.3) / std::sqrt(1.25); };
  auto f = fine_from_sdf(canonical_grid(field), 256);
  ASSERT_TRUE(f) << f.error().message;
  long bad = 0, checked = 0;
  for (int i = 0; i < 256; ++i)
    for (int j = 0; j < 256; ++j)
      for (int k = 0; k < 256; k += 7) {
        const Vec3d c = centre(*f, i, j, k);
        if (c.x < 0.5 || c.x > 63.5 || c.y < 0.5 || c.y > 63.5 || c.z < 0.5 || c.z > 63.5) continue;  // beyond: extrapolated
        if (std::abs(field(c)) < 1e-4) continue;  // float samples
        ++checked;
        if (f->at(i, j, k) != (field(c) < 0) && bad++ < 3) ADD_FAILURE() << i << " " << j << " " << k << " field " << field(c);
      }
  EXPECT_GT(checked, 100000);
  EXPECT_EQ(bad, 0);
}

TEST(FineGrid, TrilinearSphereWithinItsCurvature) {
  const Vec3d o{31.7, 32.2, 32.9};
  const double r = 20.3;
  auto f = fine_from_sdf(canonical_grid([&](const Vec3d& p) { return norm(p - o) - r; }), 128);
  ASSERT_TRUE(f) << f.error().message;
  long bad = 0;
  for (int i = 0; i < 128; ++i)
    for (int j = 0; j < 128; ++j)
      for (int k = 0; k < 128; ++k) {
        const double d = norm(centre(*f, i, j, k) - o) - r;
        if (std::abs(d) > 0.05) bad += f->at(i, j, k) != (d < 0);  // the chord error of a voxel on r = 20
      }
  EXPECT_EQ(bad, 0);
  const double volume = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(double(f->count()) * std::pow(f->cell(), 3), volume, volume * 0.005);
}

TEST(FineGrid, FinerGridKeepsItsOwnCells) {
  // A 128³ occupancy-like grid (spacing 0.5 mm, origin (-8, 0, 4)): a slab 3 cells (1.5 mm) thick,
  // values +-0.25 mm so the surface lies half way between centres, on the cell faces. The canonical
  // frame maps canonical voxel c to world -8 + 0.5 c (x), so fine cells at 128 are the file's cells.
  Grid3f g(128, 128, 128, 0.25f);
  g.set_origin({-8, 0, 4});
  g.set_spacing(0.5);
  for (int i = 10; i < 118; ++i)
    for (int j = 20; j < 100; ++j)
      for (int k = 60; k < 63; ++k) g(i, j, k) = -0.25f;
  CanonicalTransform t;
  t.offset = {-8, 0, 4};
  t.scale = 1.0;  // canonical voxel = 1 mm = 2 cells of the file; fine 128 cells of 0.5 voxel = the file's cells
  auto f = fine_from_grid(g, t, 128);
  ASSERT_TRUE(f) << f.error().message;
  long bad = 0;
  for (int i = 0; i < 128; ++i)
    for (int j = 0; j < 128; ++j)
      for (int k = 0; k < 128; ++k) bad += f->at(i, j, k) != (g(i, j, k) < 0);
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(f->count(), 108L * 80 * 3);
  // Beyond the file's samples nothing is inside (the extrapolated value grows with the distance).
  t.offset = {-40, 0, 4};
  auto shifted = fine_from_grid(g, t, 128);
  ASSERT_TRUE(shifted);
  EXPECT_EQ(shifted->at(0, 50, 61), false);
}

TEST(FineGrid, DownsampleShares) {
  FineOccupancy f(256);
  f.set(4 * 10 + 1, 4 * 20 + 2, 4 * 30 + 3);  // one cell of voxel (10, 20, 30)
  Grid3u8 any = downsample_fine(f);
  EXPECT_EQ(any(10, 20, 30), 1);
  long inside = 0;
  for (uint8_t v : any.values()) inside += v;
  EXPECT_EQ(inside, 1);
  EXPECT_EQ(downsample_fine(f, 0.5)(10, 20, 30), 0);
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c) f.set(4 * 11 + a, 4 * 20 + b, 4 * 30 + c);
  EXPECT_EQ(downsample_fine(f, 1.0)(11, 20, 30), 1);
  EXPECT_EQ(downsample_fine(f, 1.0)(10, 20, 30), 0);
}

TEST(FineGrid, ThinSheetGetsAReadableGrid) {
  // A sheet 0.5 voxels thick at z in [31.75, 32.25], x, y in [4, 60]: at 64³ no sample centre is inside.
  auto sheet = [](const Vec3d& p) {
    return std::max({std::abs(p.z - 32.0) - 0.25, std::abs(p.x - 32.0) - 28.0, std::abs(p.y - 32.0) - 28.0});
  };
  const Grid3f sdf = canonical_grid(sheet);
  FineOccupancy f(256);
  for (int i = 0; i < 256; ++i)
    for (int j = 0; j < 256; ++j)
      for (int k = 0; k < 256; ++k)
        if (sheet(centre(f, i, j, k)) < 0) f.set(i, j, k);
  ASSERT_EQ(f.count(), 224L * 224 * 2);
  const ThinAssessment a = assess_thin(sdf, f);
  EXPECT_TRUE(a.thin);
  EXPECT_EQ(a.inside_voxels, 0);
  EXPECT_EQ(a.reason, "nothing is inside at 64³");
  EXPECT_NEAR(a.thinnest_extent, 0.5, 1e-12);
  EXPECT_NEAR(a.fine_volume, 56.0 * 56 * 0.5, 1e-9);
  for (ThinGrid mode : {ThinGrid::Downsample, ThinGrid::Offset, ThinGrid::Union}) {
    ThinPartOptions o;
    o.grid = mode;
    auto g = thin_part_grid(sdf, f, o);
    ASSERT_TRUE(g) << g.error().message;
    long inside = 0, outside_xy = 0;
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 64; ++j)
        for (int k = 0; k < 64; ++k) {
          const bool in = (*g)(i, j, k) < 0;
          inside += in;
          if (in && (k < 30 || k > 33)) ++outside_xy;
        }
    // The sheet's 56 x 56 voxels, one or two voxels thick (the sheet straddles z = 32), nothing far from it.
    EXPECT_GE(inside, 56L * 56) << thin_grid_name(mode);
    EXPECT_LE(inside, 58L * 58 * 2) << thin_grid_name(mode);
    EXPECT_EQ(outside_xy, 0) << thin_grid_name(mode);
  }
  // A part that the 64³ grid holds is not thin.
  const Grid3f block = canonical_grid([](const Vec3d& p) { return std::max({std::abs(p.x - 32) - 20, std::abs(p.y - 32) - 20, std::abs(p.z - 32) - 20}); });
  FineOccupancy fb(128);
  for (int i = 24; i < 104; ++i)
    for (int j = 24; j < 104; ++j)
      for (int k = 24; k < 104; ++k) fb.set(i, j, k);
  EXPECT_FALSE(assess_thin(block, fb).thin);
  EXPECT_FALSE(assess_thin(block, FineOccupancy{}).thin);
  EXPECT_FALSE(thin_part_grid(block, FineOccupancy(128)));  // nothing inside the fine input
}

TEST(FineGrid, UnionAddsOnlyTheLostWall) {
  // A block the 64³ grid holds (x, y, z in [10, 30]) and a fin 0.5 voxels thick that it lost (x in
  // [40, 40.5], y, z in [10, 30]): Union keeps the block's SDF as it was and adds the fin, one voxel
  // thick; Downsample thickens the block too.
  auto block = [](const Vec3d& p) { return std::max({std::abs(p.x - 20) - 10, std::abs(p.y - 20) - 10, std::abs(p.z - 20) - 10}); };
  auto fin = [](const Vec3d& p) { return std::max({std::abs(p.x - 40.25) - 0.25, std::abs(p.y - 20) - 10, std::abs(p.z - 20) - 10}); };
  const Grid3f sdf = canonical_grid([&](const Vec3d& p) { return std::min(block(p), fin(p)); });
  FineOccupancy f(256);
  for (int i = 0; i < 256; ++i)
    for (int j = 0; j < 256; ++j)
      for (int k = 0; k < 256; ++k) {
        const Vec3d c = centre(f, i, j, k);
        if (std::min(block(c), fin(c)) < 0) f.set(i, j, k);
      }
  ThinPartOptions o;
  o.grid = ThinGrid::Union;
  auto g = thin_part_grid(sdf, f, o);
  ASSERT_TRUE(g) << g.error().message;
  long block_changed = 0, fin_voxels = 0, elsewhere = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const bool in = (*g)(i, j, k) < 0;
        // The block: the same inside, and outside it the same distances (within reach of the fin's own).
        if (i < 36) block_changed += in != (sdf(i, j, k) < 0) || (!in && i < 33 && (*g)(i, j, k) != sdf(i, j, k));
        else if (i == 40) fin_voxels += in;
        else elsewhere += in;
      }
  EXPECT_EQ(block_changed, 0);
  EXPECT_EQ(fin_voxels, 20L * 20);
  EXPECT_EQ(elsewhere, 0);
}

TEST(FineGrid, ArgumentErrors) {
  const Grid3f g(64, 64, 64, 1.0f);
  EXPECT_FALSE(fine_from_sdf(g, 96));
  EXPECT_FALSE(fine_from_sdf(Grid3f{}, 128));
  EXPECT_TRUE(parse_thin_grid("offset"));
  EXPECT_FALSE(parse_thin_grid("thick"));
}
