#include <gtest/gtest.h>

#include <cmath>

#include "core/infer/profile_loops.h"
#include "core/recipe/assemble.h"

namespace prismcad {
namespace {

// A 128² profile in the recipe frame (origin 0.25, spacing 0.5): logits -1 inside, +1 outside.
template <typename F>
Grid2f profile_image(F inside) {
  Grid2f g(128, 128, 1.0f);
  for (int p = 0; p < 128; ++p) {
    for (int q = 0; q < 128; ++q) {
      const double u = 0.5 + 0.5 * p, v = 0.5 + 0.5 * q;  // pixel centre, voxel units
      if (inside(u, v)) g(p, q) = -1.0f;
    }
  }
  return g;
}

TEST(ProfileLoops, RectangleWithRoundHole) {
  Grid2f img = profile_image([](double u, double v) {
    const bool rect = u > 10.2 && u < 50.2 && v > 16.2 && v < 44.2;
    const bool hole = std::hypot(u - 30, v - 30) < 8;
    return rect && !hole;
  });
  auto loops = extract_profile_loops(img);
  ASSERT_TRUE(loops) << loops.error().message;
  ASSERT_EQ(loops->components, 1);
  ASSERT_EQ(loops->loops.size(), 2u);
  const ProfileLoop& outer = loops->loops[0];
  const ProfileLoop& hole = loops->loops[1];
  EXPECT_FALSE(outer.hole);
  EXPECT_TRUE(hole.hole);
  // The outer loop is the filled rectangle: 80 x 56 pixels.
  EXPECT_EQ(outer.pixels, 80 * 56);
  EXPECT_NEAR(hole.pixels, M_PI * 16 * 16, 40);
  // The query frame maps the loop's bounding box back to voxel units: the rectangle spans u in
  // [10, 50], so its longer side fills 120 query pixels of 40 / 120 voxel units.
  EXPECT_NEAR(outer.frame.scale, 40.0 / 120.0, 1e-9);
  const Vec2d lo = outer.frame.to_sketch({4, 0});
  EXPECT_NEAR(lo.x, 10.25, 1e-9);  // min corner of profile pixel 20
  // Query mask: the rectangle is 120 x 84 query pixels, SDF negative inside, positive outside.
  int inside = 0;
  for (uint8_t m : outer.query_mask.values()) inside += m;
  EXPECT_NEAR(inside, 120 * 84, 2 * (120 + 84));
  EXPECT_LT(outer.query_sdf(64, 64), 0.0f);
  EXPECT_GT(outer.query_sdf(1, 1), 0.0f);
  EXPECT_EQ(outer.query_sdf.nu(), 128);
  // The hole's query is a disc centred in its image.
  EXPECT_EQ(hole.query_mask(64, 64), 1);
  EXPECT_EQ(hole.query_mask(5, 5), 0);
  const Vec2d c = hole.frame.to_sketch({64, 64});
  EXPECT_NEAR(c.x, 30.0, 0.3);
  EXPECT_NEAR(c.y, 30.0, 0.3);
}

TEST(ProfileLoops, TwoBlobsAndSpecks) {
  Grid2f img = profile_image([](double u, double v) {
    const bool a = std::hypot(u - 15, v - 15) < 8;
    const bool b = u > 35.2 && u < 55.2 && v > 35.2 && v < 60.2;
    const bool speck = u > 40 && u < 41 && v > 5 && v < 6;  // 2 x 2 pixels
    return a || b || speck;
  });
  ProfileLoopOptions opt;
  opt.min_pixels = 5;
  auto loops = extract_profile_loops(img, opt);
  ASSERT_TRUE(loops) << loops.error().message;
  EXPECT_EQ(loops->components, 2);
  ASSERT_EQ(loops->loops.size(), 2u);
  EXPECT_FALSE(loops->loops[0].hole);
  EXPECT_FALSE(loops->loops[1].hole);
  EXPECT_EQ(loops->loops[1].pixels, 40 * 50);
  // With no speck threshold the speck is its own component.
  opt.min_pixels = 1;
  auto all = extract_profile_loops(img, opt);
  ASSERT_TRUE(all);
  EXPECT_EQ(all->components, 3);
}

TEST(ProfileLoops, OccupancyConventionAndConnectivity) {
  // Occupancy image (1 inside), two pixels touching diagonally.
  Grid2f img(16, 16, 0.0f);
  img(4, 4) = 1.0f;
  img(5, 5) = 1.0f;
  ProfileLoopOptions opt;
  opt.inside_below = false;
  opt.threshold = 0.5f;
  opt.min_pixels = 1;
  auto eight = extract_profile_loops(img, opt);
  ASSERT_TRUE(eight);
  EXPECT_EQ(eight->components, 1);
  opt.connectivity = 4;
  auto four = extract_profile_loops(img, opt);
  ASSERT_TRUE(four);
  EXPECT_EQ(four->components, 2);
  opt.connectivity = 6;
  EXPECT_FALSE(extract_profile_loops(img, opt));
}

TEST(ProfileLoops, NearestResampleMatchesArea) {
  Grid2f img = profile_image([](double u, double v) { return u > 20 && u < 40 && v > 20 && v < 30; });
  ProfileLoopOptions opt;
  opt.resample = LoopResample::Nearest;
  auto a = extract_profile_loops(img, opt);
  opt.resample = LoopResample::Area;
  auto b = extract_profile_loops(img, opt);
  ASSERT_TRUE(a && b);
  int diff = 0;
  for (size_t i = 0; i < a->loops[0].query_mask.size(); ++i) diff += a->loops[0].query_mask[i] != b->loops[0].query_mask[i];
  EXPECT_LT(diff, 2 * 128);
}

}  // namespace
}  // namespace prismcad
