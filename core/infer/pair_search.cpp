// Pair search, the first stage of Reconstructor::run (reconstruct_stages.h): which (recipe,
// orientation) pairs are fitted and built, in which order.
#include "core/infer/reconstruct_stages.h"
#include "core/recipe/orientation.h"

namespace prismcad {
namespace reconstruct_stages {

Expected<std::vector<int>> pair_order(const Reconstructor::Impl& im, const Grid3f& canonical_sdf, const ReconstructOptions& opt,
                                      HeadRanking& ranking) {
  std::vector<int> order;
  if (opt.head >= 0) {
    if (opt.head >= recipe_count()) return Error(ErrorKind::InvalidValue, "reconstruct: head " + std::to_string(opt.head) + " out of range");
    if (opt.orientation >= int(all_orientations().size()))
      return Error(ErrorKind::InvalidValue, "reconstruct: orientation " + std::to_string(opt.orientation) + " out of range (0-11)");
    int found = -1;
    for (size_t i = 0; i < ranking.pairs.size() && found < 0; ++i) {
      const RankedHead& p = ranking.pairs[i];
      if (p.result.recipe == opt.head && (opt.orientation < 0 || p.orientation_index == opt.orientation)) found = int(i);
    }
    if (found < 0) {  // an orientation outside the evaluated set: decode that one pair
      EvaluateOptions eo;
      eo.heads = {opt.head};
      eo.keep_phi = opt.keep_phi;
      eo.keep_profiles = true;
      auto extra = im.net.evaluate(canonical_sdf, {all_orientations()[size_t(opt.orientation)]}, eo);
      if (!extra) return extra.error();
      RankedHead p;
      p.result = std::move(extra->front());
      p.orientation_index = opt.orientation;
      ranking.pairs.push_back(std::move(p));
      found = int(ranking.pairs.size()) - 1;
    }
    order.push_back(found);
  } else {
    for (int i = 0; i < int(ranking.pairs.size()); ++i) order.push_back(i);
  }

  return order;
}

int best_single_extrusion_pair(const HeadRanking& ranking, int axis) {
  for (size_t i = 0; i < ranking.pairs.size(); ++i) {
    const RankedHead& p = ranking.pairs[i];
    if (p.result.recipe == 0 && p.result.orient.src[2] == axis) return int(i);
  }
  return -1;
}

}  // namespace reconstruct_stages
}  // namespace prismcad
