// Benchmarks of the voxel tools (run by hand: build-voxel/bin/bench_voxel).
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/voxel/distance_transform.h"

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

}  // namespace

BENCHMARK_MAIN();
