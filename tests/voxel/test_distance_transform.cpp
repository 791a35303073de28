// Distance transforms against brute force, and signed distance of a sphere from occupancy.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/voxel/distance_transform.h"
#include "core/voxel/feature_transform.h"

using namespace prismcad;

namespace {

Grid3u8 random_grid(std::mt19937& rng, int nx, int ny, int nz, double density) {
  Grid3u8 g(nx, ny, nz);
  std::bernoulli_distribution b(density);
  for (auto& v : g.values()) v = b(rng) ? 1 : 0;
  return g;
}

double brute3(const Grid3u8& g, int i, int j, int k) {
  double best = std::numeric_limits<double>::infinity();
  const Vec3d h = g.spacing();
  for (int a = 0; a < g.nx(); ++a)
    for (int b = 0; b < g.ny(); ++b)
      for (int c = 0; c < g.nz(); ++c)
        if (g(a, b, c)) {
          const double dx = (a - i) * h.x, dy = (b - j) * h.y, dz = (c - k) * h.z;
          best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
        }
  return best;
}

}  // namespace

TEST(DistanceTransform, Matches3DBruteForceOnRandomGrids) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    std::uniform_int_distribution<int> dim(1, 9);
    Grid3u8 g = random_grid(rng, dim(rng), dim(rng), dim(rng), trial % 3 == 0 ? 0.02 : 0.15);
    if (trial % 2) g.set_spacing({0.7, 1.3, 2.1});
    Grid3<int32_t> ft;
    Grid3f d = distance_transform(g);
    Grid3f d2 = squared_distance_transform(g, &ft);
    for (int i = 0; i < g.nx(); ++i)
      for (int j = 0; j < g.ny(); ++j)
        for (int k = 0; k < g.nz(); ++k) {
          const double e = brute3(g, i, j, k);
          if (std::isinf(e)) {
            EXPECT_TRUE(std::isinf(d(i, j, k)));
            EXPECT_EQ(ft(i, j, k), -1);
            continue;
          }
          ASSERT_NEAR(d(i, j, k), e, 1e-4 * (1 + e)) << "trial " << trial << " at " << i << "," << j << "," << k;
          // The feature transform points at a feature at exactly that distance.
          const int32_t f = ft(i, j, k);
          ASSERT_GE(f, 0);
          ASSERT_TRUE(g[size_t(f)]);
          const int fi = f / (g.ny() * g.nz()), fj = (f / g.nz()) % g.ny(), fk = f % g.nz();
          const Vec3d h = g.spacing();
          const double dx = (fi - i) * h.x, dy = (fj - j) * h.y, dz = (fk - k) * h.z;
          EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), e, 1e-4 * (1 + e));
          EXPECT_NEAR(d2(i, j, k), e * e, 1e-4 * (1 + e * e));
        }
  }
}

TEST(DistanceTransform, Matches2DBruteForceOnRandomImages) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    std::uniform_int_distribution<int> dim(1, 20);
    Grid2u8 g(dim(rng), dim(rng));
    std::bernoulli_distribution b(trial % 4 == 0 ? 0.01 : 0.1);
    for (auto& v : g.values()) v = b(rng) ? 1 : 0;
    g.set_spacing(trial % 2 ? 0.37 : 1.0);
    Grid2f d = distance_transform(g);
    for (int i = 0; i < g.nu(); ++i)
      for (int j = 0; j < g.nv(); ++j) {
        double best = std::numeric_limits<double>::infinity();
        for (int a = 0; a < g.nu(); ++a)
          for (int c = 0; c < g.nv(); ++c)
            if (g(a, c)) best = std::min(best, g.spacing() * std::hypot(a - i, c - j));
        if (std::isinf(best)) {
          EXPECT_TRUE(std::isinf(d(i, j)));
        } else {
          ASSERT_NEAR(d(i, j), best, 1e-4 * (1 + best)) << "trial " << trial;
        }
      }
  }
}

TEST(DistanceTransform, EmptyGridIsFine) {
  Grid3u8 g;
  EXPECT_TRUE(distance_transform(g).empty());
  Grid3u8 none(3, 3, 3, 0);
  const Grid3f d = distance_transform(none);
  for (float v : d.values()) EXPECT_TRUE(std::isinf(v));
}

TEST(SignedDistanceFromOccupancy, SphereWithinHalfAVoxel) {
  for (double h : {1.0, 0.5}) {
    const int n = 40;
    const double r = h == 1.0 ? 13.3 : 7.3;
    Grid3u8 occ(n, n, n);
    occ.set_spacing(h);
    occ.set_origin({-n * h / 2, -n * h / 2, -n * h / 2});
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) occ(i, j, k) = norm(occ.voxel_center(i, j, k)) < r ? 1 : 0;
    Grid3f sdf = signed_distance_from_occupancy(occ);
    double worst = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const double exact = norm(occ.voxel_center(i, j, k)) - r;
          worst = std::max(worst, std::fabs(sdf(i, j, k) - exact));
          EXPECT_EQ(sdf(i, j, k) < 0, occ(i, j, k) != 0);
        }
    EXPECT_LE(worst, 0.5 * h + 1e-6) << "spacing " << h;
  }
}

TEST(SignedDistanceFromOccupancy, AxisAlignedSlabIsExactWithAnisotropicSpacing) {
  // Inside: x-index < 5. Surface half way between x centres 4 and 5, i.e. at x = 5 * hx.
  Grid3u8 occ(12, 6, 7);
  occ.set_spacing({0.5, 2.0, 3.0});
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 7; ++k) occ(i, j, k) = 1;
  Grid3f sdf = signed_distance_from_occupancy(occ);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(sdf(i, 3, 3), occ.voxel_center(i, 3, 3).x - 2.5, 1e-5);
}

TEST(SignedDistanceFromOccupancy, Disc2DWithinHalfAPixel) {
  const int n = 64;
  Grid2u8 occ(n, n);
  const double r = 20.5;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) occ(i, j) = std::hypot(i + 0.5 - 32, j + 0.5 - 32) < r ? 1 : 0;
  Grid2f sdf = signed_distance_from_occupancy(occ);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) EXPECT_NEAR(sdf(i, j), std::hypot(i + 0.5 - 32, j + 0.5 - 32) - r, 0.5 + 1e-6);
}
