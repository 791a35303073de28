// The cylinders of a signed distance grid (core/voxel/sdf_cylinders.h): a plate with a hole and a
// round end, sharp and rounded by the paper's opening; the rounding's own corner arcs are dropped.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/voxel/rounding.h"
#include "core/voxel/sdf_cylinders.h"

using namespace prismcad;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A plate along z from 26 to 36: x from 10 to 42 with a round end of radius 12 about (42, 30) (so y
// from 18 to 42), a hole of radius 4.5 about (22, 30) and one of radius 2.5 about (42, 30). The
// signed distance re-initialised from the CSG of them (exact on its zero set).
Grid3f plate() {
  Grid3f g(64, 64, 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double x = i + 0.5, y = j + 0.5, z = k + 0.5;
        const double box = std::max({10 - x, x - 42, 18 - y, y - 42});
        const double end = std::hypot(x - 42, y - 30) - 12;
        const double outline = x > 42 ? end : box;
        const double slab = std::max(26 - z, z - 36);
        const double hole1 = 4.5 - std::hypot(x - 22, y - 30), hole2 = 2.5 - std::hypot(x - 42, y - 30);
        g(i, j, k) = float(std::max({outline, slab, hole1, hole2}));
      }
  return redistance(g);
}

const AxisCylinder* find(const std::vector<AxisCylinder>& list, double a, double b, double r, int sign) {
  const AxisCylinder* best = nullptr;
  for (const AxisCylinder& c : list)
    if (c.sign == sign && std::hypot(c.a - a, c.b - b) < 0.5 && std::abs(c.radius - r) < 0.5) best = &c;
  return best;
}

}  // namespace

TEST(SdfCylinders, APlatesHolesAndRoundEndComeBackAtTheirCentresAndRadii) {
  const Grid3f g = plate();
  for (double rounding : {0.0, 1.6}) {
    SCOPED_TRACE("rounding " + std::to_string(rounding));
    const Grid3f in = rounding > 0 ? round_sdf(g, rounding) : g;
    const auto cyl = sdf_cylinders(in);
    // Nothing along x or y: the plate's faces there are planes.
    for (int ax : {0, 1})
      for (const AxisCylinder& c : cyl[size_t(ax)]) EXPECT_LT(c.radius * c.turn * (c.hi - c.lo), 2.0) << "axis " << ax;
    const AxisCylinder* h1 = find(cyl[2], 22, 30, 4.5, -1);
    const AxisCylinder* h2 = find(cyl[2], 42, 30, 2.5, -1);
    const AxisCylinder* end = find(cyl[2], 42, 30, 12, 1);
    ASSERT_TRUE(h1 && h2 && end);
    EXPECT_NEAR(h1->radius, 4.5, 0.06);
    EXPECT_NEAR(h1->a, 22, 0.06);
    EXPECT_NEAR(h1->b, 30, 0.06);
    EXPECT_NEAR(h1->turn, 2 * kPi, 0.05);
    EXPECT_NEAR(h2->radius, 2.5, 0.08);
    EXPECT_NEAR(h2->turn, 2 * kPi, 0.05);
    EXPECT_NEAR(end->radius, 12, 0.06);
    EXPECT_NEAR(end->turn, kPi, 0.15);
    // The extent: within the slab, the rounded rims excluded.
    EXPECT_GE(h1->lo, 26 - 1e-9);
    EXPECT_LE(h1->hi, 36 + 1e-9);
    EXPECT_GE(h1->hi - h1->lo, rounding > 0 ? 5.0 : 8.0);
    // The two square corners at x = 10: sharp (no arc a voxel round) or the rounding's (dropped).
    for (const AxisCylinder& c : cyl[2]) EXPECT_FALSE(c.sign > 0 && c.radius < 3) << c.a << " " << c.b << " r " << c.radius;
    // Nothing else of any size.
    EXPECT_EQ(cyl[2].size(), 3u);
  }
}

TEST(SdfCylinders, KeepingTheRoundingsArcsShowsThemAtItsRadius) {
  SdfCylinderOptions opt;
  opt.drop_rounding = false;
  opt.min_run_points = 0;
  const auto cyl = sdf_cylinders(round_sdf(plate(), 2.0), opt);
  int corners = 0;
  for (const AxisCylinder& c : cyl[2])
    if (c.sign > 0 && c.turn < 0.6 * kPi) {
      ++corners;
      EXPECT_NEAR(c.radius, 2.0, 0.2);
      EXPECT_NEAR(c.a, 12.0, 0.2);
    }
  EXPECT_EQ(corners, 2);
}

TEST(SdfCylinders, AGridWithoutASurfaceHasNone) {
  const Grid3f empty(64, 64, 64, 1.0f);
  for (const auto& list : sdf_cylinders(empty)) EXPECT_TRUE(list.empty());
  EXPECT_TRUE(sdf_cylinders(Grid3f()).at(0).empty());
}

// A plate whose four vertical edges a designer rounded (radius 3): along z only, so they are not the
// rounding's, sharp or rounded by 1.6 (whose own arcs, along x and y too, are dropped).
TEST(SdfCylinders, ADesignersFilletsAlongOneAxisAreKept) {
  Grid3f g(64, 64, 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double x = i + 0.5, y = j + 0.5, z = k + 0.5;
        // The rectangle [12, 52] x [16, 48] with corners of radius 3.
        const double qx = std::abs(x - 32) - (20 - 3), qy = std::abs(y - 32) - (16 - 3);
        const double rect = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0) - 3;
        g(i, j, k) = float(std::max(rect, std::max(24 - z, z - 34)));
      }
  g = redistance(g);
  for (double rounding : {0.0, 1.6}) {
    SCOPED_TRACE("rounding " + std::to_string(rounding));
    const auto cyl = sdf_cylinders(rounding > 0 ? round_sdf(g, rounding) : g);
    int fillets = 0;
    for (const AxisCylinder& c : cyl[2]) {
      EXPECT_EQ(c.sign, 1);
      // A radius of 3 voxels is measured within 6 %, its centre within 0.2 voxel; the runs stop where
      // the sampled normals blend the fillet into its edges, so the turn comes back short.
      EXPECT_NEAR(c.radius, 3.0, 0.18);
      EXPECT_NEAR(std::abs(c.a - 32), 17, 0.2);
      EXPECT_NEAR(std::abs(c.b - 32), 13, 0.2);
      EXPECT_NEAR(c.turn, kPi / 2, 0.36);
      ++fillets;
    }
    EXPECT_EQ(fillets, 4);
    EXPECT_TRUE(cyl[0].empty());
    EXPECT_TRUE(cyl[1].empty());
  }
}
