// prismcad eval-heads: generates held-out synthetic parts (test seed), turns each into a random one of
// the 12 orientations (so the orientation search is exercised), ranks every head x orientation and
// scores the selected pair: IoU of its φ < 0 against the unrounded target, whether its recipe is the
// true one or an equivalent one, and the time per input; mean ± sd overall, per rounding radius and
// per recipe.
//
// Equivalent: the selected recipe, in the selected orientation, expresses the true part. That is
// decided by fitting the recipe to the unrounded target with free voxel-mask profiles and a whole-grid
// plane search (core/infer/refine_model.h fit_recipe_masks): IoU >= kEquivalentIoU counts. So a
// recipe B selected for a plate (its boss left empty) or a K for a B (one boss empty) is equivalent,
// and so is the true recipe turned by a symmetry it has; a B turned so that its boss cannot stand on
// the top face is not. The same fit of the TRUE recipe in the true orientation is reported as a check
// of the fit itself (it should express nearly every part).
#include "app/cmd_eval_heads.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "app/asset_paths.h"
#include "app/cli_common.h"
#include "core/common/atomic_file.h"
#include "core/data/synth.h"
#include "core/data/synth_loops.h"
#include "core/infer/head_selection.h"
#include "core/infer/refine_model.h"

namespace prismcad::app {
namespace {

struct EvalArgs {
  std::string weights, json, orientations = "6";
  int n = 100;
  uint64_t seed = kTestSeed;
};

constexpr double kEquivalentIoU = 0.99;

struct Stat {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / double(v.size());
  }
  double sd() const {
    double m = mean(), s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return v.size() > 1 ? std::sqrt(s / double(v.size() - 1)) : 0;
  }
};

double occupancy_iou(const Grid3f& phi, const Grid3u8& target) {
  size_t inter = 0, uni = 0;
  for (size_t i = 0; i < phi.size(); ++i) {
    bool a = phi[i] < 0, b = target[i] != 0;
    inter += a && b;
    uni += a || b;
  }
  return uni ? double(inter) / double(uni) : 1.0;
}

int run_eval(const EvalArgs& a) {
  auto set = parse_orientation_set(a.orientations);
  if (!set) return report_error(set.error());
  const std::string weights = a.weights.empty() ? asset_path("weights/extrusion_net.pt") : a.weights;
  auto net = ExtrusionNet::load(weights);
  if (!net) return report_error(net.error());
  auto lib = LoopLibrary::load(asset_path(""));
  if (!lib) return report_error(lib.error());
  SynthGenerator gen(*lib, SynthOptions{});
  HeadSelectionOptions hopt;
  hopt.orientations = *set;
  hopt.keep_profiles = false;

  Stat iou, match, equivalent, reach, truth_reach, seconds;
  std::map<double, Stat> iou_by_radius;
  std::map<char, Stat> iou_by_recipe, match_by_recipe, equivalent_by_recipe;
  nlohmann::json rows = nlohmann::json::array();
  for (int k = 0; k < a.n; ++k) {
    auto s = gen.generate(a.seed, uint64_t(k));
    if (!s) return report_error(s.error().context("test sample " + std::to_string(k)));
    // The part in a random orientation (deterministic per index): recipe frame -> input frame.
    const Orientation& o = all_orientations()[size_t(k) % all_orientations().size()];
    Grid3f input = from_recipe_frame(s->sample.input_sdf, o);
    Grid3u8 target = from_recipe_frame(s->sample.target, o);
    auto t0 = std::chrono::steady_clock::now();
    auto ranking = rank_heads(*net, input, hopt);
    if (!ranking) return report_error(ranking.error().context("test sample " + std::to_string(k)));
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const RankedHead& best = ranking->pairs.front();
    double v = occupancy_iou(phi_in_input_frame(best), target);
    bool same = best.result.recipe == s->info.recipe;
    char id = recipe_at(s->info.recipe).id;
    Grid3f target_sdf(target.nx(), target.ny(), target.nz(), 1.0f);
    for (size_t i = 0; i < target.size(); ++i)
      if (target.data()[i]) target_sdf.data()[i] = -1.0f;
    auto selected_fit = fit_recipe_masks(best.result.recipe, best.result.orient, target_sdf);
    if (!selected_fit) return report_error(selected_fit.error().context("test sample " + std::to_string(k)));
    auto true_fit = fit_recipe_masks(s->info.recipe, o, target_sdf);
    if (!true_fit) return report_error(true_fit.error().context("test sample " + std::to_string(k)));
    const bool equiv = same || selected_fit->iou >= kEquivalentIoU;
    iou.add(v);
    match.add(same ? 1 : 0);
    equivalent.add(equiv ? 1 : 0);
    reach.add(selected_fit->iou);
    truth_reach.add(true_fit->iou >= kEquivalentIoU ? 1 : 0);
    equivalent_by_recipe[id].add(equiv ? 1 : 0);
    seconds.add(secs);
    iou_by_radius[s->info.rounding].add(v);
    iou_by_recipe[id].add(v);
    match_by_recipe[id].add(same ? 1 : 0);
    rows.push_back({{"index", k}, {"recipe", std::string(1, id)}, {"rounding", s->info.rounding},
                    {"input_orientation", orientation_index(o)},
                    {"selected_recipe", std::string(1, recipe_at(best.result.recipe).id)},
                    {"selected_orientation", best.orientation_index}, {"iou", v}, {"equivalent", equiv},
                    {"selected_mask_fit_iou", selected_fit->iou}, {"true_mask_fit_iou", true_fit->iou}, {"seconds", secs}});
    std::fprintf(stderr, "\reval-heads: %d / %d  IoU %.3f", k + 1, a.n, iou.mean());
  }
  std::fprintf(stderr, "\n");
  std::printf("samples              %d (seed %llu, %s orientations tried)\n", a.n, (unsigned long long)a.seed,
              a.orientations.c_str());
  std::printf("voxel IoU            %.3f ± %.3f\n", iou.mean(), iou.sd());
  std::printf("recipe match         %.1f%%\n", 100 * match.mean());
  std::printf("equivalent match     %.1f%%  (the selected recipe expresses the part: mask fit IoU >= %.2f)\n",
              100 * equivalent.mean(), kEquivalentIoU);
  std::printf("selected recipe's reach  %.3f ± %.3f  (mask fit IoU with the target)\n", reach.mean(), reach.sd());
  std::printf("true recipe expressed    %.1f%%  (check of the mask fit: the true recipe's fit reaches %.2f)\n",
              100 * truth_reach.mean(), kEquivalentIoU);
  std::printf("seconds per input    %.3f\n", seconds.mean());
  for (const auto& [r, st] : iou_by_radius)
    std::printf("  radius %-4.1f        IoU %.3f ± %.3f  (%zu)\n", r, st.mean(), st.sd(), st.v.size());
  for (const auto& [id, st] : iou_by_recipe)
    std::printf("  recipe %c            IoU %.3f ± %.3f  match %5.1f%%  equivalent %5.1f%%  (%zu)\n", id, st.mean(), st.sd(),
                100 * match_by_recipe[id].mean(), 100 * equivalent_by_recipe[id].mean(), st.v.size());
  if (!a.json.empty()) {
    nlohmann::json out = {{"weights", weights}, {"seed", a.seed}, {"n", a.n}, {"orientations", a.orientations},
                          {"iou_mean", iou.mean()}, {"iou_sd", iou.sd()}, {"recipe_match", match.mean()},
                          {"equivalent_match", equivalent.mean()}, {"selected_reach_mean", reach.mean()},
                          {"true_recipe_expressed", truth_reach.mean()},
                          {"seconds_mean", seconds.mean()}, {"samples", rows}};
    if (auto st = write_file_atomic(a.json, out.dump(1) + "\n"); !st) return report_error(st.error());
  }
  return kExitOk;
}

}  // namespace

void register_eval_heads_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval-heads", "Score the network's selected head on held-out synthetic parts");
  cmd->add_option("-n", args->n, "Number of test parts")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--seed", args->seed, "Synthetic stream (default: the test seed)")->capture_default_str();
  cmd->add_option("--weights", args->weights, "Network weights (default: assets/weights/extrusion_net.pt)");
  cmd->add_option("--orientations", args->orientations, "Orientations to try: 3, 6 or 12")->capture_default_str();
  cmd->add_option("--json", args->json, "Write per-sample results and the summary as JSON");
  cmd->callback([args, &exit_code] { exit_code = run_eval(*args); });
}

}  // namespace prismcad::app
