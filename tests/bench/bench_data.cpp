// Benchmarks of the synthetic training data (core/data): samples per second on 1 and 2 worker threads,
// and one sample's stages. `bench_data --stats N [--threads T] [--seed S]` instead generates N samples
// and prints the recipe, family, rejection and rounding distribution (the numbers in core/data/README.md).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/data/synth.h"
#include "core/data/synth_source.h"
#include "core/voxel/rounding.h"

using namespace prismcad;

namespace {

std::shared_ptr<const LoopLibrary> library() {
  static std::shared_ptr<const LoopLibrary> lib = [] {
    auto l = LoopLibrary::load(PRISMCAD_ASSETS_DIR);
    if (!l) {
      std::fprintf(stderr, "bench_data: %s\n", l.error().message.c_str());
      std::exit(2);
    }
    return *l;
  }();
  return lib;
}

std::shared_ptr<const SynthGenerator> generator() {
  static auto gen = std::make_shared<const SynthGenerator>(library(), SynthOptions{});
  return gen;
}

void BM_SynthSamples(benchmark::State& state) {
  SynthSourceOptions so;
  so.threads = int(state.range(0));
  so.seed = 77;
  SynthSampleSource src(generator(), so);
  for (auto _ : state) {
    auto s = src.next(1);
    if (!s) state.SkipWithError(s.error().message.c_str());
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SynthSamples)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

// A two-extrusion part (recipe B, a boss on a base) for the per-stage benchmarks.
const SynthResult& boss_sample() {
  static const SynthResult r = [] {
    SynthOptions opt;
    opt.force_recipe = 1;
    opt.rounding = 0;
    auto x = SynthGenerator(library(), opt).generate(5, 0);
    return *x;
  }();
  return r;
}

void BM_ModelSdf(benchmark::State& state) {
  const SynthResult& r = boss_sample();
  for (auto _ : state) benchmark::DoNotOptimize(model_sdf(r.model));
}
BENCHMARK(BM_ModelSdf)->Unit(benchmark::kMillisecond);

void BM_RoundSdf(benchmark::State& state) {
  const Grid3f& sdf = boss_sample().sample.input_sdf;
  for (auto _ : state) benchmark::DoNotOptimize(round_sdf(sdf, 3.7));
}
BENCHMARK(BM_RoundSdf)->Unit(benchmark::kMillisecond);

void BM_Redistance(benchmark::State& state) {
  const Grid3f& sdf = boss_sample().sample.input_sdf;
  for (auto _ : state) benchmark::DoNotOptimize(redistance(sdf));
}
BENCHMARK(BM_Redistance)->Unit(benchmark::kMillisecond);

void BM_CheckModel(benchmark::State& state) {
  const SynthResult& r = boss_sample();
  const auto images = model_profile_images(r.model);
  for (auto _ : state) benchmark::DoNotOptimize(check_model(r.model, images, RejectOptions{}));
}
BENCHMARK(BM_CheckModel)->Unit(benchmark::kMillisecond);

int run_stats(int n, int threads, uint64_t seed) {
  SynthSourceOptions so;
  so.threads = threads;
  so.seed = seed;
  so.count = uint64_t(n);
  SynthSampleSource src(generator(), so);
  std::printf("%s\n", src.describe().c_str());
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; i += 50) {
    auto s = src.next(std::min(50, n - i));
    if (!s) {
      std::fprintf(stderr, "bench_data: %s\n", s.error().message.c_str());
      return 2;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s", src.stats().report().c_str());
  std::printf("%.1f s, %.2f samples/s on %d threads\n", secs, n / secs, threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--stats") == 0 && i + 1 < argc) {
      int threads = 2;
      uint64_t seed = kTrainSeed;
      for (int j = 1; j + 1 < argc; ++j) {
        if (std::strcmp(argv[j], "--threads") == 0) threads = std::atoi(argv[j + 1]);
        if (std::strcmp(argv[j], "--seed") == 0) seed = std::strtoull(argv[j + 1], nullptr, 10);
      }
      return run_stats(std::atoi(argv[i + 1]), threads, seed);
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
