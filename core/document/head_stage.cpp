#include "core/document/head_stage.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "core/infer/pair_search.h"
#include "core/mesh/marching_cubes.h"
#include "core/recipe/orientation.h"
#include "core/recipe/recipe.h"

namespace prismcad {

int HeadGallery::find(int recipe, int orientation) const {
  for (size_t i = 0; i < ranking.pairs.size(); ++i)
    if (ranking.pairs[i].result.recipe == recipe && ranking.pairs[i].orientation_index == orientation) return int(i);
  return -1;
}

Expected<std::shared_ptr<const HeadGallery>> compute_head_gallery(const ExtrusionNet& net, const Grid3f& sdf,
                                                                  const HeadStageOptions& opt,
                                                                  const Progress& progress,
                                                                  const CanonicalGrid* canonical,
                                                                  std::shared_ptr<const FineOccupancy> fine) {
  progress.report(0.0, "canonical grid");
  auto canon = canonical ? Expected<CanonicalGrid>(*canonical) : to_canonical(sdf);
  if (!canon) return canon.error().context("head ranking: canonical grid");
  if (progress.cancelled()) return Error(ErrorKind::Cancelled, "head ranking cancelled");
  progress.report(0.05, "network");
  HeadSelectionOptions hs;
  hs.orientations = opt.orientations;
  hs.rank = opt.rank;
  hs.keep_phi = true;
  hs.keep_profiles = true;
  // rank_heads runs the whole batch at once: cancellation is seen when it returns.
  auto ranking = rank_heads(net, canon->sdf, hs);
  if (!ranking) return ranking.error();
  if (progress.cancelled()) return Error(ErrorKind::Cancelled, "head ranking cancelled");
  // Every pair's synthesis score (core/infer/pair_search.h) beside its BCE; under
  // RankCriterion::Synthesis the gallery is ordered by it (BCE breaking ties).
  if (opt.synthesis) {
    progress.report(0.5, "pair search");
    const auto& orients = all_orientations();
    std::vector<std::vector<double>> bce(size_t(recipe_count()), std::vector<double>(orients.size(), -1.0));
    for (const RankedHead& p : ranking->pairs) bce[size_t(p.result.recipe)][size_t(p.orientation_index)] = p.result.bce;
    auto scored = synthesize_pairs(canon->sdf, {}, bce);
    if (!scored) return scored.error().context("head ranking: pair search");
    std::map<std::pair<int, int>, double> bits;
    for (const PairSynthesis& q : *scored) bits[{q.recipe, q.orientation}] = q.bits;
    for (RankedHead& p : ranking->pairs) p.synthesis_bits = bits[{p.result.recipe, p.orientation_index}];
    if (opt.rank == RankCriterion::Synthesis)
      std::stable_sort(ranking->pairs.begin(), ranking->pairs.end(), [](const RankedHead& a, const RankedHead& b) {
        if (a.synthesis_bits != b.synthesis_bits) return a.synthesis_bits < b.synthesis_bits;
        return a.result.bce < b.result.bce;
      });
  }
  if (progress.cancelled()) return Error(ErrorKind::Cancelled, "head ranking cancelled");
  auto g = std::make_shared<HeadGallery>();
  g->canonical = std::move(*canon);
  g->fine = std::move(fine);
  g->ranking = std::move(*ranking);
  if (opt.surfaces) {
    auto t0 = std::chrono::steady_clock::now();
    const size_t n = g->ranking.pairs.size();
    g->surfaces.resize(n);
    const CanonicalTransform& t = g->canonical.transform;
    for (size_t i = 0; i < n; ++i) {
      if (progress.cancelled()) return Error(ErrorKind::Cancelled, "head ranking cancelled");
      progress.report(0.7 + 0.3 * double(i) / double(n), "surfaces");
      Grid3f phi = phi_in_input_frame(g->ranking.pairs[i]);
      phi.set_origin(t.offset);
      phi.set_spacing(Vec3d{t.scale, t.scale, t.scale});
      auto mesh = marching_cubes(phi);
      if (!mesh) return mesh.error().context("head ranking: surface of pair " + std::to_string(i));
      g->surfaces[i] = std::move(*mesh);
    }
    g->surface_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  progress.report(1.0, "done");
  return std::shared_ptr<const HeadGallery>(std::move(g));
}

Expected<std::shared_ptr<const ProfileStage>> compute_profile_stage(const RankedHead& pair,
                                                                   const ProfileLoopOptions& loop_opt) {
  const HeadResult& r = pair.result;
  const Recipe& recipe = recipe_at(r.recipe);
  const int n = recipe.num_extrusions();
  const std::string where = std::string("profiles of recipe ") + recipe.id;
  if (int(r.profiles.size()) != n || int(r.starts.size()) != n || int(r.ends.size()) != n)
    return Error(ErrorKind::InvalidValue, where + ": the pair carries no profiles or envelopes");
  auto st = std::make_shared<ProfileStage>();
  st->recipe = r.recipe;
  st->orientation = pair.orientation_index;
  // The decoded arrays, recovered from the per-extrusion signed ones (each array is some extrusion's
  // start or end times a sign of +-1).
  std::vector<std::vector<float>> arrays(size_t(recipe.num_arrays()));
  for (int i = 0; i < n; ++i) {
    const ExtrusionSpec& ex = recipe.extrusions[size_t(i)];
    auto put = [&](const PlaneRef& ref, const std::vector<float>& a) {
      if (ref.array < 0 || ref.array >= int(arrays.size()) || !arrays[size_t(ref.array)].empty()) return;
      std::vector<float> v(a.size());
      for (size_t k = 0; k < a.size(); ++k) v[k] = a[k] * ref.sign;
      arrays[size_t(ref.array)] = std::move(v);
    };
    put(ex.start, r.starts[size_t(i)]);
    put(ex.end, r.ends[size_t(i)]);
  }
  auto planes = extrusion_planes(recipe, arrays);
  for (int i = 0; i < n; ++i) {
    ExtrusionProfile e;
    e.extrusion = i;
    e.image = r.profiles[size_t(i)];
    e.start = r.starts[size_t(i)];
    e.end = r.ends[size_t(i)];
    if (planes) {
      e.planes_ok = true;
      e.start_plane = planes->extrusions[size_t(i)].first;
      e.end_plane = planes->extrusions[size_t(i)].second;
    } else {
      e.planes_error = planes.error().message;
    }
    auto loops = extract_profile_loops(e.image, loop_opt);
    if (loops) e.loops = std::move(*loops);
    else e.loops_error = loops.error().message;
    st->extrusions.push_back(std::move(e));
  }
  return std::shared_ptr<const ProfileStage>(std::move(st));
}

}  // namespace prismcad
