// Round through holes of a fine occupancy (core/infer/through_holes.h): a plate at 256³ with a round
// hole, a square window, a blind hole and a hole too small to be one; which of them a model fills.
#include <gtest/gtest.h>

#include <cmath>

#include "core/infer/through_holes.h"

namespace prismcad {
namespace {

constexpr int kN = 256;  // 4 cells per canonical voxel

/// A plate: cells x in [xa, xb), y in [ya, yb), z in [za, zb).
void fill_box(FineOccupancy& f, int xa, int xb, int ya, int yb, int za, int zb, bool inside = true) {
  for (int i = xa; i < xb; ++i)
    for (int j = ya; j < yb; ++j)
      for (int k = za; k < zb; ++k) f.set(i, j, k, inside);
}
/// A round hole along z about cell centre (cx, cy), radius r cells, from za to zb.
void drill_z(FineOccupancy& f, double cx, double cy, double r, int za, int zb) {
  for (int i = 0; i < f.n; ++i)
    for (int j = 0; j < f.n; ++j) {
      const double dx = i + 0.5 - cx, dy = j + 0.5 - cy;
      if (dx * dx + dy * dy <= r * r)
        for (int k = za; k < zb; ++k) f.set(i, j, k, false);
    }
}

FineOccupancy plate() {
  FineOccupancy f(kN);
  fill_box(f, 20, 236, 40, 216, 100, 124);
  return f;
}

TEST(ThroughHoles, ProjectionAlongEachAxis) {
  FineOccupancy f(kN);
  fill_box(f, 10, 12, 20, 21, 200, 203);
  const auto px = fine_projection(f, 0), py = fine_projection(f, 1), pz = fine_projection(f, 2);
  long cx = 0, cy = 0, cz = 0;
  for (int a = 0; a < kN; ++a)
    for (int b = 0; b < kN; ++b) {
      cx += px[size_t(a * kN + b)];
      cy += py[size_t(a * kN + b)];
      cz += pz[size_t(a * kN + b)];
    }
  EXPECT_EQ(cx, 1 * 3);  // (y, z)
  EXPECT_EQ(cy, 2 * 3);  // (x, z)
  EXPECT_EQ(cz, 2 * 1);  // (x, y)
  EXPECT_TRUE(px[size_t(20 * kN + 201)]);
  EXPECT_TRUE(py[size_t(11 * kN + 202)]);
  EXPECT_TRUE(pz[size_t(10 * kN + 20)]);
  EXPECT_FALSE(pz[size_t(12 * kN + 20)]);
}

TEST(ThroughHoles, ARoundHoleIsFoundAndASquareWindowIsNot) {
  FineOccupancy f = plate();
  drill_z(f, 80, 100, 12, 100, 124);             // Ø6 voxels through
  fill_box(f, 150, 174, 90, 114, 100, 124, false);  // a 6 x 6 voxel square window through
  const std::vector<ThroughHole> holes = round_through_holes(f);
  ASSERT_EQ(holes.size(), 1u);
  EXPECT_EQ(holes[0].axis, 2);
  EXPECT_NEAR(holes[0].centre.x, 20.0, 0.05);  // 80 cells = 20 voxels
  EXPECT_NEAR(holes[0].centre.y, 25.0, 0.05);
  EXPECT_NEAR(holes[0].radius, 3.0, 0.1);
}

TEST(ThroughHoles, BlindAndTinyHolesAreNotThroughHoles) {
  FineOccupancy f = plate();
  drill_z(f, 80, 100, 12, 110, 124);  // stops 10 cells short of the bottom face
  drill_z(f, 180, 100, 1.5, 100, 124);  // radius 0.375 voxel, under min_radius
  EXPECT_TRUE(round_through_holes(f).empty());
  ThroughHoleOptions small;
  small.min_radius = 0.25;
  EXPECT_EQ(round_through_holes(f, small).size(), 1u);
}

TEST(ThroughHoles, AHoleAlongXInAWall) {
  FineOccupancy f(kN);
  fill_box(f, 60, 72, 40, 216, 40, 216);  // a wall 3 voxels thick along x
  for (int i = 60; i < 72; ++i)
    for (int j = 0; j < kN; ++j)
      for (int k = 0; k < kN; ++k) {
        const double dy = j + 0.5 - 128, dz = k + 0.5 - 128;
        if (dy * dy + dz * dz <= 16 * 16) f.set(i, j, k, false);
      }
  const std::vector<ThroughHole> holes = round_through_holes(f);
  ASSERT_EQ(holes.size(), 1u);
  EXPECT_EQ(holes[0].axis, 0);
  EXPECT_NEAR(holes[0].centre.x, 32.0, 0.05);
  EXPECT_NEAR(holes[0].centre.y, 32.0, 0.05);
  EXPECT_NEAR(holes[0].radius, 4.0, 0.1);
}

TEST(ThroughHoles, FilledHolesAreThoseTheModelCovers) {
  FineOccupancy input = plate();
  drill_z(input, 80, 100, 12, 100, 124);
  drill_z(input, 180, 100, 12, 100, 124);
  const std::vector<ThroughHole> holes = round_through_holes(input);
  ASSERT_EQ(holes.size(), 2u);
  // A model with the first hole only; a model with the first hole shifted by a third of its radius.
  FineOccupancy one = plate();
  drill_z(one, 80, 100, 12, 100, 124);
  const std::vector<int> filled = filled_holes(holes, one);
  ASSERT_EQ(filled.size(), 1u);
  EXPECT_NEAR(holes[size_t(filled[0])].centre.x, 45.0, 0.05);
  FineOccupancy shifted = plate();
  drill_z(shifted, 84, 100, 12, 100, 124);
  drill_z(shifted, 180, 100, 12, 100, 124);
  EXPECT_TRUE(filled_holes(holes, shifted).empty());
  EXPECT_EQ(filled_holes(holes, plate()).size(), 2u);
}

}  // namespace
}  // namespace prismcad
