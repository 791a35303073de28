// Sketch benchmarks: solve and warm re-solve per template, generating all variations, rasterising one
// sketch at 128 x 128 (mask, SDF).
//   build-*/bin/bench_sketch --benchmark_filter=...   (median over repetitions: --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true)

#include <benchmark/benchmark.h>

#include "core/sketch/rasterize.h"
#include "core/sketch/solver.h"
#include "core/sketch/template_library.h"
#include "core/sketch/variations.h"

using namespace prismcad;

namespace {
const TemplateLibrary& library() {
  static TemplateLibrary lib = *load_template_library(std::string(PRISMCAD_ASSETS_DIR) + "/templates");
  return lib;
}

// Full solve: translate the sketch for libslvs and solve from the template geometry.
void BM_Solve(benchmark::State& st, std::string name) {
  const Sketch* t = library().find(name);
  for (auto _ : st) {
    Sketch s = *t;
    auto rep = solve_sketch(s);
    benchmark::DoNotOptimize(rep);
  }
}

// Re-solve after one parameter step, warm-started, with the translated system kept (a slider drag).
void BM_Resolve(benchmark::State& st, std::string name) {
  const Sketch* t = library().find(name);
  Sketch s = *t;
  SolveOptions opt;
  opt.find_failed = false;  // what a slider drag uses: failures are reported, not diagnosed
  auto solver = SketchSolver::create(s, opt);
  const Dimension d = t->dimensions[0];
  double step = d.step > 0 ? d.step : (d.max - d.min) / 20;
  int k = 0;
  for (auto _ : st) {
    s.dimensions[0].value = d.value + ((k++ & 1) ? step * 0.5 : 0.0);
    SolveReport rep = solver->solve(s);
    benchmark::DoNotOptimize(rep);
  }
}

void BM_GenerateAllVariations(benchmark::State& st) {
  size_t n = 0;
  for (auto _ : st) {
    auto set = generate_library_variations(library());
    n = set ? set->variations.size() : 0;
  }
  st.counters["variations"] = double(n);
}
BENCHMARK(BM_GenerateAllVariations)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_RasterizeMask128(benchmark::State& st) {
  Sketch s = *library().find("angle_bracket");
  (void)solve_sketch(s);
  Profile p = *sketch_profile(s);
  RasterFrame f = normalizing_frame(p);
  for (auto _ : st) benchmark::DoNotOptimize(rasterize_mask(p, f));
}
BENCHMARK(BM_RasterizeMask128)->Unit(benchmark::kMicrosecond);

void BM_RasterizeMaskAndSdf128(benchmark::State& st) {
  Sketch s = *library().find("angle_bracket");
  (void)solve_sketch(s);
  Profile p = *sketch_profile(s);
  for (auto _ : st) benchmark::DoNotOptimize(rasterize_normalized(p));
}
BENCHMARK(BM_RasterizeMaskAndSdf128)->Unit(benchmark::kMicrosecond);

const int kRegistered = [] {
  for (const auto& t : library().templates) {
    benchmark::RegisterBenchmark(("BM_Solve/" + t.name).c_str(), BM_Solve, t.name)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_Resolve/" + t.name).c_str(), BM_Resolve, t.name)->Unit(benchmark::kMicrosecond);
  }
  return 0;
}();
}  // namespace

BENCHMARK_MAIN();
