// Intent, the third stage of Reconstructor::run (reconstruct_stages.h): the choices that make the
// model read as designed rather than as fitted: a loop's candidate chosen by the input's surface
// (loop_choice.h), cross-loop consistency (model_repair.h: planes, concentric circles, equal holes),
// and the relations across loops and extrusions (core/model/design_intent.h: symmetric, aligned and
// equally edge-distant holes, bores concentric with bosses, through holes as one feature).
#include <algorithm>
#include <cstdio>
#include <limits>
#include <set>

#include "core/infer/polygon_sketch.h"
#include "core/infer/reconstruct_stages.h"
#include "core/model/model_repair.h"

namespace prismcad {
namespace reconstruct_stages {

/// The loop choice of loop_choice.h: the candidates within the IoU window of the best (the best-scored
/// of each template, at most max_candidates) are refitted to `field` and scored; the lowest cost moves
/// to the front (the others keep their order).
void choose_by_boundary(LoopResult& lr, const Grid2f& field, const LoopChoiceOptions& opt) {
  if (!opt.enabled || lr.candidates.empty()) return;
  double best_iou = 0;
  for (const LoopCandidate& c : lr.candidates) best_iou = std::max(best_iou, c.fitted_iou);
  std::vector<size_t> pick;
  std::set<std::string> seen;
  for (size_t i = 0; i < lr.candidates.size() && int(pick.size()) < opt.max_candidates; ++i) {
    const LoopCandidate& c = lr.candidates[i];
    // A polygon with arcs and one of straight edges are two shapes: both are compared.
    const std::string key = c.template_name + (c.sketch.sketch.arcs.empty() ? "" : " with arcs");
    if (c.fitted_iou < best_iou - opt.iou_window || !seen.insert(key).second) continue;
    pick.push_back(i);
  }
  std::vector<BoundaryScore> scores;
  std::vector<ModelSketch> pixel_fits;  // the sketches as the pixel fits left them
  for (size_t i : pick) {
    LoopCandidate& c = lr.candidates[i];
    pixel_fits.push_back(c.sketch);
    scores.push_back(score_boundary(c.sketch, field, opt));
    c.boundary_rms = scores.back().rms;
    c.boundary_cost = scores.back().cost;
  }
  // An outline with arcs that traces the mask worse than the straight one (needs_surface) stays only
  // where the surface shows the straight outline's boundary (its RMS below half the clamp) and the arcs
  // lie about as close to the surface as it does (polygon_arcs_rms), both ways: the arcs' boundary to
  // the surface, and the straight outline, which follows the surface, to the arcs (a notch the arcs
  // cut across is far from them, though their own boundary is near the surface everywhere); else it
  // is dropped.
  std::vector<char> drop(lr.candidates.size(), 0);
  for (size_t a = 0; a < pick.size(); ++a) {
    if (!lr.candidates[pick[a]].needs_surface) continue;
    bool keep = false;
    for (size_t b = 0; b < pick.size(); ++b) {
      const LoopCandidate& cb = lr.candidates[pick[b]];
      if (cb.template_name == polygon_template_name() && cb.sketch.sketch.arcs.empty())
        keep = scores[b].rms < 0.5 * opt.clamp && scores[a].rms <= scores[b].rms + opt.polygon_arcs_rms &&
               boundary_gap_rms(cb.sketch.placed_profile(), lr.candidates[pick[a]].sketch.placed_profile(), opt) <=
                   scores[b].rms + opt.polygon_arcs_rms;
    }
    if (!keep) {
      scores[a].cost = std::numeric_limits<double>::infinity();
      drop[pick[a]] = 1;
    }
  }
  const int k = choose_boundary(scores);
  for (size_t i = 0; i < lr.candidates.size(); ++i)
    if (lr.candidates[i].needs_surface && std::find(pick.begin(), pick.end(), i) == pick.end()) drop[i] = 1;
  auto remove_dropped = [&] {
    size_t out = 0;
    for (size_t i = 0; i < lr.candidates.size(); ++i) {
      if (drop[i]) continue;
      if (out != i) lr.candidates[out] = std::move(lr.candidates[i]);
      ++out;
    }
    lr.candidates.resize(out);
  };
  if (k < 0 || drop[pick[size_t(k)]]) {
    for (size_t q = 0; q < pick.size(); ++q) lr.candidates[pick[q]].sketch = std::move(pixel_fits[q]);
    remove_dropped();
    return;
  }
  // The winner keeps its boundary refit when that explains the surface closely (RMS at most
  // opt.place_rms: a sub-voxel placement, e.g. a hole's true diameter); the others, and a winner whose
  // boundary stays far from the surface (a rounded input the template does not describe), keep their
  // pixel fits (the refinement fits them to the model's IoU next).
  for (size_t q = 0; q < pick.size(); ++q)
    if (int(q) != k || scores[q].rms > opt.place_rms) lr.candidates[pick[q]].sketch = std::move(pixel_fits[q]);
  const size_t w = pick[size_t(k)];
  std::rotate(lr.candidates.begin(), lr.candidates.begin() + long(w), lr.candidates.begin() + long(w) + 1);
  std::rotate(drop.begin(), drop.begin() + long(w), drop.begin() + long(w) + 1);
  remove_dropped();
  lr.chosen = 0;
}

void apply_design_intent(ParametricModel& m, const ReconstructOptions& opt, std::vector<std::string>& notes) {
  if (!opt.snap) return;
  const RepairReport pl = snap_planes(m, opt.repair.snap);
  const RepairReport ci = snap_concentric_circles(m, opt.repair.snap);
  const RepairReport eq = equal_circle_holes(m, opt.repair.snap);
  for (const RepairReport* r : {&pl, &ci, &eq})
    for (const RepairAction& a : r->actions) notes.push_back("consistency: " + a.what);
}

std::vector<std::string> relations_for(ParametricModel& m, const Grid3f* input, const DesignIntentOptions& o,
                                       std::vector<std::string>& notes) {
  ModelScore score;
  if (input)
    score = [input](const ParametricModel& x) {
      Expected<double> v = model_input_iou(x, *input);
      return v ? *v : 0.0;
    };
  const DesignIntentReport di = prismcad::apply_design_intent(m, o, score);
  std::vector<std::string> out;
  for (const AppliedRelation& a : di.applied) {
    char iou[48] = "";
    if (score) std::snprintf(iou, sizeof(iou), " [model IoU %+.2g]", a.score_change);
    out.push_back(a.rule + ": " + a.what + iou);
    notes.push_back("relation " + out.back());
  }
  for (const std::string& r : di.rejected) notes.push_back("relation " + r);
  return out;
}

}  // namespace reconstruct_stages
}  // namespace prismcad
