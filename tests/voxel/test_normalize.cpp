// Canonical normalisation: sub-voxel bounds, centring and scaling, extrapolation, the transform back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/voxel/normalize.h"
#include "core/voxel/rounding.h"

using namespace prismcad;

namespace {

double box_sdf(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
  const Vec3d c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
  const Vec3d q{std::fabs(p.x - c.x) - e.x, std::fabs(p.y - c.y) - e.y, std::fabs(p.z - c.z) - e.z};
  const Vec3d qp{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
  return norm(qp) + std::min(std::max({q.x, q.y, q.z}), 0.0);
}

Grid3f box_grid(const std::array<int, 3>& n, const Vec3d& origin, const Vec3d& spacing, const Vec3d& lo, const Vec3d& hi) {
  Grid3f g(n[0], n[1], n[2]);
  g.set_origin(origin);
  g.set_spacing(spacing);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) g(i, j, k) = float(box_sdf(g.voxel_center(i, j, k), lo, hi));
  return g;
}

}  // namespace

TEST(Normalize, InsideBoundsAreSubVoxel) {
  const Vec3d lo{-3.13, 2.07, 10.4}, hi{4.41, 5.93, 13.05};
  Grid3f g = box_grid({40, 30, 25}, {-5, 0, 9}, {0.25, 0.3, 0.2}, lo, hi);
  auto b = inside_bounds(g);
  ASSERT_TRUE(b) << b.error().message;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(b->lo[a], lo[a], 1e-4) << a;
    EXPECT_NEAR(b->hi[a], hi[a], 1e-4) << a;
  }
  Grid3f none(4, 4, 4, 1.f);
  auto e = inside_bounds(none);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("nothing inside"), std::string::npos);
}

TEST(Normalize, BoxIsCentredAndScaledWithItsTransform) {
  const Vec3d lo{-3.13, 2.07, 10.4}, hi{4.41, 5.93, 13.05};  // longest side x: 7.54
  Grid3f g = box_grid({100, 66, 50}, {-5, 0, 9.5}, {0.1, 0.11, 0.09}, lo, hi);
  auto c = to_canonical(g);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->sdf.dims(), (std::array<int, 3>{64, 64, 64}));
  EXPECT_EQ(c->sdf.origin(), Vec3d(0, 0, 0));
  EXPECT_EQ(c->sdf.spacing(), Vec3d(1, 1, 1));
  EXPECT_NEAR(c->transform.scale, 7.54 / 60.0, 1e-5);
  // The canonical box, mapped back, is the source box.
  const Vec3d clo = c->transform.to_canonical(lo), chi = c->transform.to_canonical(hi);
  EXPECT_NEAR(chi.x - clo.x, 60.0, 1e-3);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR((clo[a] + chi[a]) / 2, 32.0, 1e-3) << a;
  auto cb = inside_bounds(c->sdf);
  ASSERT_TRUE(cb);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(cb->lo[a], clo[a], 0.02) << a;
    EXPECT_NEAR(cb->hi[a], chi[a], 0.02) << a;
  }
  // Values are canonical distances to the box: exact where the nearest point is on a face; at the
  // box's edges and corners, which resampling blurs over a source voxel, within about half a voxel.
  double worst = 0, worst_face = 0, sum = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const Vec3d p = c->sdf.voxel_center(i, j, k);
        const double e = std::fabs(c->sdf(i, j, k) - box_sdf(p, clo, chi));
        worst = std::max(worst, e);
        sum += e;
        const Vec3d m = (clo + chi) * 0.5, h = (chi - clo) * 0.5;
        double q[3] = {std::fabs(p.x - m.x) - h.x, std::fabs(p.y - m.y) - h.y, std::fabs(p.z - m.z) - h.z};
        std::sort(q, q + 3);
        if (q[1] < -2) worst_face = std::max(worst_face, e);
      }
  EXPECT_LT(worst_face, 0.05);
  EXPECT_LT(worst, 0.6);
  EXPECT_LT(sum / c->sdf.size(), 0.06);
  // Margin option.
  NormalizeOptions o;
  o.margin = 6;
  o.resolution = 32;
  o.redistance = false;
  auto c2 = to_canonical(g, o);
  ASSERT_TRUE(c2);
  EXPECT_EQ(c2->sdf.nx(), 32);
  EXPECT_NEAR(c2->transform.scale, 7.54 / 20.0, 1e-5);
}

TEST(Normalize, SphereFromACoarseGridAndExtrapolationBeyondIt) {
  // A sphere that nearly fills its 24³ grid: the canonical grid reaches beyond the source.
  const Vec3d c{6.1, 5.9, 6.05};
  const double r = 5.5;
  Grid3f g(24, 24, 24);
  g.set_spacing(0.5);
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 24; ++j)
      for (int k = 0; k < 24; ++k) g(i, j, k) = float(norm(g.voxel_center(i, j, k) - c) - r);
  auto cg = to_canonical(g);
  ASSERT_TRUE(cg) << cg.error().message;
  const double cr = r / cg->transform.scale;
  EXPECT_NEAR(cr, 30.0, 0.05);
  const Vec3d cc = cg->transform.to_canonical(c);
  double worst = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double exact = norm(cg->sdf.voxel_center(i, j, k) - cc) - cr;
        if (std::fabs(exact) < 3) worst = std::max(worst, std::fabs(cg->sdf(i, j, k) - exact));
        ASSERT_EQ(cg->sdf(i, j, k) < 0, exact < -0.3 ? true : (exact > 0.3 ? false : cg->sdf(i, j, k) < 0));
      }
  EXPECT_LT(worst, 0.25);
  // Beyond the source grid the value grows with the distance outside.
  EXPECT_GT(sample_extrapolated(g, {-3, 6, 6}), sample_extrapolated(g, {-1, 6, 6}) + 1.9);
  EXPECT_NEAR(sample_extrapolated(g, {-3, 6, 6}) - sample_extrapolated(g, {0.25, 6, 6}), 3.25, 1e-6);
}

TEST(Normalize, ResampleAtTheSampleCentresIsTheIdentity) {
  Grid3f g = box_grid({9, 8, 7}, {1, 2, 3}, {0.5, 0.5, 0.5}, {2, 3, 4}, {4, 5, 5.5});
  Grid3f r = resample(g, g.dims(), g.origin(), g.spacing());
  for (size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(r[i], g[i], 1e-5);
}

TEST(Normalize, BackToTheInputFrame) {
  const Vec3d lo{-3.13, 2.07, 10.4}, hi{4.41, 5.93, 13.05};
  Grid3f g = box_grid({100, 66, 50}, {-5, 0, 9.5}, {0.1, 0.11, 0.09}, lo, hi);
  auto c = to_canonical(g);
  ASSERT_TRUE(c);
  Grid3f back = from_canonical(c->sdf, c->transform, g.dims(), g.origin(), g.spacing());
  double worst = 0;
  for (size_t i = 0; i < g.size(); ++i)
    if (std::fabs(g[i]) < 0.5) worst = std::max(worst, double(std::fabs(back[i] - g[i])));
  EXPECT_LT(worst, c->transform.scale);  // within one canonical voxel near the surface, corners included
  EXPECT_GT(worst, 0.0);
}

TEST(Normalize, ErrorsNameTheProblem) {
  Grid3f none(4, 4, 4, 1.f);
  auto e = to_canonical(none);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("nothing inside"), std::string::npos);
  Grid3f g = box_grid({8, 8, 8}, {0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 5, 5});
  NormalizeOptions o;
  o.margin = 40;
  auto m = to_canonical(g, o);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("margin"), std::string::npos);
  EXPECT_FALSE(to_canonical(Grid3f()));
}

TEST(CanonicalTransform, PointsDistancesInverseCompose) {
  CanonicalTransform t{{1, -2, 3}, 0.25};
  const Vec3d p{10, 20, 30};
  const Vec3d w = t.to_world(p);
  EXPECT_EQ(w, Vec3d(3.5, 3, 10.5));
  const Vec3d back = t.to_canonical(w);
  EXPECT_NEAR(norm(back - p), 0, 1e-12);
  EXPECT_DOUBLE_EQ(t.distance_to_world(4), 1.0);
  EXPECT_DOUBLE_EQ(t.distance_to_canonical(1), 4.0);
  const CanonicalTransform inv = t.inverse();
  EXPECT_NEAR(norm(inv.to_world(w) - p), 0, 1e-12);
  const CanonicalTransform id = t.compose(inv);
  EXPECT_NEAR(norm(id.to_world(w) - w), 0, 1e-12);
  EXPECT_NEAR(id.scale, 1.0, 1e-12);
}
