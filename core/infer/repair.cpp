// Repair, the last stage of Reconstructor::run (reconstruct_stages.h): a prepared model built with
// build_repair.h's repairs, then with a loop's next candidate swapped in (build_with_swaps); and the
// public rebuild_with_candidate.
#include "core/infer/reconstruct_stages.h"

namespace prismcad {
namespace reconstruct_stages {

/// "pair F/o1": how repairs name a (head, orientation) pair.
std::string pair_tag(const RankedHead& pair) {
  return std::string("pair ") + recipe_at(pair.result.recipe).id + "/o" + std::to_string(pair.orientation_index);
}

/// The loop whose swap to its next candidate loses the least fitted IoU, or -1 when none is left.
int next_swap(const std::vector<LoopResult>& loops) {
  int best = -1;
  double best_loss = 1e300;
  for (size_t i = 0; i < loops.size(); ++i) {
    const LoopResult& l = loops[i];
    const size_t next = size_t(l.chosen) + 1;
    if (next >= l.candidates.size()) continue;
    const double loss = l.candidates[size_t(l.chosen)].score - l.candidates[next].score;
    if (loss < best_loss) {
      best_loss = loss;
      best = int(i);
    }
  }
  return best;
}

/// Builds the model of `res` (its loops' chosen candidates, prepared by prepare_model), with the
/// repairs of build_repair.h, then (up to `swaps` times) the next candidate of a loop. Fills model,
/// solid, valid, refine, repairs.
Status build_with_swaps(ReconstructResult& res, const ReconstructOptions& opt, int swaps) {
  const RankedHead& pair = res.ranking.pairs[size_t(res.pair)];
  const std::string tag = pair_tag(pair);
  for (int attempt = 0; attempt <= swaps; ++attempt) {
    Expected<PreparedModel> prep = prepare_model(pair, res.loops, res.transform, res.input.get(), opt, res.timings, res.fine.get());
    if (!prep) {
      res.repairs.push_back(tag + ": " + prep.error().message);
      return {};  // planes failed: no swap of sketches helps
    }
    for (auto& n : prep->notes) res.repairs.push_back(tag + ": " + n);
    res.refine = prep->refine;
    auto tc = Clock::now();
    auto b = build_solid_repaired(prep->model, opt.repair);
    ParametricModel* built = &prep->model;
    if (!b && prep->model.has_hole_features()) {
      res.repairs.push_back(tag + ": the model with its hole features gives no valid solid (" + b.error().message + "); building it without them");
      prep->model = prep->without_holes;
      b = build_solid_repaired(prep->model, opt.repair);
    }
    if (!b && prep->refined) {
      res.repairs.push_back(tag + ": the refined model gives no valid solid (" + b.error().message + "); building the unrefined one");
      built = &prep->unrefined;
      res.refine = RefineReport();
      b = build_solid_repaired(prep->unrefined, opt.repair);
    }
    res.timings.cad_ms += ms_since(tc);
    if (b) {
      for (const auto& a : b->report.actions) res.repairs.push_back(tag + ": " + a.what);
      res.model = b->model;
      res.solid = b->solid;
      res.valid = true;
      res.relations = built == &prep->model ? prep->relations : std::vector<std::string>{};
      return {};
    }
    res.model = *built;
    res.repairs.push_back(tag + ": " + b.error().message);
    const int li = next_swap(res.loops);
    if (li < 0 || attempt == swaps) break;
    LoopResult& l = res.loops[size_t(li)];
    ++l.chosen;
    res.repairs.push_back(tag + ": extrusion " + std::to_string(l.extrusion) + (l.hole ? " hole" : " loop") + " of component " +
                          std::to_string(l.component) + ": next candidate " + l.candidates[size_t(l.chosen)].template_name +
                          " (fitted IoU " + std::to_string(l.candidates[size_t(l.chosen)].fitted_iou) + ")");
  }
  return {};
}

}  // namespace reconstruct_stages
}  // namespace prismcad

namespace prismcad {

using namespace reconstruct_stages;

Expected<ReconstructResult> rebuild_with_candidate(const ReconstructResult& r, int loop, int candidate,
                                                   const ReconstructOptions& opt) {
  if (loop < 0 || size_t(loop) >= r.loops.size())
    return Error(ErrorKind::InvalidValue, "swap: loop " + std::to_string(loop) + " out of range (" + std::to_string(r.loops.size()) + " loops)");
  if (candidate < 0 || size_t(candidate) >= r.loops[size_t(loop)].candidates.size())
    return Error(ErrorKind::InvalidValue, "swap: candidate " + std::to_string(candidate) + " out of range (" +
                                              std::to_string(r.loops[size_t(loop)].candidates.size()) + " candidates)");
  ReconstructResult out = r;
  out.loops[size_t(loop)].chosen = candidate;
  out.solid = CadSolid();
  out.valid = false;
  out.repairs.push_back("swap: loop " + std::to_string(loop) + " -> candidate " + std::to_string(candidate) + " (" +
                        out.loops[size_t(loop)].candidates[size_t(candidate)].template_name + ")");
  out.timings.cad_ms = 0;
  if (auto st = build_with_swaps(out, opt, 0); !st) return st.error();
  return out;
}

}  // namespace prismcad
