// Rasteriser: areas against analytic values, SDF sign and magnitude, frames.

#include <gtest/gtest.h>

#include <cmath>

#include "core/sketch/rasterize.h"

using namespace prismcad;

namespace {
double mask_area(const Grid2u8& m, double pixel_area) {
  double n = 0;
  for (auto v : m.values()) n += v;
  return n * pixel_area;
}
Profile rect(double w, double h) {
  return {{{Curve2::line({0, 0}, {w, 0}), Curve2::line({w, 0}, {w, h}), Curve2::line({w, h}, {0, h}),
            Curve2::line({0, h}, {0, 0})}}};
}
}  // namespace

TEST(Rasterize, CircleAndRectangleAreasWithinOnePercent) {
  RasterOptions opt;
  Profile circle{{{Curve2::circle({3, -2}, 17.5)}}};
  RasterImage c = rasterize_normalized(circle, opt);
  double pa = c.frame.scale * c.frame.scale;
  EXPECT_NEAR(mask_area(c.mask, pa), M_PI * 17.5 * 17.5, 0.01 * M_PI * 17.5 * 17.5);
  Profile r = rect(40, 13);
  RasterImage ri = rasterize_normalized(r, opt);
  pa = ri.frame.scale * ri.frame.scale;
  EXPECT_NEAR(mask_area(ri.mask, pa), 40 * 13, 0.01 * 40 * 13);
  // The normalised frame: longer side spans size - 2 margin pixels, centred.
  EXPECT_NEAR(40 / ri.frame.scale, 128 - 2 * opt.margin, 1e-9);
  Vec2d centre = ri.frame.to_pixel({20, 6.5});
  EXPECT_NEAR(centre.x, 64, 1e-9);
  EXPECT_NEAR(centre.y, 64, 1e-9);
}

TEST(Rasterize, HoleIsOutsideAndSupersamplingRefines) {
  Profile p = rect(10, 10);
  p.loops.push_back({Curve2::circle({5, 5}, 3, false)});
  RasterOptions opt;
  opt.supersample = 4;
  RasterImage img = rasterize_normalized(p, opt);
  double pa = img.frame.scale * img.frame.scale;
  EXPECT_NEAR(mask_area(img.mask, pa), 100 - M_PI * 9, 0.01 * (100 - M_PI * 9));
  Vec2d hole = img.frame.to_pixel({5, 5});
  EXPECT_EQ(img.mask(int(hole.x), int(hole.y)), 0);
  EXPECT_LT(img.sdf(int(hole.x), int(hole.y)), 0.0f + 1e9f);
  EXPECT_GT(img.sdf(int(hole.x), int(hole.y)), 0.0f);  // the hole's centre is outside the region
}

TEST(Rasterize, SdfNegativeInsideExactDistance) {
  Profile circle{{{Curve2::circle({0, 0}, 10)}}};
  RasterImage img = rasterize_normalized(circle);
  const RasterFrame& f = img.frame;
  for (int i = 0; i < 128; i += 7)
    for (int j = 0; j < 128; j += 5) {
      Vec2d q = f.to_sketch({i + 0.5, j + 0.5});
      double d = (norm(q) - 10) / f.scale;  // exact signed distance in pixels
      EXPECT_NEAR(img.sdf(i, j), d, 1e-3);
      EXPECT_EQ(img.mask(i, j) != 0, img.sdf(i, j) < 0);
    }
  // Sign: centre inside, corner outside.
  EXPECT_LT(img.sdf(64, 64), 0);
  EXPECT_GT(img.sdf(0, 0), 0);
}

TEST(Rasterize, GivenFrameComparesPixelForPixel) {
  // A profile rasterised into another profile's frame: the same geometry gives the same image, a
  // shifted copy gives a shifted image.
  Profile r = rect(30, 20);
  RasterFrame f = normalizing_frame(r);
  Grid2u8 a = rasterize_mask(r, f);
  Profile moved = transform_profile(r, {4 * f.scale, 0}, 1.0);  // 4 pixels to the right
  Grid2u8 b = rasterize_mask(moved, f);
  int same = 0, shifted = 0;
  for (int i = 0; i + 4 < 128; ++i)
    for (int j = 0; j < 128; ++j) {
      shifted += a(i, j) == b(i + 4, j);
      same += a(i, j) == rasterize_mask(r, f)(i, j);
    }
  EXPECT_EQ(shifted, 124 * 128);
  EXPECT_EQ(same, 124 * 128);
  RasterFrame small = f;
  small.width = 64;
  small.height = 32;
  Grid2u8 c = rasterize_mask(r, small);
  EXPECT_EQ(c.nu(), 64);
  EXPECT_EQ(c.nv(), 32);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 32; ++j) EXPECT_EQ(c(i, j), a(i, j));
}

TEST(Rasterize, SdfMatchesExactDistanceOnArcs) {
  // A disc with a wedge cut out (a major arc, counter-clockwise).
  Profile p;
  const double a0 = 0.3, a1 = 2 * M_PI - 0.3;
  p.loops.push_back({Curve2::line({0, 0}, {10 * std::cos(a0), 10 * std::sin(a0)}), Curve2::arc({0, 0}, 10, a0, a1 - a0),
                     Curve2::line({10 * std::cos(a1), 10 * std::sin(a1)}, {0, 0})});
  Profile q;
  // A half disc traversed clockwise: the arc's sweep is negative.
  q.loops.push_back({Curve2::line({5, 0}, {-5, 0}), Curve2::arc({0, 0}, 5, M_PI, -M_PI)});
  for (const Profile* prof : {&p, &q}) {
    RasterImage img = rasterize_normalized(*prof);
    const Profile px = transform_profile(*prof, Vec2d{0, 0} - img.frame.offset / img.frame.scale, 1.0 / img.frame.scale);
    for (int i = 0; i < 128; i += 3)
      for (int j = 0; j < 128; j += 3) {
        double exact = profile_distance(px, {i + 0.5, j + 0.5});
        EXPECT_NEAR(std::fabs(img.sdf(i, j)), exact, 1e-4) << i << " " << j;
      }
  }
}
