// prismcad synth -n N --seed S -o DIR: synthetic training samples on worker threads, one directory per
// sample (sample_<index>, 6 digits), each written into a temporary directory and renamed when complete,
// so an interrupted run leaves complete samples only; a rerun rewrites nothing that exists already.
// DIR/synth_stats.txt records the distribution of the samples written by the last run.
#include "app/cmd_synth.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "app/cli_common.h"
#include "core/common/atomic_file.h"
#include "core/data/synth.h"
#include "core/data/synth_source.h"
#include "core/net/sample.h"

namespace fs = std::filesystem;

namespace prismcad::app {
namespace {

struct SynthArgs {
  long count = 0;
  uint64_t seed = kTrainSeed;
  uint64_t first = 0;
  std::string output;
  int threads = 2;
  std::string rounding = "random";
  std::string recipe;
  std::string assets = PRISMCAD_ASSETS_DIR;
  bool profiles = false;
};

std::string sample_name(const char* prefix, uint64_t index) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%06llu", prefix, static_cast<unsigned long long>(index));
  return buf;
}

// Writes into DIR/.tmp_<name> with `write`, then renames to DIR/<name>.
Status write_complete(const std::string& root, const std::string& name, const std::function<Status(const std::string&)>& write) {
  const fs::path tmp = fs::path(root) / (".tmp_" + name), final_dir = fs::path(root) / name;
  std::error_code ec;
  fs::remove_all(tmp, ec);
  if (Status st = write(tmp.string()); !st) return st;
  fs::rename(tmp, final_dir, ec);
  if (ec) return Error(ErrorKind::Io, "cannot rename " + tmp.string() + " to " + final_dir.string() + ": " + ec.message());
  return {};
}

int run_synth(const SynthArgs& a) {
  SynthOptions opt;
  if (a.rounding != "random") {
    try {
      size_t used = 0;
      opt.rounding = std::stod(a.rounding, &used);
      if (used != a.rounding.size() || opt.rounding < 0 || opt.rounding > 32) throw std::invalid_argument("range");
    } catch (const std::exception&) {
      return report_error(Error(ErrorKind::InvalidValue, "--rounding: expected 'random' or a radius in [0, 32] voxels, got '" + a.rounding + "'"));
    }
  }
  if (!a.recipe.empty()) {
    auto r = recipe_index(a.recipe);
    if (!r) return report_error(r.error());
    opt.force_recipe = *r;
  }
  auto lib = LoopLibrary::load(a.assets);
  if (!lib) return report_error(lib.error());
  std::error_code ec;
  fs::create_directories(a.output, ec);
  if (ec) return report_error(Error(ErrorKind::Io, "cannot create " + a.output + ": " + ec.message()));
  auto gen = std::make_shared<const SynthGenerator>(*lib, opt);
  std::printf("loops: %s\n", (*lib)->describe().c_str());

  if (a.profiles) {
    ProfileSourceOptions po;
    po.seed = a.seed;
    po.first = a.first;
    SynthProfileSource src(gen, po);
    std::map<std::string, long> fam;
    for (long i = 0; i < a.count; ++i) {
      const uint64_t idx = a.first + uint64_t(i);
      std::string family;
      const ProfileSample s = src.generate(idx, &family);
      ++fam[family];
      const std::string name = sample_name("profile", idx);
      if (fs::exists(fs::path(a.output) / name)) continue;
      if (Status st = write_complete(a.output, name, [&](const std::string& d) { return write_profile_sample_dir(d, s); }); !st)
        return report_error(st.error());
    }
    std::printf("wrote %ld profile samples to %s; families:", a.count, a.output.c_str());
    for (const auto& [f, n] : fam) std::printf(" %s %.1f%%", f.c_str(), 100.0 * double(n) / double(std::max(1L, a.count)));
    std::printf("\n");
    return kExitOk;
  }

  SynthSourceOptions so;
  so.seed = a.seed;
  so.first = a.first;
  so.count = uint64_t(a.count);
  so.threads = a.threads;
  SynthSampleSource src(gen, so);
  long written = 0, kept = 0;
  for (long done = 0; done < a.count;) {
    auto batch = src.next_results(int(std::min(16L, a.count - done)));
    if (!batch) return report_error(batch.error());
    for (const SynthResult& r : *batch) {
      const std::string name = sample_name("sample", r.info.index);
      ++done;
      if (fs::exists(fs::path(a.output) / name)) {
        ++kept;
        continue;
      }
      const std::string extra = r.info.to_json();
      if (Status st = write_complete(a.output, name, [&](const std::string& d) { return write_sample_dir(d, r.sample, extra); }); !st)
        return report_error(st.error());
      ++written;
    }
    if (done % 500 == 0 || done == a.count) std::fprintf(stderr, "synth: %ld / %ld\n", done, a.count);
  }
  const std::string report = src.stats().report();
  const std::string header = "prismcad synth: seed " + std::to_string(a.seed) + ", indices " + std::to_string(a.first) +
                             ".." + std::to_string(a.first + uint64_t(a.count) - 1) + ", rounding " + a.rounding +
                             (a.recipe.empty() ? "" : ", recipe " + a.recipe) + "\n";
  if (Status st = write_file_atomic((fs::path(a.output) / "synth_stats.txt").string(), header + report); !st)
    return report_error(st.error());
  std::printf("wrote %ld samples to %s (%ld already there)\n%s", written, a.output.c_str(), kept, report.c_str());
  return kExitOk;
}

}  // namespace

void register_synth_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SynthArgs>();
  auto* cmd = app.add_subcommand("synth", "Write synthetic training samples (recipes x template loops)");
  cmd->add_option("-n,--count", args->count, "Number of samples")->required()->check(CLI::Range(1L, 100000000L));
  cmd->add_option("--seed", args->seed, "Stream seed (training 1, validation 1000001, test 2000001)");
  cmd->add_option("-o,--output", args->output, "Output directory (one subdirectory per sample)")->required();
  cmd->add_option("--threads", args->threads, "Worker threads (0: generate in the main thread)")->check(CLI::Range(0, 256));
  cmd->add_option("--first", args->first, "Index of the first sample");
  cmd->add_option("--rounding", args->rounding, "Rounding radius in voxels, or 'random' (0, 1.6, 3.7, 5.8, 8)");
  cmd->add_option("--recipe", args->recipe, "Only this recipe (A..R)");
  cmd->add_option("--assets", args->assets, "Assets directory (templates/variations.json)");
  cmd->add_flag("--profiles", args->profiles, "Write 2D profile samples for the autoencoder instead");
  cmd->callback([args, &exit_code] { exit_code = run_synth(*args); });
}

}  // namespace prismcad::app
