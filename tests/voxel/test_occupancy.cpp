// Occupancy helpers.
#include <gtest/gtest.h>

#include "core/voxel/occupancy.h"

using namespace prismcad;

TEST(Occupancy, FromSdfFractionAndBounds) {
  Grid3f s(4, 5, 6, 1.f);
  s(1, 2, 3) = -0.5f;
  s(2, 4, 1) = -2.f;
  s(2, 4, 2) = 0.f;  // zero is outside
  s.set_spacing(0.5);
  Grid3u8 o = occupancy_from_sdf(s);
  EXPECT_EQ(o.spacing(), s.spacing());
  EXPECT_EQ(o(1, 2, 3), 1);
  EXPECT_EQ(o(2, 4, 2), 0);
  EXPECT_DOUBLE_EQ(inside_fraction(s), 2.0 / 120.0);
  EXPECT_DOUBLE_EQ(inside_fraction(o), 2.0 / 120.0);
  VoxelBox b = inside_voxel_bounds(o);
  EXPECT_FALSE(b.empty);
  EXPECT_EQ(b.lo, (std::array<int, 3>{1, 2, 1}));
  EXPECT_EQ(b.hi, (std::array<int, 3>{3, 5, 4}));
  VoxelBox bs = inside_voxel_bounds(s);
  EXPECT_EQ(bs.lo, b.lo);
  EXPECT_EQ(bs.hi, b.hi);
  EXPECT_TRUE(inside_voxel_bounds(Grid3u8(3, 3, 3, 0)).empty);
  EXPECT_EQ(inside_fraction(Grid3f()), 0.0);
}

TEST(Occupancy, Iou) {
  Grid3u8 a(4, 4, 4, 0), b(4, 4, 4, 0);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) a(i, j, k) = 1;  // 32 voxels
  for (int i = 1; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) b(i, j, k) = 7;  // 32 voxels, 16 shared
  auto iou = voxel_iou(a, b);
  ASSERT_TRUE(iou);
  EXPECT_DOUBLE_EQ(*iou, 16.0 / 48.0);
  EXPECT_DOUBLE_EQ(*voxel_iou(a, a), 1.0);
  EXPECT_DOUBLE_EQ(*voxel_iou(Grid3u8(2, 2, 2, 0), Grid3u8(2, 2, 2, 0)), 1.0);
  auto bad = voxel_iou(a, Grid3u8(4, 4, 5));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("different dims"), std::string::npos);
}
