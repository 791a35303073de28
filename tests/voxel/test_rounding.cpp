// Re-initialisation and the rounding augmentation: exactness on planes and spheres, the volume of a
// rounded cube against the analytic value, flat faces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/voxel/rounding.h"

using namespace prismcad;

namespace {

/// Exact signed distance to the box [lo, hi].
double box_sdf(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
  const Vec3d c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
  const Vec3d q{std::fabs(p.x - c.x) - e.x, std::fabs(p.y - c.y) - e.y, std::fabs(p.z - c.z) - e.z};
  const Vec3d qp{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
  return norm(qp) + std::min(std::max({q.x, q.y, q.z}), 0.0);
}

Grid3f cube_grid(int n, const Vec3d& lo, const Vec3d& hi) {
  Grid3f g(n, n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) g(i, j, k) = float(box_sdf(g.voxel_center(i, j, k), lo, hi));
  return g;
}

Grid3f sphere_grid(int n, const Vec3d& c, double r, double scale = 1.0) {
  Grid3f g(n, n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) g(i, j, k) = float(scale * (norm(g.voxel_center(i, j, k) - c) - r));
  return g;
}

}  // namespace

TEST(Redistance, PlanarFacesAreExactAtSubVoxelPositions) {
  const Vec3d lo{10.3, 12.7, 9.55}, hi{40.1, 33.2, 50.05};
  Grid3f g = cube_grid(60, lo, hi);
  // Scale the values (keeping the zero level set) so that redistance has work to do.
  Grid3f distorted = g;
  for (float& v : distorted.values()) v = v * 2.5f;
  Grid3f r = redistance(distorted);
  // Wherever the nearest surface point is on a face at least 1.5 voxels from its edges, the
  // distance must be exact (inside: the second-nearest face is 1.5 away; outside: only one face is
  // passed and the others are 1.5 away).
  double worst = 0;
  int checked = 0;
  const Vec3d c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j)
      for (int k = 0; k < 60; ++k) {
        const Vec3d p = g.voxel_center(i, j, k);
        double q[3] = {std::fabs(p.x - c.x) - e.x, std::fabs(p.y - c.y) - e.y, std::fabs(p.z - c.z) - e.z};
        std::sort(q, q + 3);  // q[2] is the face the point is nearest to (or beyond)
        if (q[1] > -1.5) continue;
        ++checked;
        worst = std::max(worst, double(std::fabs(r(i, j, k) - g(i, j, k))));
      }
  EXPECT_GT(checked, 90000);
  EXPECT_LT(worst, 5e-3);
}

TEST(Redistance, SphereIsAccurateAndSignsAreKept) {
  const Vec3d c{31.3, 30.8, 32.45};
  const double rad = 17.2;
  Grid3f exact = sphere_grid(64, c, rad);
  Grid3f scaled = sphere_grid(64, c, rad, 3.0);  // |grad| = 3
  Grid3f r = redistance(scaled);
  double worst = 0, worst_near = 0;
  for (size_t i = 0; i < exact.size(); ++i) {
    ASSERT_EQ(r[i] < 0, scaled[i] < 0);
    const double e = std::fabs(r[i] - exact[i]);
    worst = std::max(worst, e);
    if (std::fabs(exact[i]) < 3) worst_near = std::max(worst_near, e);
  }
  EXPECT_LT(worst_near, 0.1);
  EXPECT_LT(worst, 0.15);
}

TEST(Redistance, AnisotropicSpacingUsesWorldUnits) {
  Grid3f g(40, 20, 30);
  g.set_spacing({0.5, 1.0, 0.75});
  const Vec3d c{10.1, 9.7, 11.2};
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 30; ++k) g(i, j, k) = float(2.0 * (norm(g.voxel_center(i, j, k) - c) - 6.3));
  Grid3f r = redistance(g);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 30; ++k)
        ASSERT_NEAR(r(i, j, k), norm(g.voxel_center(i, j, k) - c) - 6.3, 0.12) << i << " " << j << " " << k;
}

TEST(Redistance, NoSignChangeReturnsTheInput) {
  Grid3f g(4, 4, 4, 2.0f);
  g[5] = 7.f;
  EXPECT_EQ(redistance(g).values(), g.values());
}

TEST(RoundSdf, ZeroRadiusReturnsTheInput) {
  Grid3f g = cube_grid(32, {8.2, 8.2, 8.2}, {24.1, 24.1, 24.1});
  EXPECT_EQ(round_sdf(g, 0.0).values(), g.values());
}

TEST(RoundSdf, CubeVolumeMatchesTheAnalyticOpening) {
  const int n = 64;
  const double s = 44.0;
  const Vec3d lo{10.3, 9.8, 10.05}, hi = lo + Vec3d(s, s, s);
  Grid3f cube = cube_grid(n, lo, hi);
  EXPECT_NEAR(sdf_volume(cube), s * s * s, 0.002 * s * s * s);
  for (double r : {1.6, 3.7, 5.8, 8.0}) {
    Grid3f rounded = round_sdf(cube, r);
    const double a = s - 2 * r;
    const double pi = 3.14159265358979323846;
    const double expect = a * a * a + 6 * a * a * r + 3 * pi * a * r * r + 4 * pi * r * r * r / 3;
    const double got = sdf_volume(rounded);
    EXPECT_NEAR(got, expect, 0.02 * expect) << "r = " << r;
    // Faces stay flat: near the middle of each face the distance is unchanged.
    const int mid = int((lo.y + s / 2));
    double worst = 0;
    for (int i = 0; i < n; ++i)
      for (int dj = -3; dj <= 3; ++dj)
        for (int dk = -3; dk <= 3; ++dk) {
          const int j = mid + dj, k = mid + dk;
          if (std::fabs(cube(i, j, k)) > 4) continue;
          worst = std::max(worst, double(std::fabs(rounded(i, j, k) - cube(i, j, k))));
        }
    EXPECT_LT(worst, 0.01) << "r = " << r;
    // Everywhere: compare with the exact signed distance of the rounded box (the inner box of side a,
    // dilated by r). The eroded box has sharp edges and corners at sub-voxel positions.
    double max_err = 0, sum_err = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Vec3d p = rounded.voxel_center(i, j, k);
          const double e = std::fabs(rounded(i, j, k) - (box_sdf(p, lo + Vec3d(r, r, r), hi - Vec3d(r, r, r)) - r));
          max_err = std::max(max_err, e);
          sum_err += e;
        }
    EXPECT_LT(max_err, 0.3) << "r = " << r;
    EXPECT_LT(sum_err / rounded.size(), 0.01) << "r = " << r;
    std::printf("r = %.1f: volume error %.2f%%, max |error| %.3f, mean |error| %.4f voxels\n", r,
                100 * (got - expect) / expect, max_err, sum_err / rounded.size());
  }
}

TEST(RoundSdf, ThinPartVanishes) {
  // A slab 2 voxels thick is removed by an opening with r = 3.
  Grid3f g(16, 16, 16);
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j)
      for (int k = 0; k < 16; ++k) g(i, j, k) = float(std::fabs(g.voxel_center(i, j, k).z - 8.0) - 1.0);
  Grid3f r = round_sdf(g, 3.0);
  for (float v : r.values()) EXPECT_GE(v, 0.f);
}

TEST(SdfVolume, SphereVolume) {
  const double rad = 15.3;
  Grid3f g = sphere_grid(48, {24.2, 23.9, 24.0}, rad);
  const double v = 4.0 / 3.0 * 3.14159265358979323846 * rad * rad * rad;
  EXPECT_NEAR(sdf_volume(g), v, 0.003 * v);
}

TEST(Redistance, ConcaveEdgesOfAnLShapeOutside) {
  // An L of two boxes: outside, the distance to the union is the smaller of the two box distances
  // (exact), including the concave edge along z where the two boxes meet. The input is that exact
  // distance (scaled inputs lose the outer corners: no kinked crossings there to combine).
  const Vec3d a_lo{8.2, 8.7, 12.1}, a_hi{55.3, 20.4, 50.6}, b_lo{8.2, 8.7, 12.1}, b_hi{19.9, 54.1, 50.6};
  Grid3f g(64, 64, 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const Vec3d p = g.voxel_center(i, j, k);
        g(i, j, k) = float(std::min(box_sdf(p, a_lo, a_hi), box_sdf(p, b_lo, b_hi)));
      }
  Grid3f r = redistance(g);
  double worst = 0, sum = 0;
  int outside = 0;
  for (size_t i = 0; i < g.size(); ++i) {
    ASSERT_EQ(r[i] < 0, g[i] < 0);
    if (g[i] <= 0) continue;
    ++outside;
    const double e = std::fabs(r[i] - g[i]);
    worst = std::max(worst, e);
    sum += e;
  }
  EXPECT_GT(outside, 150000);
  EXPECT_LT(worst, 0.25);
  EXPECT_LT(sum / outside, 0.01);
  std::printf("L outside: max |error| %.4f, mean %.5f voxels\n", worst, sum / outside);
}
