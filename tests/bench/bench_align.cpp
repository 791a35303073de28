// Benchmark of core/align: principal_frame of a ~100k-triangle mesh (the box with two holes of
// tests/align, 128-gon holes, each triangle split into 64, turned by 30°). Target: under 100 ms.
// Run: build/bin/bench_align (or wherever the build puts it)

#include <benchmark/benchmark.h>

#include <cstdio>

#include "core/align/principal_frame.h"
#include "tests/align/align_fixtures.h"

using namespace prismcad;

namespace {

TriMesh bench_mesh() {
  test::PartBuilder b;
  for (bool up : {true, false}) {
    const double z = up ? 12 : 0;
    b.holed_rect(0, 30, 0, 40, z, up, 15, 20, 6, 128);
    b.holed_rect(30, 60, 0, 40, z, up, 45, 20, 6, 128);
  }
  b.box_sides(0, 60, 0, 40, 0, 12);
  b.cylinder_wall(15, 20, 6, 0, 12, false, 128);
  b.cylinder_wall(45, 20, 6, 0, 12, false, 128);
  const TriMesh fine = test::subdivide(b.take(), 3);
  return test::rotated(fine, Mat3d::rotation({1, 2, 0.5}, 30.0 * test::kAlignPi / 180.0), {0, 0, 0});
}

void BM_PrincipalFrame100k(benchmark::State& state) {
  const TriMesh m = bench_mesh();
  for (auto _ : state) {
    auto f = principal_frame(m);
    if (!f) state.SkipWithError(f.error().message.c_str());
    benchmark::DoNotOptimize(f);
  }
  state.counters["triangles"] = double(m.triangle_count());
}
BENCHMARK(BM_PrincipalFrame100k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
