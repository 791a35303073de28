// Benchmarks of the voxel tools (run by hand: build-voxel/bin/bench_voxel). Report the CPU column:
// the machine is shared, wall times are noisy.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "core/voxel/distance_transform.h"
#include "core/voxel/normalize.h"
#include "core/voxel/rounding.h"
#include "core/voxel/sdf_cylinders.h"

using namespace prismcad;

namespace {

Grid3u8 sphere_occupancy(int n, double r) {
  Grid3u8 g(n, n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) g(i, j, k) = norm(g.voxel_center(i, j, k) - Vec3d(n / 2.0, n / 2.0, n / 2.0)) < r;
  return g;
}

void BM_Edt3D_64(benchmark::State& st) {
  Grid3u8 g = sphere_occupancy(64, 20);
  for (auto _ : st) benchmark::DoNotOptimize(distance_transform(g));
}
BENCHMARK(BM_Edt3D_64)->Unit(benchmark::kMillisecond);

void BM_Edt2D_128(benchmark::State& st) {
  Grid2u8 g(128, 128);
  for (int i = 0; i < 128; ++i)
    for (int j = 0; j < 128; ++j) g(i, j) = std::hypot(i - 64.0, j - 64.0) < 40;
  for (auto _ : st) benchmark::DoNotOptimize(distance_transform(g));
}
BENCHMARK(BM_Edt2D_128)->Unit(benchmark::kMicrosecond);

void BM_SignedDistance_64(benchmark::State& st) {
  Grid3u8 g = sphere_occupancy(64, 20);
  for (auto _ : st) benchmark::DoNotOptimize(signed_distance_from_occupancy(g));
}
BENCHMARK(BM_SignedDistance_64)->Unit(benchmark::kMillisecond);

/// Exact signed distance of a box [12.3, 51.7] x [16.1, 47.9] x [20.4, 43.6] on 64³.
Grid3f box_sdf_64() {
  Grid3f g(64, 64, 64);
  const Vec3d lo{12.3, 16.1, 20.4}, hi{51.7, 47.9, 43.6};
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const Vec3d p = g.voxel_center(i, j, k), c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
        const Vec3d q{std::fabs(p.x - c.x) - e.x, std::fabs(p.y - c.y) - e.y, std::fabs(p.z - c.z) - e.z};
        const Vec3d qp{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
        g(i, j, k) = float(norm(qp) + std::min(std::max({q.x, q.y, q.z}), 0.0));
      }
  return g;
}

void BM_Redistance_64(benchmark::State& st) {
  Grid3f g = box_sdf_64();
  for (auto _ : st) benchmark::DoNotOptimize(redistance(g));
}
BENCHMARK(BM_Redistance_64)->Unit(benchmark::kMillisecond);

/// The redistance inside round_sdf: the cube of tests/voxel/test_rounding.cpp offset inward by 3.7.
void BM_Redistance_64_RoundedCubeStage(benchmark::State& st) {
  Grid3f g(64, 64, 64);
  const double s = 44.0, r = 3.7;
  const Vec3d lo{10.3, 9.8, 10.05}, hi = lo + Vec3d(s, s, s), c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const Vec3d p = g.voxel_center(i, j, k);
        const Vec3d q{std::fabs(p.x - c.x) - e.x, std::fabs(p.y - c.y) - e.y, std::fabs(p.z - c.z) - e.z};
        const Vec3d qp{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
        g(i, j, k) = float(norm(qp) + std::min(std::max({q.x, q.y, q.z}), 0.0) + r);
      }
  for (auto _ : st) benchmark::DoNotOptimize(redistance(g));
}
BENCHMARK(BM_Redistance_64_RoundedCubeStage)->Unit(benchmark::kMillisecond);

/// A sphere of radius 17.2 with values scaled by 3 (curved: every voxel refines its closest point).
void BM_Redistance_64_Sphere(benchmark::State& st) {
  Grid3f g(64, 64, 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) g(i, j, k) = float(3.0 * (norm(g.voxel_center(i, j, k) - Vec3d(31.3, 30.8, 32.45)) - 17.2));
  for (auto _ : st) benchmark::DoNotOptimize(redistance(g));
}
BENCHMARK(BM_Redistance_64_Sphere)->Unit(benchmark::kMillisecond);

void BM_Round_64_r3_7(benchmark::State& st) {
  Grid3f g = box_sdf_64();
  for (auto _ : st) benchmark::DoNotOptimize(round_sdf(g, 3.7));
}
BENCHMARK(BM_Round_64_r3_7)->Unit(benchmark::kMillisecond);

/// The cylinders of a 64³ grid (sdf_cylinders.h): a box with a bore of radius 6 along z and the box
/// rounded by 1.6 (its rounding arcs found and dropped).
void BM_SdfCylinders_64_BoredBoxRounded(benchmark::State& st) {
  Grid3f g = box_sdf_64();
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const Vec3d p = g.voxel_center(i, j, k);
        g(i, j, k) = std::max(g(i, j, k), float(6.0 - std::hypot(p.x - 32.0, p.y - 32.0)));
      }
  g = round_sdf(redistance(g), 1.6);
  for (auto _ : st) benchmark::DoNotOptimize(sdf_cylinders(g));
}
BENCHMARK(BM_SdfCylinders_64_BoredBoxRounded)->Unit(benchmark::kMillisecond);

void BM_ToCanonical_64(benchmark::State& st) {
  Grid3f g = box_sdf_64();
  g.set_spacing(0.37);
  for (auto _ : st) benchmark::DoNotOptimize(to_canonical(g));
}
BENCHMARK(BM_ToCanonical_64)->Unit(benchmark::kMillisecond);

void BM_ToCanonical_64_NoRedistance(benchmark::State& st) {
  Grid3f g = box_sdf_64();
  NormalizeOptions o;
  o.redistance = false;
  for (auto _ : st) benchmark::DoNotOptimize(to_canonical(g, o));
}
BENCHMARK(BM_ToCanonical_64_NoRedistance)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
