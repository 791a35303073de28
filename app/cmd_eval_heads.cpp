// prismcad eval-heads: generates held-out synthetic parts (test seed), turns each into a random one of
// the 12 orientations (so the orientation search is exercised), ranks every head x orientation and
// scores the selected pair: IoU of its φ < 0 against the unrounded target, whether its recipe is the
// true one or an equivalent one, and the time per input; mean ± sd overall, per rounding radius and
// per recipe.
//
// Two diagnostics separate the decoders from the ranking: the true recipe's best-ranked pair (its
// IoU with the target and its rank: is the right head decoded well, and is it chosen?) and the best
// pair by IoU with the target (what a perfect ranking of these decodings would reach); and, as an
// alternative ranking, the pair whose φ < 0 has the highest IoU with the input's occupancy.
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
#include "core/voxel/occupancy.h"

namespace prismcad::app {
namespace {

struct EvalArgs {
  std::string weights, json, orientations = "6", rank = "bce";
  int n = 100;
  uint64_t seed = kTestSeed;
  bool all_pairs = false;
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

/// IoU of φ < 0 with the target occupancy; both are 64³ in the input frame, so voxel_iou cannot fail.
double occupancy_iou(const Grid3f& phi, const Grid3u8& target) { return *voxel_iou(occupancy_from_sdf(phi), target); }

int run_eval(const EvalArgs& a) {
  auto set = parse_orientation_set(a.orientations);
  if (!set) return report_error(set.error());
  auto rank = parse_rank_criterion(a.rank);
  if (!rank) return report_error(rank.error());
  const std::string weights = a.weights.empty() ? asset_path("weights/extrusion_net.pt") : a.weights;
  auto net = ExtrusionNet::load(weights);
  if (!net) return report_error(net.error());
  auto lib = LoopLibrary::load(asset_path(""));
  if (!lib) return report_error(lib.error());
  SynthGenerator gen(*lib, SynthOptions{});
  HeadSelectionOptions hopt;
  hopt.orientations = *set;
  hopt.rank = *rank;
  hopt.keep_profiles = false;

  Stat iou, match, equivalent, reach, truth_reach, seconds, true_iou, true_first, true_top3, oracle_iou, by_input_iou;
  std::map<double, Stat> iou_by_radius;
  std::map<char, Stat> iou_by_recipe, match_by_recipe, equivalent_by_recipe, true_iou_by_recipe, oracle_by_recipe;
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
    // The true recipe's best-ranked pair, and the pair closest to the target.
    int true_rank = 0;
    double true_v = 0, true_bce = 0, best_v = 0, by_input_v = 0, best_input_iou = -1;
    nlohmann::json pair_rows = nlohmann::json::array();
    for (size_t p = 0; p < ranking->pairs.size(); ++p) {
      const RankedHead& r = ranking->pairs[p];
      const double pv = p == 0 ? v : occupancy_iou(phi_in_input_frame(r), target);
      best_v = std::max(best_v, pv);
      if (r.result.iou > best_input_iou) best_input_iou = r.result.iou, by_input_v = pv;
      if (a.all_pairs)
        pair_rows.push_back({std::string(1, recipe_at(r.result.recipe).id), r.orientation_index, r.result.bce, r.result.iou, pv});
      if (true_rank == 0 && r.result.recipe == s->info.recipe) {
        true_rank = int(p) + 1;
        true_v = pv;
        true_bce = r.result.bce;
      }
    }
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
    true_iou.add(true_v);
    true_first.add(true_rank == 1 ? 1 : 0);
    true_top3.add(true_rank >= 1 && true_rank <= 3 ? 1 : 0);
    oracle_iou.add(best_v);
    by_input_iou.add(by_input_v);
    true_iou_by_recipe[id].add(true_v);
    oracle_by_recipe[id].add(best_v);
    seconds.add(secs);
    iou_by_radius[s->info.rounding].add(v);
    iou_by_recipe[id].add(v);
    match_by_recipe[id].add(same ? 1 : 0);
    rows.push_back({{"index", k}, {"recipe", std::string(1, id)}, {"rounding", s->info.rounding},
                    {"input_orientation", orientation_index(o)},
                    {"selected_recipe", std::string(1, recipe_at(best.result.recipe).id)},
                    {"selected_orientation", best.orientation_index}, {"iou", v}, {"equivalent", equiv},
                    {"selected_mask_fit_iou", selected_fit->iou}, {"true_mask_fit_iou", true_fit->iou},
                    {"selected_bce", best.result.bce}, {"true_recipe_rank", true_rank}, {"true_recipe_iou", true_v},
                    {"true_recipe_bce", true_bce}, {"best_pair_iou", best_v}, {"input_iou_ranked_iou", by_input_v}, {"seconds", secs}});
    if (a.all_pairs) rows.back()["pairs"] = std::move(pair_rows);
    std::fprintf(stderr, "\reval-heads: %d / %d  IoU %.3f", k + 1, a.n, iou.mean());
  }
  std::fprintf(stderr, "\n");
  std::printf("samples              %d (seed %llu, %s orientations tried, ranked by %s)\n", a.n, (unsigned long long)a.seed,
              a.orientations.c_str(), a.rank.c_str());
  std::printf("voxel IoU            %.3f ± %.3f\n", iou.mean(), iou.sd());
  std::printf("recipe match         %.1f%%\n", 100 * match.mean());
  std::printf("equivalent match     %.1f%%  (the selected recipe expresses the part: mask fit IoU >= %.2f)\n",
              100 * equivalent.mean(), kEquivalentIoU);
  std::printf("selected recipe's reach  %.3f ± %.3f  (mask fit IoU with the target)\n", reach.mean(), reach.sd());
  std::printf("true recipe expressed    %.1f%%  (check of the mask fit: the true recipe's fit reaches %.2f)\n",
              100 * truth_reach.mean(), kEquivalentIoU);
  std::printf("true recipe's pair   IoU %.3f ± %.3f, ranked first %.1f%%, in the top 3 %.1f%%  (its best-ranked orientation)\n",
              true_iou.mean(), true_iou.sd(), 100 * true_first.mean(), 100 * true_top3.mean());
  std::printf("best pair by IoU     %.3f ± %.3f  (a perfect ranking of these decodings)\n", oracle_iou.mean(), oracle_iou.sd());
  std::printf("ranked by input IoU  %.3f ± %.3f  (the pair whose φ < 0 best overlaps the input instead of the lowest BCE)\n",
              by_input_iou.mean(), by_input_iou.sd());
  std::printf("seconds per input    %.3f\n", seconds.mean());
  for (const auto& [r, st] : iou_by_radius)
    std::printf("  radius %-4.1f        IoU %.3f ± %.3f  (%zu)\n", r, st.mean(), st.sd(), st.v.size());
  for (const auto& [id, st] : iou_by_recipe)
    std::printf("  recipe %c            IoU %.3f ± %.3f  match %5.1f%%  equivalent %5.1f%%  true pair IoU %.3f  best pair IoU %.3f  (%zu)\n",
                id, st.mean(), st.sd(), 100 * match_by_recipe[id].mean(), 100 * equivalent_by_recipe[id].mean(),
                true_iou_by_recipe[id].mean(), oracle_by_recipe[id].mean(), st.v.size());
  if (!a.json.empty()) {
    nlohmann::json out = {{"weights", weights}, {"seed", a.seed}, {"n", a.n}, {"orientations", a.orientations}, {"rank", a.rank},
                          {"iou_mean", iou.mean()}, {"iou_sd", iou.sd()}, {"recipe_match", match.mean()},
                          {"equivalent_match", equivalent.mean()}, {"selected_reach_mean", reach.mean()},
                          {"true_recipe_expressed", truth_reach.mean()}, {"true_recipe_iou_mean", true_iou.mean()},
                          {"true_recipe_first", true_first.mean()}, {"true_recipe_top3", true_top3.mean()},
                          {"best_pair_iou_mean", oracle_iou.mean()}, {"input_iou_ranked_iou_mean", by_input_iou.mean()},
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
  cmd->add_option("--rank", args->rank, kRankOptionHelp)->capture_default_str();
  cmd->add_option("--json", args->json, "Write per-sample results and the summary as JSON");
  cmd->add_flag("--all-pairs", args->all_pairs,
                "Also write every pair of every sample to the JSON, in rank order: [recipe, orientation, BCE, IoU "
                "with the input, IoU with the target]");
  cmd->callback([args, &exit_code] { exit_code = run_eval(*args); });
}

}  // namespace prismcad::app
