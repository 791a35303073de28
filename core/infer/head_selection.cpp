#include "core/infer/head_selection.h"

#include <algorithm>
#include <chrono>

#include "core/recipe/recipe.h"

namespace prismcad {

std::vector<Orientation> orientation_set(OrientationSet set) {
  switch (set) {
    case OrientationSet::Paper3: return paper_orientations();
    case OrientationSet::Permutations6: return permutation_orientations();
    case OrientationSet::All12: return all_orientations();
  }
  return all_orientations();
}

Expected<OrientationSet> parse_orientation_set(const std::string& s) {
  if (s == "3" || s == "paper") return OrientationSet::Paper3;
  if (s == "6" || s == "permutations") return OrientationSet::Permutations6;
  if (s == "12" || s == "all") return OrientationSet::All12;
  return Error(ErrorKind::InvalidValue, "orientation set '" + s + "' is not 3, 6 or 12");
}

Expected<RankCriterion> parse_rank_criterion(const std::string& s) {
  if (s == "bce") return RankCriterion::Bce;
  if (s == "iou") return RankCriterion::Iou;
  if (s == "synthesis") return RankCriterion::Synthesis;
  return Error(ErrorKind::InvalidValue, "ranking criterion '" + s + "' is not bce, iou or synthesis");
}

double iou_rank_score(const HeadResult& r) {
  return double(r.iou) - kExtrusionPenalty * double(recipe_at(r.recipe).num_extrusions() - 1);
}

Expected<HeadRanking> rank_heads(const ExtrusionNet& net, const Grid3f& canonical_sdf,
                                 const HeadSelectionOptions& options) {
  const std::vector<Orientation> orients = orientation_set(options.orientations);
  EvaluateOptions eo;
  eo.keep_phi = options.keep_phi;
  eo.keep_profiles = options.keep_profiles;
  auto t0 = std::chrono::steady_clock::now();
  auto results = net.evaluate(canonical_sdf, orients, eo);
  if (!results) return results.error().context("head selection");
  HeadRanking ranking;
  ranking.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ranking.pairs.reserve(results->size());
  for (auto& r : *results) {
    RankedHead p;
    p.orientation_index = orientation_index(r.orient);
    p.result = std::move(r);
    ranking.pairs.push_back(std::move(p));
  }
  if (options.rank == RankCriterion::Iou)
    std::stable_sort(ranking.pairs.begin(), ranking.pairs.end(), [](const RankedHead& a, const RankedHead& b) {
      const double sa = iou_rank_score(a.result), sb = iou_rank_score(b.result);
      return sa != sb ? sa > sb : a.result.bce < b.result.bce;
    });
  else
    std::stable_sort(ranking.pairs.begin(), ranking.pairs.end(),
                     [](const RankedHead& a, const RankedHead& b) { return a.result.bce < b.result.bce; });
  return ranking;
}

Grid3f phi_in_input_frame(const RankedHead& pair) { return from_recipe_frame(pair.result.phi, pair.result.orient); }

}  // namespace prismcad
