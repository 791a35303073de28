// prismcad bench2d: retrieval and fitting measured on held-out profile loops, as the paper's section
// 6.1. Loops are cut from synthetic models' profiles (SynthProfileSource with the test seed, never
// trained on), once with exact signed distance images (SDF input) and once built from a coarse binary
// mask zoomed to 128² (mask input, what the pipeline sees after binarising a decoded profile). Per loop:
// embed, search the k nearest variations, pose-fit them, fully fit the best; report the best fitted
// IoU against the loop's mask, the IoU of the nearest variation after the pose-only fit (retrieval
// alone), how often the loop's template family is retrieved (nearest, and among the k) and is the
// family of the best fit, and timings.
#include "app/cmd_bench2d.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/asset_paths.h"
#include "app/cli_common.h"
#include "app/cmd_reconstruct.h"
#include "core/common/atomic_file.h"
#include "core/data/synth_source.h"
#include "core/eval/summary_table.h"
#include "core/infer/profile_loops.h"

namespace prismcad::app {
namespace {

struct Bench2dArgs {
  int n = 1000;
  uint64_t seed = kTestSeed;
  std::string json, weights, index;
  int k = 10, fit = 1, fit_evaluations = -1;
  bool sdf_only = false, mask_only = false;
};

/// Values of one figure; the statistics are core/eval's (mean, sample sd, median).
struct Stat {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  SampleStats stats() const { return sample_stats(v); }
  double mean() const { return stats().mean; }
  double sd() const { return stats().sd; }
  double median() const { return stats().median; }
  nlohmann::json to_json() const {
    const SampleStats st = stats();
    return {{"mean", st.mean}, {"sd", st.sd}, {"median", st.median}, {"n", st.n}};
  }
};

struct PassResult {
  Stat fit_iou, retrieval_iou, embed_ms, search_ms, fit_ms, total_ms;
  int family_top1 = 0, family_topk = 0, family_chosen = 0, loops = 0, failed = 0;
};

/// The exact SDF image (pixels) seen through a loop crop: bilinear at each query pixel centre, in query
/// pixels.
Grid2f resample_sdf(const Grid2f& sdf, const LoopCrop& crop, int size) {
  Grid2f out(size, size, 0.0f);
  auto at = [&](int i, int j) {
    i = std::clamp(i, 0, sdf.nu() - 1);
    j = std::clamp(j, 0, sdf.nv() - 1);
    return double(sdf(i, j));
  };
  for (int a = 0; a < size; ++a)
    for (int b = 0; b < size; ++b) {
      const Vec2d p = crop.to_profile({a + 0.5, b + 0.5}) - Vec2d{0.5, 0.5};  // pixel-centre grid
      const int i = int(std::floor(p.x)), j = int(std::floor(p.y));
      const double fx = p.x - i, fy = p.y - j;
      const double v = (1 - fx) * (1 - fy) * at(i, j) + fx * (1 - fy) * at(i + 1, j) + (1 - fx) * fy * at(i, j + 1) +
                       fx * fy * at(i + 1, j + 1);
      out(a, b) = float(v / crop.scale);
    }
  return out;
}

Expected<PassResult> run_pass(const Reconstructor& rec, std::shared_ptr<const SynthGenerator> gen, const Bench2dArgs& a,
                              bool mask_input) {
  ProfileSourceOptions po;
  po.seed = a.seed;
  po.model_loop_fraction = 1.0;  // loops of synthetic models' profiles
  po.mask_fraction = mask_input ? 1.0 : 0.0;
  SynthProfileSource src(gen, po);
  ReconstructOptions ro;
  ro.retrieval_k = a.k;
  ro.fit_candidates = a.fit;
  if (a.fit_evaluations >= 0) ro.fit.max_evaluations = a.fit_evaluations;
  ProfileLoopOptions loop_opt = reconstruct_loop_options();
  loop_opt.image_origin = 0;  // profile pixel coordinates are the placement frame
  loop_opt.image_spacing = 1;
  PassResult r;
  for (int i = 0; i < a.n; ++i) {
    std::string family;
    const ProfileSample s = src.generate(uint64_t(i), &family);
    Grid2u8 region(s.mask.nu(), s.mask.nv(), 0);
    for (size_t p = 0; p < region.size(); ++p) region.data()[p] = s.mask.data()[p] < 0.5f ? 1 : 0;
    // The query as the pipeline cuts it (profile_loops.h): the loop's square, resampled to 128².
    ProfileLoop loop;
    loop.mask = region;
    if (auto st = make_loop_query(region, loop_opt, &loop); !st) return st.error().context("bench2d loop " + std::to_string(i));
    if (!mask_input) loop.query_sdf = resample_sdf(s.sdf, loop.crop, loop.query_sdf.nu());
    Reconstructor::LoopTimings t;
    auto t0 = std::chrono::steady_clock::now();
    auto lr = rec.fit_loop(loop.query_mask, loop.query_sdf, loop.frame, ro, &t);
    const double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!lr) return lr.error();
    ++r.loops;
    if (lr->candidates.empty()) {
      ++r.failed;
      r.fit_iou.add(0);
      r.retrieval_iou.add(0);
      continue;
    }
    r.fit_iou.add(lr->candidates.front().fitted_iou);
    const auto nearest = std::min_element(lr->candidates.begin(), lr->candidates.end(), [](const LoopCandidate& x, const LoopCandidate& y) {
      return (x.retrieved && !y.retrieved) || (x.retrieved == y.retrieved && x.embedding_distance < y.embedding_distance);
    });
    r.retrieval_iou.add(nearest->pose_iou);
    if (rec.template_family(lr->candidates.front().template_name) == family) ++r.family_chosen;
    if (rec.template_family(nearest->template_name) == family) ++r.family_top1;
    bool any = false;
    for (const auto& c : lr->candidates) any = any || (c.retrieved && rec.template_family(c.template_name) == family);
    r.family_topk += any;
    r.embed_ms.add(t.embed_ms);
    r.search_ms.add(t.search_ms);
    r.fit_ms.add(t.fit_ms);
    r.total_ms.add(total);
    if ((i + 1) % 100 == 0) std::fprintf(stderr, "prismcad bench2d: %s input: %d / %d\n", mask_input ? "mask" : "SDF", i + 1, a.n);
  }
  return r;
}

void print_pass(const char* tag, const PassResult& r, int k) {
  std::printf("%sfit IoU %.3f ± %.3f (median %.3f)\n", tag, r.fit_iou.mean(), r.fit_iou.sd(), r.fit_iou.median());
  std::printf("%sretrieval IoU %.3f ± %.3f (median %.3f)\n", tag, r.retrieval_iou.mean(), r.retrieval_iou.sd(), r.retrieval_iou.median());
  std::printf("%sfamily retrieved (nearest) %.1f%%\n", tag, 100.0 * r.family_top1 / std::max(1, r.loops));
  std::printf("%sfamily retrieved (top %d) %.1f%%\n", tag, k, 100.0 * r.family_topk / std::max(1, r.loops));
  std::printf("%sfamily of the best fit %.1f%%\n", tag, 100.0 * r.family_chosen / std::max(1, r.loops));
  std::printf("%sms per loop: embed %.2f, search %.2f, fit %.1f (median %.1f), total %.1f (median %.1f)\n", tag, r.embed_ms.mean(),
              r.search_ms.mean(), r.fit_ms.mean(), r.fit_ms.median(), r.total_ms.mean(), r.total_ms.median());
}

nlohmann::json pass_json(const PassResult& r) {
  return {{"fit_iou", r.fit_iou.to_json()},     {"retrieval_iou", r.retrieval_iou.to_json()},
          {"family_nearest", double(r.family_top1) / std::max(1, r.loops)},
          {"family_topk", double(r.family_topk) / std::max(1, r.loops)},
          {"family_best_fit", double(r.family_chosen) / std::max(1, r.loops)},
          {"embed_ms", r.embed_ms.to_json()},    {"search_ms", r.search_ms.to_json()},
          {"fit_ms", r.fit_ms.to_json()},        {"total_ms", r.total_ms.to_json()},
          {"loops", r.loops},                    {"no_candidate", r.failed}};
}

int run_bench2d(const Bench2dArgs& a) {
  if (a.seed == kTrainSeed)
    return report_error(Error(ErrorKind::InvalidValue, "--seed 1 is the training stream: measure on held-out loops"));
  auto rec = Reconstructor::load(default_reconstruct_assets({}, a.weights, a.index));
  if (!rec) return report_error(rec.error());
  auto lib = LoopLibrary::load(asset_path(""));
  if (!lib) return report_error(lib.error());
  auto gen = std::make_shared<const SynthGenerator>(*lib, SynthOptions{});
  nlohmann::json out = {{"n", a.n}, {"seed", a.seed}, {"k", a.k}, {"fit_candidates", a.fit}};
  if (!a.mask_only) {
    auto r = run_pass(*rec, gen, a, false);
    if (!r) return report_error(r.error());
    print_pass("", *r, a.k);
    out["sdf_input"] = pass_json(*r);
  }
  if (!a.sdf_only) {
    auto r = run_pass(*rec, gen, a, true);
    if (!r) return report_error(r.error());
    print_pass("mask-input ", *r, a.k);
    out["mask_input"] = pass_json(*r);
  }
  if (!a.json.empty())
    if (auto st = write_file_atomic(a.json, out.dump(2) + "\n"); !st) return report_error(st.error());
  return kExitOk;
}

}  // namespace

void register_bench2d_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<Bench2dArgs>();
  auto* cmd = app.add_subcommand("bench2d", "Measure retrieval and sketch fitting on held-out profile loops (paper section 6.1)");
  cmd->add_option("--n", args->n, "Loops per pass")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--seed", args->seed, "Synthetic stream (default: the test seed, never trained on)")->capture_default_str();
  cmd->add_option("--json", args->json, "Write every figure as JSON");
  cmd->add_option("-k,--retrieve", args->k, "Templates retrieved per loop")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--fit", args->fit, "Retrieved templates given the full fit")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--fit-evaluations", args->fit_evaluations, "Evaluations of each full fit (default: the pipeline's)");
  cmd->add_option("--profile-weights", args->weights, "2D autoencoder weights (default: assets/weights/profile_ae.pt)");
  cmd->add_option("--index", args->index, "Retrieval index (default: assets/templates/retrieval_index.bin)");
  cmd->add_flag("--sdf-only", args->sdf_only, "Only the SDF-input pass");
  cmd->add_flag("--mask-only", args->mask_only, "Only the mask-input pass");
  cmd->callback([args, &exit_code] { exit_code = run_bench2d(*args); });
}

}  // namespace prismcad::app
