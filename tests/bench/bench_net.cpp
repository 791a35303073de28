// Timings of the extrusion network on this machine (OPENBLAS_NUM_THREADS=1, torch threads 2 unless
// PRISMCAD_TORCH_THREADS says otherwise; PRISMCAD_ONEDNN=0 uses torch's native convolutions; every case runs once untimed first, since oneDNN creates its
// kernels on the first call of each shape): forward loss per sample, training step per sample (forward +
// backward + Adam), and inference of all 18 heads for 12 and 3 orientations, paper and light presets.
//   OPENBLAS_NUM_THREADS=1 build-net/bin/bench_net --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "core/net/extrusion_net.h"
#include "core/net/profile_autoencoder.h"
#include "core/net/trainer.h"
#include "../net/net_fixtures.h"

using namespace prismcad;

namespace {

ExtrusionNetOptions preset(int i) { return i == 0 ? ExtrusionNetOptions::paper() : ExtrusionNetOptions::light(); }

DeviceOptions device() {
  DeviceOptions d;
  if (const char* t = std::getenv("PRISMCAD_TORCH_THREADS")) d.threads = std::atoi(t);
  if (const char* t = std::getenv("PRISMCAD_ONEDNN")) d.onednn = std::atoi(t) != 0;
  return d;
}

std::vector<Sample> batch_of(int n) {
  auto base = testing::tiny_batch();
  std::vector<Sample> b;
  for (int i = 0; i < n; ++i) b.push_back(base[size_t(i) % base.size()]);
  return b;
}

// Forward loss, one sample at a time.
void BM_ForwardLoss(benchmark::State& st) {
  TrainerOptions to;
  to.device = device();
  auto tr = ExtrusionTrainer::create(preset(int(st.range(0))), to);
  auto b = batch_of(1);
  (void)tr->evaluate(b);  // warm-up: oneDNN creates its kernels on the first call of each shape
  for (auto _ : st) benchmark::DoNotOptimize(tr->evaluate(b));
  st.SetLabel(st.range(0) == 0 ? "paper" : "light");
}

// One Adam step on a batch of range(1) samples; per-sample time = time / batch.
void BM_TrainStep(benchmark::State& st) {
  TrainerOptions to;
  to.device = device();
  auto tr = ExtrusionTrainer::create(preset(int(st.range(0))), to);
  auto b = batch_of(int(st.range(1)));
  (void)tr->train_step(b);  // warm-up (kernel creation)
  for (auto _ : st) benchmark::DoNotOptimize(tr->train_step(b));
  st.counters["samples/s"] = benchmark::Counter(double(st.iterations()) * double(b.size()), benchmark::Counter::kIsRate);
  st.SetLabel(st.range(0) == 0 ? "paper" : "light");
}

// Inference: all 18 heads x range(1) orientations (12 or 3) for one input; range(2): keep φ.
void BM_InferAllHeads(benchmark::State& st) {
  auto net = ExtrusionNet::create(preset(int(st.range(0))), 1, device());
  auto input = testing::tiny_batch()[1].input_sdf;
  std::vector<Orientation> o = st.range(1) == 12 ? all_orientations() : paper_orientations();
  EvaluateOptions eo;
  eo.keep_phi = st.range(2) != 0;
  (void)net->evaluate(input, o, eo);  // warm-up (kernel creation; a cold first call costs seconds more)
  for (auto _ : st) benchmark::DoNotOptimize(net->evaluate(input, o, eo));
  st.SetLabel(std::string(st.range(0) == 0 ? "paper" : "light") + (eo.keep_phi ? ", keep phi" : ", no phi"));
}

// The first evaluate() of a fresh network in this process (kernel creation included): all 18 heads,
// range(0) orientations, light preset. Each iteration builds a new network of a new input shape
// cannot be forced, so this measures the first call once per benchmark run.
void BM_InferColdFirstCall(benchmark::State& st) {
  for (auto _ : st) {
    auto net = ExtrusionNet::create(ExtrusionNetOptions::light(), 1, device());
    std::vector<Orientation> o = st.range(0) == 12 ? all_orientations() : paper_orientations();
    benchmark::DoNotOptimize(net->evaluate(testing::tiny_batch()[1].input_sdf, o));
  }
}

// 2D autoencoder: one Adam step on 16 loops.
void BM_ProfileTrainStep(benchmark::State& st) {
  TrainerOptions to;
  to.device = device();
  auto opt = st.range(0) == 0 ? ProfileAutoencoderOptions::paper() : ProfileAutoencoderOptions::light();
  auto tr = ProfileTrainer::create(opt, to);
  std::vector<ProfileSample> b;
  for (int i = 0; i < 16; ++i) {
    ProfileSample s;
    s.mask = testing::disc_profile(32, 32, 8 + i);
    Grid2u8 in(128, 128);
    for (size_t k = 0; k < in.size(); ++k) in[k] = s.mask[k] < 0.5f;
    s.sdf = signed_distance_from_occupancy(in);
    b.push_back(s);
  }
  (void)tr->train_step(b);  // warm-up
  for (auto _ : st) benchmark::DoNotOptimize(tr->train_step(b));
  st.counters["samples/s"] = benchmark::Counter(double(st.iterations()) * 16, benchmark::Counter::kIsRate);
  st.SetLabel(st.range(0) == 0 ? "paper" : "light");
}

}  // namespace

BENCHMARK(BM_ForwardLoss)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrainStep)->Args({0, 1})->Args({0, 8})->Args({1, 1})->Args({1, 8})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InferAllHeads)->Args({0, 12, 1})->Args({0, 3, 1})->Args({1, 12, 1})->Args({1, 12, 0})->Args({1, 3, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InferColdFirstCall)->Arg(12)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProfileTrainStep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
