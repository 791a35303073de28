// CAD stage benchmark (docs/ARCHITECTURE.md section 5 budget: CAD build + validity + STEP <= 50 ms): the four
// hand-built models of tests/model/model_fixtures.h, built (faces, prisms, Booleans, unify, transform,
// BRepCheck) and written as STEP AP214. Separate rows for the build alone and for the STEP write.
//   ninja -C build-cad bench_cad && build-cad/bin/bench_cad

#include <benchmark/benchmark.h>

#include <filesystem>

#include <unistd.h>

#include "core/cad/cad_export.h"
#include "core/cad/cad_solid.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

ParametricModel model(int i) {
  switch (i) {
    case 0: return fixtures::plate_with_hole();
    case 1: return fixtures::boss_on_base();
    case 2: return fixtures::cut_from_top();
    default: return fixtures::orthogonal_cut();
  }
}
const char* kNames[] = {"A_plate_with_hole", "B_boss_on_base", "C_cut_from_top", "E_orthogonal_cut"};

std::string step_path() {
  return (std::filesystem::temp_directory_path() / ("pc_bench_cad_" + std::to_string(::getpid()) + ".step")).string();
}

void BM_BuildCheckStep(benchmark::State& state) {
  const ParametricModel m = model(int(state.range(0)));
  const std::string path = step_path();
  state.SetLabel(kNames[state.range(0)]);
  for (auto _ : state) {
    Expected<CadSolid> s = build_solid(m);
    if (!s || !s->validity().valid) {
      state.SkipWithError("build failed");
      break;
    }
    if (!write_step(*s, path)) {
      state.SkipWithError("STEP write failed");
      break;
    }
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_BuildCheckStep)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_BuildCheck(benchmark::State& state) {
  const ParametricModel m = model(int(state.range(0)));
  state.SetLabel(kNames[state.range(0)]);
  for (auto _ : state) {
    Expected<CadSolid> s = build_solid(m);
    if (!s || !s->validity().valid) {
      state.SkipWithError("build failed");
      break;
    }
    benchmark::DoNotOptimize(s->volume());
  }
}
BENCHMARK(BM_BuildCheck)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace prismcad

BENCHMARK_MAIN();
