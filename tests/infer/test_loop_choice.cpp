// The loop choice (core/infer/loop_choice.h): the field of an extrusion is the input SDF averaged over
// the middle of its span, column by column in ModelVoxelizer's (u, v); a boundary's RMS distance to
// its zero level set is sub-voxel; between candidates fitted to a small round hole the circle wins
// (not the octagon or the D shape the pixel IoU cannot tell from it), and on a square hole the
// rectangle does (the rule does not make every small hole round).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/infer/fit_sketch.h"
#include "core/infer/loop_choice.h"
#include "core/sketch/geometry.h"
#include "core/sketch/rasterize.h"
#include "tests/model/model_fixtures.h"
#include "tests/infer/fine_cells.h"

namespace prismcad {
namespace {

using fixtures::library;

TEST(LoopChoice, FieldAveragesTheMiddleOfTheSpanInTheVoxelizersColumns) {
  Grid3f g(64, 64, 64, 0.0f);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) g(i, j, k) = float(i + 100 * j + 10000 * k);
  // Span [0, 64], a quarter trimmed at each end: slices 16..47, mean 31.5.
  auto z = extrusion_field(g, Axis::Z, 0, 64);
  ASSERT_TRUE(z);
  EXPECT_NEAR((*z)(3, 5), 3 + 500 + 10000 * 31.5, 1e-2);
  // Along x the column (u, v) is (y, z); along y it is (z, x).
  auto x = extrusion_field(g, Axis::X, 0, 64);
  ASSERT_TRUE(x);
  EXPECT_NEAR((*x)(3, 5), 31.5 + 300 + 50000, 1e-2);
  auto y = extrusion_field(g, Axis::Y, 0, 64);
  ASSERT_TRUE(y);
  EXPECT_NEAR((*y)(3, 5), 5 + 3150 + 30000, 1e-2);
  // A thin span keeps at least its middle slice: [10, 11] is slice 10.
  auto thin = extrusion_field(g, Axis::Z, 10, 11);
  ASSERT_TRUE(thin);
  EXPECT_NEAR((*thin)(0, 0), 100000, 1e-2);
  EXPECT_FALSE(extrusion_field(g, Axis::Z, 5, 5));
  EXPECT_FALSE(extrusion_field(Grid3f(64, 64, 32, 0.0f), Axis::Z, 0, 10));
}

TEST(LoopChoice, FineFieldIsTheSignedDistanceOfTheMajorityColumnsInVoxels) {
  // 256³: a z-cylinder of radius 3.5 voxels about (20, 30) between z = 8 and 24 voxels; along x a bar.
  const FineOccupancy fine =
      test::fine_cells(256, [](double x, double y, double z) { return std::hypot(x - 20, y - 30) < 3.5 && z > 8 && z < 24; });
  const double h = fine.cell();
  auto f = fine_extrusion_field(fine, Axis::Z, 8, 24);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->nu(), 256);
  EXPECT_DOUBLE_EQ(f->spacing(), h);
  // On the circle the field is within a fine cell of 0; inside and outside by the distance, in voxels.
  for (int a = 0; a < 16; ++a) {
    const double t = a * 0.3926990817;
    EXPECT_NEAR(sample_field(*f, {20 + 3.5 * std::cos(t), 30 + 3.5 * std::sin(t)}), 0.0, h);
  }
  EXPECT_NEAR(sample_field(*f, {20, 30}), -3.5, 2 * h);
  EXPECT_NEAR(sample_field(*f, {28.5, 30}), 5.0, 2 * h);
  // Along x the column (u, v) is (y, z): the cylinder's cells are in a minority over x in [0, 64].
  auto fx = fine_extrusion_field(fine, Axis::X, 0, 64);
  ASSERT_TRUE(fx);
  EXPECT_GT(sample_field(*fx, {30, 16}), 0.0);
  // Over x in [17, 23] (trimmed to its middle) the column at (y, z) = (30, 16) is inside.
  auto fx2 = fine_extrusion_field(fine, Axis::X, 17, 23);
  ASSERT_TRUE(fx2);
  EXPECT_LT(sample_field(*fx2, {30, 16}), 0.0);
  EXPECT_FALSE(fine_extrusion_field(FineOccupancy(), Axis::Z, 0, 10));
  EXPECT_FALSE(fine_extrusion_field(fine, Axis::Z, 5, 5));
}

/// A 64² field: distance to a disc of radius r about c (negative inside), or to an axis-aligned
/// square of half side r.
Grid2f disc_field(Vec2d c, double r, bool square) {
  Grid2f f(64, 64, 0.0f);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const Vec2d p{i + 0.5 - c.x, j + 0.5 - c.y};
      double d;
      if (square) {
        const double qx = std::abs(p.x) - r, qy = std::abs(p.y) - r;
        d = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0);
      } else {
        d = std::hypot(p.x, p.y) - r;
      }
      f(i, j) = float(d);
    }
  return f;
}

TEST(LoopChoice, BoundaryRmsIsSubVoxelOnTheTrueShape) {
  const Grid2f f = disc_field({30.3, 31.7}, 3.4, false);
  const Profile exact{{{Curve2::circle({30.3, 31.7}, 3.4)}}};
  const Profile off{{{Curve2::circle({30.3, 31.7}, 3.9)}}};
  EXPECT_LT(boundary_rms(exact, f), 0.03);
  EXPECT_NEAR(boundary_rms(off, f), 0.5, 0.05);
  // Residuals are clamped: a boundary far from the surface costs the clamp.
  const Profile far{{{Curve2::circle({30.3, 31.7}, 20)}}};
  EXPECT_NEAR(boundary_rms(far, f), LoopChoiceOptions().clamp, 1e-9);
}

/// The templates fitted by pixel IoU to the coarse mask (one pixel per voxel, as the input's optimal
/// profile gives it) of the field's inside, then scored by the boundary.
struct Scored {
  std::string name;
  double pixel_iou = 0;
  BoundaryScore score;
};
std::vector<Scored> fit_and_score(const Grid2f& field, const std::vector<std::string>& names) {
  Grid2u8 mask(64, 64, 0);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) mask(i, j) = field(i, j) < 0;
  RasterFrame frame;  // mask pixel (i, j) covers [i, i + 1] x [j, j + 1] of (u, v)
  frame.offset = {0, 0};
  frame.scale = 1.0;
  std::vector<Scored> out;
  for (const std::string& n : names) {
    const Sketch* t = library().find(n);
    EXPECT_NE(t, nullptr) << n;
    if (!t) continue;
    auto fit = fit_sketch(*t, mask, frame);
    EXPECT_TRUE(fit) << n;
    if (!fit) continue;
    Scored s;
    s.name = n;
    s.pixel_iou = fit->iou;
    s.score = score_boundary(fit->sketch, field);
    std::printf("%-10s pixel IoU %.3f  boundary RMS %.3f  cost %.3f\n", n.c_str(), s.pixel_iou, s.score.rms, s.score.cost);
    out.push_back(s);
  }
  return out;
}

std::string chosen(const std::vector<Scored>& s) {
  std::vector<BoundaryScore> b;
  for (const auto& x : s) b.push_back(x.score);
  const int k = choose_boundary(b);
  return k < 0 ? std::string() : s[size_t(k)].name;
}

TEST(LoopChoice, ASmallRoundHoleIsACircleAndASquareOneARectangle) {
  const std::vector<std::string> names = {"octagon", "d_shape", "double_d", "hexagon", "rectangle", "circle"};
  for (double r : {2.6, 3.4, 5.0}) {
    const auto round = fit_and_score(disc_field({30.3, 31.7}, r, false), names);
    EXPECT_EQ(chosen(round), "circle") << "radius " << r;
    const auto square = fit_and_score(disc_field({30.3, 31.7}, r, true), names);
    EXPECT_EQ(chosen(square), "rectangle") << "half side " << r;
  }
}

}  // namespace
}  // namespace prismcad
