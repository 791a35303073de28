// Import benchmarks: parse, build (OCCT, with tessellation) and canonical voxelization of the shared
// samples. Run: build-import/tests/data_import/bench_import (see tests/data_import/CMakeLists.txt).
#include <benchmark/benchmark.h>

#include <string>

#include "core/cad/sequence_build.h"
#include "core/data/import_cad_json.h"

using namespace prismcad;

namespace {

std::string path_of(int i) {
  const std::string d = std::string(PRISMCAD_SHARED_DIR) + "/data/";
  return i == 0 ? d + "fusion360/Hexagon.json" : d + "deepcad/00100030.json";
}
CadJsonFormat format_of(int i) { return i == 0 ? CadJsonFormat::Fusion360 : CadJsonFormat::DeepCad; }

void BM_Parse(benchmark::State& st) {
  for (auto _ : st) {
    auto s = read_cad_json(path_of(int(st.range(0))), format_of(int(st.range(0))));
    if (!s) st.SkipWithError(s.error().message.c_str());
    benchmark::DoNotOptimize(s);
  }
}
void BM_Build(benchmark::State& st) {
  auto s = read_cad_json(path_of(int(st.range(0))), format_of(int(st.range(0))));
  if (!s) { st.SkipWithError(s.error().message.c_str()); return; }
  for (auto _ : st) {
    auto b = build_sequence(*s);
    if (!b) st.SkipWithError(b.error().message.c_str());
    benchmark::DoNotOptimize(b);
  }
}
void BM_Voxelize(benchmark::State& st) {
  auto s = read_cad_json(path_of(int(st.range(0))), format_of(int(st.range(0))));
  if (!s) { st.SkipWithError(s.error().message.c_str()); return; }
  auto b = build_sequence(*s);
  if (!b) { st.SkipWithError(b.error().message.c_str()); return; }
  ImportGridOptions o;
  o.round_radius_voxels = double(st.range(1));
  for (auto _ : st) {
    auto g = voxelize_sequence_solid(*b, o);
    if (!g) st.SkipWithError(g.error().message.c_str());
    benchmark::DoNotOptimize(g);
  }
}

}  // namespace

// Argument 0: 0 = Fusion Hexagon, 1 = DeepCAD 00100030 (lug). Voxelize argument 1: rounding radius.
BENCHMARK(BM_Parse)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Build)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Voxelize)->Args({0, 0})->Args({1, 0})->Args({1, 2})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
