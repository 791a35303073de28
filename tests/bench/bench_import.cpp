// Import benchmarks: parse, build (OCCT, with tessellation) and canonical voxelization of the
// repository's fixtures (tests/data/cad_json), and of the real third-party samples when
// PRISMCAD_EXTERNAL_DATA names a folder holding them (otherwise those runs skip, saying why).
// Run: build/bin/bench_import (see tests/data_import/CMakeLists.txt).
#include <benchmark/benchmark.h>

#include <string>

#include "core/cad/sequence_build.h"
#include "core/data/import_cad_json.h"
#include "tests/common/external_data.h"

using namespace prismcad;

namespace {

struct Input {
  const char* fixture;   // under tests/data/cad_json
  const char* external;  // under PRISMCAD_EXTERNAL_DATA
  CadJsonFormat format;
};
// Argument 0: 0 = Fusion bracket fixture, 1 = DeepCAD lug fixture, 2 = Fusion Hexagon sample,
// 3 = DeepCAD 00100030 sample (2 and 3 optional).
const Input kInputs[] = {{"fusion_bracket.json", nullptr, CadJsonFormat::Fusion360},
                         {"deepcad_lug.json", nullptr, CadJsonFormat::DeepCad},
                         {nullptr, "fusion360/Hexagon.json", CadJsonFormat::Fusion360},
                         {nullptr, "deepcad/00100030.json", CadJsonFormat::DeepCad}};

// The input's path, or "" with `why` set when an optional sample is absent.
std::string path_of(int i, std::string& why) {
  const Input& in = kInputs[i];
  if (in.fixture) return std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/" + in.fixture;
  const std::string p = prismcad::testing::external_data_file(in.external);
  if (p.empty()) why = prismcad::testing::external_data_missing(in.external);
  return p;
}

Expected<CadSequence> read_input(benchmark::State& st) {
  const int i = int(st.range(0));
  std::string why;
  const std::string p = path_of(i, why);
  if (p.empty()) return Error(ErrorKind::InvalidValue, why);
  return read_cad_json(p, kInputs[i].format);
}

void BM_Parse(benchmark::State& st) {
  {
    auto s = read_input(st);
    if (!s) { st.SkipWithError(s.error().message.c_str()); return; }
  }
  for (auto _ : st) {
    auto s = read_input(st);
    if (!s) st.SkipWithError(s.error().message.c_str());
    benchmark::DoNotOptimize(s);
  }
}
void BM_Build(benchmark::State& st) {
  auto s = read_input(st);
  if (!s) { st.SkipWithError(s.error().message.c_str()); return; }
  for (auto _ : st) {
    auto b = build_sequence(*s);
    if (!b) st.SkipWithError(b.error().message.c_str());
    benchmark::DoNotOptimize(b);
  }
}
void BM_Voxelize(benchmark::State& st) {
  auto s = read_input(st);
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

// Voxelize argument 1: rounding radius (voxels).
BENCHMARK(BM_Parse)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Build)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Voxelize)->Args({0, 0})->Args({1, 0})->Args({1, 2})->Args({2, 0})->Args({3, 0})->Args({3, 2})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
