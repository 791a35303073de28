// prismcad bench-equal: the false-fire rate of the cross-loop rule equal_circle_holes
// (core/model/model_repair.h: hole circles of one sketch whose diameters differ by at most 3 % are made
// equal by EqualRadius constraints) on synthetic parts, where the truth is known exactly.
//
// Parts: `prismcad synth`'s generator (core/data/synth.h) with the test seed (never trained on) and a
// fixed rounding radius; only parts whose truth has at least two circular loops in one extrusion are
// kept (the rule cannot be right or wrong elsewhere; --all keeps every part), until --n are kept.
// Each is reconstructed from its input SDF in the canonical (= recipe) frame with the default options.
// Pairs the rule made: in each sketch of the reconstructed model, the EqualRadius constraints between
// two circles that the sketch's template does not have (the template's own equalities, such as
// plate_with_two_holes's, are the template's and not the rule's). Each circle of such a pair is
// placed in the canonical frame and matched to the truth's circular loops with the design-intent test
// (core/eval/intent_score.h circle_matches: parallel plane, centre within 2 % and radius within 15 %
// of the part's 60 voxels; the closest match). A pair is
//   right      both circles match two different truth circles whose radii agree within 1 %;
//   false      both match, and the truth radii differ by more than 1 %: the rule fired falsely;
//   unmatched  a circle of the pair matches no truth circle (the hole itself is wrong).
// Printed: parts, reconstructed, parts where the rule fired, pairs right / false / unmatched, the
// false-fire rate false / (right + false), and the truth radius ratios of the false pairs.
#include "app/cmd_bench_equal.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "app/cli_common.h"
#include "app/cmd_reconstruct.h"
#include "core/common/atomic_file.h"
#include "core/data/synth.h"
#include "core/eval/intent_score.h"
#include "core/infer/reconstruct.h"
#include "core/recipe/recipe.h"
#include "core/sketch/template_library.h"

namespace prismcad::app {
namespace {

struct BenchEqualArgs {
  int n = 100;
  uint64_t seed = kTestSeed;
  double rounding = 0;
  bool all = false;
  std::string json;
};

// The truth's circular loops of a synthetic model, in the canonical frame (voxel units); per extrusion
// the count, for the filter.
std::vector<IntentCircle> truth_circles(const SynthModel& m, int* most_in_one) {
  std::vector<IntentCircle> out;
  *most_in_one = 0;
  const Recipe& recipe = recipe_at(m.recipe);
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    const Axis axis = recipe.extrusions[i].axis;
    Profile p;
    for (const SynthLoop& l : m.extrusions[i].loops) p.loops.push_back(l.loop);
    const auto loops = circular_loops(p);
    *most_in_one = std::max(*most_in_one, int(loops.size()));
    Vec3d normal{0, 0, 0};
    normal[int(axis)] = 1.0;
    for (const auto& [c, r] : loops) out.push_back({profile_point(axis, c, m.extrusions[i].start), normal, r});
  }
  return out;
}

// Circle `index` of sketch `s` of extrusion `e` of `m`, in the canonical frame (m.transform identity).
IntentCircle model_circle(const ParametricModel& m, const ModelExtrusion& e, const ModelSketch& s, int index) {
  const SketchCircle& c = s.sketch.circles[size_t(index)];
  const Vec2d uv = s.translation + s.sketch.pos(c.center) * s.scale;
  const Vec3d centre = model_recipe_to_world(m, profile_point(e.axis, uv, e.start));
  const Vec3d along = model_recipe_to_world(m, profile_point(e.axis, uv, e.start + 1.0));
  return {centre, normalized(along - centre), c.radius * s.scale};
}

int closest_truth(const IntentCircle& r, const std::vector<IntentCircle>& truth, double size) {
  int best = -1;
  double cost = 1e300;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (!circle_matches(truth[i], r, size)) continue;
    const double k = norm(truth[i].center - r.center) / size + std::fabs(truth[i].radius - r.radius) / truth[i].radius;
    if (k < cost) {
      cost = k;
      best = int(i);
    }
  }
  return best;
}

// Circle pairs joined by an EqualRadius constraint, as sorted index pairs.
std::set<std::pair<int, int>> equal_pairs(const Sketch& sk) {
  std::set<std::pair<int, int>> out;
  for (const Constraint& c : sk.constraints)
    if (c.kind == ConstraintKind::EqualRadius && c.refs.size() == 2 && c.refs[0].kind == EntityKind::Circle &&
        c.refs[1].kind == EntityKind::Circle)
      out.insert({std::min(c.refs[0].index, c.refs[1].index), std::max(c.refs[0].index, c.refs[1].index)});
  return out;
}

int run_bench_equal(const BenchEqualArgs& a) {
  auto lib = LoopLibrary::load(PRISMCAD_ASSETS_DIR);
  if (!lib) return report_error(lib.error());
  auto templates = load_template_library(std::string(PRISMCAD_ASSETS_DIR) + "/templates");
  if (!templates) return report_error(templates.error());
  auto reconstructor = Reconstructor::load(default_reconstruct_assets());
  if (!reconstructor) return report_error(reconstructor.error());
  SynthOptions so;
  so.rounding = a.rounding;
  const SynthGenerator gen(*lib, so);
  const double size = 60.0;  // the synthetic part's longest side, voxels (synth_model.h normalize_model)

  int parts = 0, reconstructed = 0, fired_parts = 0, right = 0, wrong = 0, unmatched = 0, drawn = 0;
  nlohmann::json false_pairs = nlohmann::json::array();
  for (uint64_t k = 0; parts < a.n && k < uint64_t(a.n) * 50; ++k) {
    auto s = gen.generate(a.seed, k);
    if (!s) continue;
    ++drawn;
    int most = 0;
    const std::vector<IntentCircle> truth = truth_circles(s->model, &most);
    if (!a.all && most < 2) continue;
    ++parts;
    auto r = reconstructor->run(s->sample.input_sdf, CanonicalTransform{});
    if (!r || !r->valid) continue;
    ++reconstructed;
    bool fired = false;
    const ParametricModel& m = r->model;
    for (const ModelExtrusion& e : m.extrusions)
      for (const ModelSketch& ms : e.sketches) {
        const Sketch* t = templates->find(ms.template_name);
        const std::set<std::pair<int, int>> own = t ? equal_pairs(*t) : std::set<std::pair<int, int>>{};
        for (const auto& [i, j] : equal_pairs(ms.sketch)) {
          if (own.count({i, j})) continue;
          fired = true;
          const IntentCircle ci = model_circle(m, e, ms, i), cj = model_circle(m, e, ms, j);
          const int ti = closest_truth(ci, truth, size), tj = closest_truth(cj, truth, size);
          if (ti < 0 || tj < 0 || ti == tj) {
            ++unmatched;
            continue;
          }
          const double ri = truth[size_t(ti)].radius, rj = truth[size_t(tj)].radius;
          if (std::fabs(ri - rj) <= 0.01 * std::max(ri, rj)) {
            ++right;
          } else {
            ++wrong;
            false_pairs.push_back({{"sample", k}, {"template", ms.template_name}, {"truth_radii", {ri, rj}},
                                   {"result_radius", ci.radius}});
          }
        }
      }
    fired_parts += fired;
  }
  const int judged = right + wrong;
  std::printf("synthetic parts (seed %llu, rounding %g, %s): %d of %d drawn, %d reconstructed\n",
              static_cast<unsigned long long>(a.seed), a.rounding, a.all ? "all" : "with >= 2 circles in one extrusion", parts,
              drawn, reconstructed);
  std::printf("equal_circle_holes fired in %d parts: %d pairs made equal, %d right, %d false, %d unmatched\n", fired_parts,
              right + wrong + unmatched, right, wrong, unmatched);
  std::printf("false-fire rate (false / judged pairs): %s\n",
              judged ? (std::to_string(wrong) + " / " + std::to_string(judged) + " = " +
                        std::to_string(100.0 * double(wrong) / double(judged)) + " %")
                           .c_str()
                     : "no pair judged");
  for (const auto& f : false_pairs)
    std::printf("  false: sample %d (%s): truth radii %.3f and %.3f voxels\n", f["sample"].get<int>(),
                f["template"].get<std::string>().c_str(), f["truth_radii"][0].get<double>(), f["truth_radii"][1].get<double>());
  if (!a.json.empty()) {
    const nlohmann::json j = {{"seed", a.seed},         {"rounding", a.rounding}, {"parts", parts},   {"drawn", drawn},
                              {"reconstructed", reconstructed}, {"fired_parts", fired_parts}, {"right", right},
                              {"false", wrong},         {"unmatched", unmatched}, {"false_pairs", false_pairs}};
    if (Status st = write_file_atomic(a.json, j.dump(1) + "\n"); !st) return report_error(st.error());
  }
  return 0;
}

}  // namespace

void register_bench_equal_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BenchEqualArgs>();
  auto* cmd = app.add_subcommand("bench-equal",
                                 "Measure how often equal_circle_holes makes holes equal that are not equal in the truth (synthetic parts)");
  cmd->add_option("--n", args->n, "Parts to reconstruct")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", args->seed, "Synthetic stream (default: the test seed, never trained on)")->capture_default_str();
  cmd->add_option("--rounding", args->rounding, "Rounding radius of the inputs, voxels")->check(CLI::Range(0.0, 32.0))->capture_default_str();
  cmd->add_flag("--all", args->all, "Keep every part, not only those with two or more circles in one extrusion");
  cmd->add_option("--json", args->json, "Write the counts and the false pairs as JSON");
  cmd->callback([args, &exit_code] { exit_code = run_bench_equal(*args); });
}

}  // namespace prismcad::app
