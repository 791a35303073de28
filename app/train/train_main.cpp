// prismcad-train: trains the extrusion network ("3d") or the 2D profile autoencoder ("2d") from sample
// directories (core/net/sample.h; written by `prismcad synth`). Adam, progress line with loss and ETA,
// validation loss every K steps, checkpoints with exact resume, fp16 weights at the end.
//
//   prismcad-train 3d --data DIR|synth [--val DIR|synth] [--preset light|paper] [--steps N] [--batch B] ...
//   prismcad-train 2d --data DIR|synth [--val DIR|synth] ...
// "synth" generates samples on the fly (core/data/synth: training seed 1, validation seed 1000001) on
// --synth-threads worker threads, so no sample pool is needed on disk.
// Links LibTorch through pc_net only (no OCCT, VTK, GL, CLI11).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/train/args.h"
#include "core/common/atomic_file.h"
#include "core/data/synth_source.h"
#include "core/net/profile_autoencoder.h"
#include "core/net/trainer.h"

using namespace prismcad;

namespace {

// Set by SIGINT/SIGTERM: the loop stops after the current step and writes a checkpoint.
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::string hms(double s) {
  if (s < 0 || s > 1e7) return "--:--:--";
  long t = long(s);
  char b[32];
  std::snprintf(b, sizeof b, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

void declare(train::Args& a, bool is3d) {
  a.option("data", "", "training sample directory, or 'synth' to generate on the fly (required)");
  a.option("val", "", "validation sample directory, or 'synth' (the validation seed; never trained on)");
  a.option("synth-threads", "1", "worker threads generating samples for 'synth' sources");
  a.option("synth-first", "0", "index of the first training sample of a 'synth' source (continue a stream)");
  a.option("init", "", "start from these weights (fine-tune; Adam starts afresh) instead of a fresh network");
  a.option("assets", PRISMCAD_ASSETS_DIR, "assets directory (template variations for 'synth' sources)");
  a.option("val-samples", "64", "number of validation samples used");
  a.option("preset", "light", is3d ? "network preset: light or paper" : "autoencoder preset: light or paper");
  a.option("steps", "1000", "total optimiser steps (a resumed run continues to this count)");
  a.option("batch", is3d ? "8" : "32", "batch size");
  a.option("lr", "2e-4", "Adam learning rate (paper 2e-4); set at every step, so it also holds after --resume");
  a.option("lr-decay-start", "0", "step from which the learning rate falls on a cosine to --lr-final at --steps (0: constant)");
  a.option("lr-final", "2e-5", "learning rate at --steps when --lr-decay-start is set");
  a.option("threads", "2", "torch intra-op threads on CPU");
  a.option("device", "auto", "cpu, cuda, or auto (cuda when available)");
  a.option("seed", "1", "weight initialisation and data order seed");
  a.option("val-every", "100", "validation loss every K steps (0: never)");
  a.option("checkpoint-every", "200", "checkpoint every K steps (0: only at the end)");
  a.option("checkpoint", is3d ? "train3d.ckpt" : "train2d.ckpt", "checkpoint path");
  a.flag("resume", "continue from --checkpoint when it exists");
  a.option("weights-out", is3d ? "extrusion_net.pt" : "profile_ae.pt", "final fp16 weights (no optimiser)");
  a.option("log", is3d ? "train3d_log.csv" : "train2d_log.csv", "CSV of step, train loss, validation loss, seconds");
  a.flag("help", "show this help");
}

// The loop shared by both subcommands. Trainer: train_step/evaluate/save_checkpoint/step;
// Source: next/state/restore/describe; save_weights(trainer, path) writes the final weights.
template <typename Trainer, typename Src, typename SampleT, typename SaveFn>
int run_loop(const train::Args& a, Trainer& tr, Src& src, const std::vector<SampleT>& val, SaveFn save_weights,
             std::string log_text) {
  const long long steps = *a.integer("steps"), batch = *a.integer("batch");
  const long long val_every = *a.integer("val-every"), ck_every = *a.integer("checkpoint-every");
  const std::string ck = a.str("checkpoint"), log = a.str("log");
  const double lr = *a.number("lr"), lr_final = *a.number("lr-final");
  const long long decay_start = *a.integer("lr-decay-start");
  if (log_text.empty()) log_text = "step,train_loss,val_loss,seconds\n";
  auto t0 = std::chrono::steady_clock::now();
  const long long first = tr.step();
  double ema = -1, last_val = -1;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto validate = [&]() -> double {
    if (val.empty()) return -1;
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < val.size(); i += size_t(batch)) {
      std::vector<SampleT> b(val.begin() + i, val.begin() + std::min(val.size(), i + size_t(batch)));
      auto l = tr.evaluate(b);
      if (!l) {
        std::fprintf(stderr, "\nvalidation failed: %s\n", l.error().message.c_str());
        return -1;
      }
      sum += l->total * double(b.size());
      n += b.size();
    }
    return sum / double(n);
  };
  auto checkpoint = [&]() -> bool {
    Status st = tr.save_checkpoint(ck, src.state());
    if (!st) std::fprintf(stderr, "\ncheckpoint failed: %s\n", st.error().message.c_str());
    return bool(st);
  };
  while (tr.step() < steps && !g_stop) {
    auto b = src.next(int(batch));
    if (!b) {
      std::fprintf(stderr, "\nreading samples: %s\n", b.error().message.c_str());
      checkpoint();
      return 1;
    }
    // Set every step: the rate is a function of the step alone, so a resumed run follows the same schedule.
    tr.set_learning_rate(scheduled_learning_rate(tr.step(), lr, lr_final, decay_start, steps));
    auto l = tr.train_step(*b);
    if (!l) {
      std::fprintf(stderr, "\ntraining: %s\n", l.error().message.c_str());
      return 1;
    }
    ema = ema < 0 ? l->total : 0.95 * ema + 0.05 * l->total;
    const long long s = tr.step();
    const double t = elapsed(), rate = double(s - first) / std::max(t, 1e-9);
    std::fprintf(stderr, "\rstep %lld/%lld  loss %.4f (avg %.4f; vox %.3f prof %.3f start %.3f end %.3f)  %.2f samples/s  ETA %s ",
                 s, steps, l->total, ema, l->vox, l->profile, l->start, l->end, rate * double(batch),
                 hms(double(steps - s) / std::max(rate, 1e-9)).c_str());
    const bool do_val = val_every > 0 && s % val_every == 0;
    if (do_val) {
      last_val = validate();
      std::fprintf(stderr, "\nstep %lld  validation loss %.4f  learning rate %.3g  elapsed %s\n", s, last_val,
                   scheduled_learning_rate(s - 1, lr, lr_final, decay_start, steps), hms(t).c_str());
    }
    if (do_val || s == steps) {
      char row[128];
      std::snprintf(row, sizeof row, "%lld,%.6f,%.6f,%.1f\n", s, ema, do_val ? last_val : -1.0, t);
      log_text += row;
      if (Status st = write_file_atomic(log, log_text); !st) std::fprintf(stderr, "log: %s\n", st.error().message.c_str());
    }
    if (ck_every > 0 && s % ck_every == 0 && !checkpoint()) return 1;
  }
  std::fprintf(stderr, "\n%s at step %lld after %s\n", g_stop ? "stopped" : "done", (long long)tr.step(), hms(elapsed()).c_str());
  if (!checkpoint()) return 1;
  Status w = save_weights(tr, a.str("weights-out"));
  if (!w) {
    std::fprintf(stderr, "weights: %s\n", w.error().message.c_str());
    return 1;
  }
  std::fprintf(stderr, "wrote %s and %s\n", ck.c_str(), a.str("weights-out").c_str());
  return 0;
}

Expected<TrainerOptions> trainer_options(const train::Args& a) {
  TrainerOptions to;
  auto lr = a.number("lr");
  if (auto f = a.number("lr-final"); !f) return f.error();
  auto th = a.integer("threads");
  auto seed = a.integer("seed");
  for (const char* k : {"steps", "batch", "lr-decay-start", "val-every", "checkpoint-every", "val-samples", "synth-threads", "synth-first"})
    if (auto v = a.integer(k); !v) return v.error();
  if (*a.integer("batch") < 1) return Error(ErrorKind::InvalidValue, "--batch must be at least 1");
  if (!lr) return lr.error();
  if (!th) return th.error();
  if (!seed) return seed.error();
  to.learning_rate = *lr;
  to.device.threads = int(*th);
  to.seed = uint64_t(*seed);
  std::string dev = a.str("device");
  if (dev == "auto") dev = cuda_available() ? "cuda" : "cpu";
  to.device.device = dev;
  to.init_weights = a.str("init");
  return to;
}

std::string existing_log(const train::Args& a, bool resumed) {
  if (!resumed) return "";
  auto t = read_file_bytes(a.str("log"));
  return t ? *t : "";
}

/// The synthetic generator for 'synth' sources, loaded once.
Expected<std::shared_ptr<const SynthGenerator>> generator(const train::Args& a) {
  auto lib = LoopLibrary::load(a.str("assets"));
  if (!lib) return lib.error();
  return std::make_shared<const SynthGenerator>(*lib, SynthOptions{});
}

/// A training (repeat) or validation source: a sample directory (DirSource), or 'synth' (SynthSource
/// with options `o`, on the training or validation seed).
template <typename Base, typename DirSource, typename SynthSource, typename SynthOptions_>
Expected<std::unique_ptr<Base>> open_source(const train::Args& a, const std::string& spec, uint64_t seed,
                                            bool validation, SynthOptions_ o) {
  if (spec == "synth") {
    auto gen = generator(a);
    if (!gen) return gen.error();
    o.seed = validation ? kValidationSeed : kTrainSeed;
    return std::unique_ptr<Base>(new SynthSource(*gen, o));
  }
  auto d = DirSource::open(spec, seed, !validation);
  if (!d) return d.error();
  return std::unique_ptr<Base>(std::move(*d));
}

Expected<std::unique_ptr<SampleSource>> open_sample_source(const train::Args& a, const std::string& spec,
                                                           uint64_t seed, bool validation) {
  SynthSourceOptions o;
  o.threads = int(*a.integer("synth-threads"));
  if (!validation) o.first = uint64_t(*a.integer("synth-first"));
  return open_source<SampleSource, SampleDirSource, SynthSampleSource>(a, spec, seed, validation, o);
}

Expected<std::unique_ptr<ProfileSampleSource>> open_profile_source(const train::Args& a, const std::string& spec,
                                                                   uint64_t seed, bool validation) {
  return open_source<ProfileSampleSource, ProfileDirSource, SynthProfileSource>(a, spec, seed, validation,
                                                                                ProfileSourceOptions{});
}

/// What differs between training the extrusion network (3d) and the profile autoencoder (2d).
struct Train3d {
  using Trainer = ExtrusionTrainer;
  using Options = ExtrusionNetOptions;
  using Sample = prismcad::Sample;
  static constexpr const char* name = "3d";
  static auto open(const train::Args& a, const std::string& spec, uint64_t seed, bool validation) {
    return open_sample_source(a, spec, seed, validation);
  }
  static ExtrusionNet model(const Trainer& t) { return t.net(); }  // a handle sharing the weights
};
struct Train2d {
  using Trainer = ProfileTrainer;
  using Options = ProfileAutoencoderOptions;
  using Sample = ProfileSample;
  static constexpr const char* name = "2d";
  static auto open(const train::Args& a, const std::string& spec, uint64_t seed, bool validation) {
    return open_profile_source(a, spec, seed, validation);
  }
  static ProfileAutoencoder model(const Trainer& t) { return t.autoencoder(); }
};

template <typename T>
int train_command(const train::Args& a) {
  auto fail = [](const Error& e, int code) { return std::fprintf(stderr, "%s\n", e.message.c_str()), code; };
  auto to = trainer_options(a);
  if (!to) return fail(to.error(), 2);
  auto src = T::open(a, a.str("data"), to->seed, false);
  if (!src) return fail(src.error(), 1);
  std::vector<typename T::Sample> val;
  if (!a.str("val").empty()) {
    auto vs = T::open(a, a.str("val"), 0, true);
    if (!vs) return fail(vs.error(), 1);
    auto v = (*vs)->next(int(*a.integer("val-samples")));
    if (!v) return fail(v.error(), 1);
    val = std::move(*v);
  }
  const std::string ck = a.str("checkpoint");
  const bool resumed = a.on("resume") && std::filesystem::exists(ck);
  Expected<typename T::Trainer> tr = Error("unset");
  if (resumed) {
    std::string state;
    tr = T::Trainer::resume(ck, *to, &state);
    if (tr) {
      if (Status st = (*src)->restore(state); !st) return fail(st.error(), 1);
    }
  } else {
    auto preset = T::Options::preset(a.str("preset"));
    if (!preset) return fail(preset.error(), 2);
    tr = T::Trainer::create(*preset, *to);
  }
  if (!tr) return fail(tr.error(), 1);
  const auto& model = T::model(*tr);
  std::fprintf(stderr, "prismcad-train %s: %s preset, %lld parameters, device %s, data %s, %zu validation samples%s\n",
               T::name, model.options().name.c_str(), (long long)model.parameter_count(), to->device.device.c_str(),
               (*src)->describe().c_str(), val.size(),
               resumed ? (", resumed at step " + std::to_string(tr->step())).c_str() : "");
  return run_loop(a, *tr, **src, val,
                  [](typename T::Trainer& t, const std::string& p) { return T::model(t).save(p, true); },
                  existing_log(a, resumed));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage =
      "usage: prismcad-train 3d|2d --data DIR [options]\n"
      "  3d: the extrusion network (voxel encoder + 18 recipe heads) from synthetic sample directories\n"
      "  2d: the profile autoencoder from profile sample directories (sdf.npy + mask.npy)\n";
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(stdout, "%s", usage.c_str());
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  if (cmd != "3d" && cmd != "2d") {
    std::fprintf(stderr, "unknown subcommand '%s'\n%s", cmd.c_str(), usage.c_str());
    return 2;
  }
  train::Args a;
  declare(a, cmd == "3d");
  if (Status st = a.parse(argc, argv, 2); !st) {
    std::fprintf(stderr, "%s\n", st.error().message.c_str());
    return 2;
  }
  if (a.on("help")) {
    std::fprintf(stdout, "%sprismcad-train %s options:\n%s", usage.c_str(), cmd.c_str(), a.help().c_str());
    return 0;
  }
  if (a.str("data").empty()) {
    std::fprintf(stderr, "--data DIR is required (see --help)\n");
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return cmd == "3d" ? train_command<Train3d>(a) : train_command<Train2d>(a);
}
