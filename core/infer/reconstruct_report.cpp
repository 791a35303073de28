// ReconstructResult::report_json: what `prismcad reconstruct --report` writes.
#include <nlohmann/json.hpp>

#include "core/infer/reconstruct.h"

namespace prismcad {

namespace {

nlohmann::json pair_json(const RankedHead& p) {
  return {{"recipe", std::string(1, recipe_at(p.result.recipe).id)},
          {"recipe_index", p.result.recipe},
          {"orientation", p.orientation_index},
          {"orientation_name", p.result.orient.name()},
          {"bce", p.result.bce},
          {"iou", p.result.iou},
          {"synthesis_bits", p.synthesis_bits},
          {"synthesized", p.synthesized}};
}

}  // namespace

std::string ReconstructResult::report_json() const {
  nlohmann::json j;
  j["format"] = "prismcad.reconstruct_report";
  j["version"] = 1;
  j["valid"] = valid;
  j["model_iou"] = model_iou;
  if (!model.extrusions.empty()) j["model_recipe"] = std::string(1, recipe_at(model.recipe).id);
  if (pair >= 0 && size_t(pair) < ranking.pairs.size()) j["chosen"] = pair_json(ranking.pairs[size_t(pair)]);
  nlohmann::json ranked = nlohmann::json::array();
  for (size_t i = 0; i < ranking.pairs.size() && i < 10; ++i) ranked.push_back(pair_json(ranking.pairs[i]));
  j["ranking_top10"] = ranked;
  j["pairs_ranked"] = ranking.pairs.size();
  nlohmann::json ls = nlohmann::json::array();
  for (const LoopResult& l : loops) {
    nlohmann::json cs = nlohmann::json::array();
    for (const LoopCandidate& c : l.candidates)
      cs.push_back({{"template", c.template_name},
                    {"variation", c.variation},
                    {"quarter_turns", c.quarter_turns},
                    {"embedding_distance", c.embedding_distance},
                    {"pose_iou", c.pose_iou},
                    {"fitted", c.fitted},
                    {"fitted_iou", c.fitted_iou}, {"score", c.score},
                    {"boundary_rms", c.boundary_rms}, {"boundary_cost", c.boundary_cost}});
    ls.push_back({{"extrusion", l.extrusion},
                  {"component", l.component},
                  {"hole", l.hole},
                  {"pixels", l.pixels},
                  {"from_input", l.from_input},
                  {"chosen", l.chosen},
                  {"seconds", l.seconds},
                  {"candidates", cs}});
  }
  j["loops"] = ls;
  j["repairs"] = repairs;
  j["relations"] = relations;
  j["refine"] = {{"iou_before", refine.iou_before}, {"iou_after", refine.iou_after}, {"evaluations", refine.evaluations},
                 {"rounds", refine.rounds}, {"ms", refine.ms}, {"changes", refine.changes}};
  if (refine.fine.n > 0)
    j["refine"]["fine"] = {{"n", refine.fine.n},           {"iou_before", refine.fine.iou_before}, {"iou_after", refine.fine.iou_after},
                           {"evaluations", refine.fine.evaluations}, {"rounds", refine.fine.rounds}, {"ms", refine.fine.ms},
                           {"changes", refine.fine.changes},  {"guarded", refine.fine.guarded}, {"exact_faces", refine.fine.exact_faces}, {"exact_edges", refine.fine.exact_edges}, {"exact_arcs", refine.fine.exact_arcs},
                           {"corner_fillets", refine.fine.corner_fillets}, {"hole_radii", refine.fine.hole_radii},
                           {"iou64_before", refine.fine.iou64_before}, {"iou64_after", refine.fine.iou64_after}};
  if (!solid.empty()) {
    const CadValidity& v = solid.validity();
    const Box3d& b = solid.bounds();
    j["solid"] = {{"valid", v.valid},
                  {"failed_check", v.failed_check},
                  {"shape_fixed", v.shape_fixed},
                  {"solids", v.solids},
                  {"faces", v.faces},
                  {"volume", solid.volume()},
                  {"bounds", {b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z}}};
  }
  j["timings_ms"] = {{"network", timings.network_ms}, {"search", timings.search_ms}, {"loops", timings.loops_ms}, {"retrieval", timings.retrieval_ms},
                     {"fit", timings.fit_ms},         {"refine", timings.refine_ms}, {"cad", timings.cad_ms},     {"total", timings.total_ms}};
  if (timings.fine_ms > 0) j["timings_ms"]["fine"] = timings.fine_ms;
  return j.dump(2) + "\n";
}

}  // namespace prismcad
