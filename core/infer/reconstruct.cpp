// Reconstructor::load and run(): run() calls the stages of reconstruct_stages.h in order (pair search,
// profile fitting, intent, assembly, repair); the stages live in files of their own.
#include "core/infer/reconstruct.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "core/infer/reconstruct_stages.h"
#include "core/infer/compose_sketch.h"
#include "core/infer/through_holes.h"
#include "core/recipe/orientation.h"
#include "core/sketch/variations_io.h"

namespace prismcad {

using namespace reconstruct_stages;

Expected<Reconstructor> Reconstructor::load(const ReconstructAssets& assets) {
  DeviceOptions dev;
  dev.threads = 0;
  auto net = ExtrusionNet::load(assets.extrusion_weights, dev);
  if (!net) return net.error();
  auto ae = ProfileAutoencoder::load(assets.profile_weights, dev);
  if (!ae) return ae.error();
  auto impl = std::make_shared<Impl>(std::move(*net), std::move(*ae));
  auto index = read_retrieval_index(assets.retrieval_index);
  if (!index) return index.error();
  if (index->dim != impl->ae.options().embedding)
    return Error(ErrorKind::Format, assets.retrieval_index + ": embeddings of size " + std::to_string(index->dim) +
                                        " but the autoencoder gives " + std::to_string(impl->ae.options().embedding) +
                                        " (rebuild it with prismcad templates index)");
  if (auto fp = file_fingerprint(assets.profile_weights); fp && !index->weights_fingerprint.empty() && *fp != index->weights_fingerprint)
    return Error(ErrorKind::Format, assets.retrieval_index + ": built with other autoencoder weights than " +
                                        assets.profile_weights + " (rebuild it with prismcad templates index)");
  impl->index = std::move(*index);
  auto lib = load_template_library(assets.template_dir);
  if (!lib) return lib.error();
  impl->lib = std::move(*lib);
  auto vars = read_variations(assets.template_dir + "/variations.json");
  if (!vars) return vars.error();
  std::map<std::pair<std::string, int>, const SketchVariation*> by_key;
  for (const SketchVariation& v : vars->variations) by_key[{v.template_name, v.index}] = &v;
  std::map<std::string, const VariationTemplateInfo*> info;
  for (const auto& t : vars->templates) info[t.name] = &t;
  for (const RetrievalEntry& e : impl->index.entries) {
    const Sketch* t = impl->lib.find(e.template_name);
    auto v = by_key.find({e.template_name, e.variation});
    auto ti = info.find(e.template_name);
    if (!t || v == by_key.end() || ti == info.end())
      return Error(ErrorKind::Format, assets.retrieval_index + ": entry " + e.template_name + " #" + std::to_string(e.variation) +
                                          " is not in the template library (rebuild it with prismcad templates index)");
    auto key = std::make_pair(e.template_name, e.quarter_turns);
    if (!impl->turned.count(key)) impl->turned.emplace(key, turn_sketch(*t, e.quarter_turns));
    impl->entry_template.push_back(&impl->turned.at(key));
    std::vector<std::pair<std::string, double>> values;
    for (size_t i = 0; i < ti->second->parameters.size() && i < v->second->parameters.size(); ++i)
      values.emplace_back(ti->second->parameters[i], v->second->parameters[i]);
    impl->entry_values.push_back(std::move(values));
    if (e.variation == 0 && e.quarter_turns == 0) impl->default_entry.emplace(e.template_name, int(impl->entry_values.size()) - 1);
  }
  return Reconstructor(impl);
}


Expected<ReconstructResult> Reconstructor::run(const Grid3f& canonical_sdf, const CanonicalTransform& transform,
                                               const ReconstructOptions& given, const Progress* progress,
                                               std::shared_ptr<const FineOccupancy> fine) const {
  ReconstructOptions opt = given;
  // A voxel grid's round corners may be its rounding (ReconstructOptions::round_corners): only a
  // surface's, whose fine input keeps its faces, are drawn as they show.
  const bool surface = fine && std::any_of(fine->faces.begin(), fine->faces.end(), [](const auto& f) { return !f.empty(); });
  opt.round_corners = opt.round_corners && surface;
  const Impl& im = *impl_;
  auto t0 = Clock::now();
  ReconstructResult res;
  res.transform = transform;
  res.input = std::make_shared<const Grid3f>(canonical_sdf);
  res.fine = std::move(fine);
  if (canonical_sdf.nx() != 64 || canonical_sdf.ny() != 64 || canonical_sdf.nz() != 64)
    return Error(ErrorKind::InvalidValue, "reconstruct: the canonical grid must be 64^3");
  if (std::none_of(canonical_sdf.data(), canonical_sdf.data() + canonical_sdf.size(), [](float v) { return v < 0; }))
    return Error(ErrorKind::InvalidValue, "reconstruct: the input has no inside voxel (an empty part)");
  if (progress) progress->report(0.0, "network");
  HeadSelectionOptions hs;
  hs.orientations = opt.orientations;
  hs.rank = opt.rank;
  hs.keep_phi = opt.keep_phi;
  hs.keep_profiles = true;
  auto ranking = rank_heads(im.net, canonical_sdf, hs);
  if (!ranking) return ranking.error();
  res.ranking = std::move(*ranking);
  res.timings.network_ms = res.ranking.seconds * 1000.0;

  // Pair search: the order in which pairs are tried (an override first, then the ranking).
  auto order_or = pair_order(im, canonical_sdf, opt, res.ranking);
  if (!order_or) return order_or.error();
  const std::vector<int> order = std::move(*order_or);

  // Pairs are fitted and prepared (loops, input profiles, refinement) in rank order, compare_pairs of
  // them that decode loops, plus the best-ranked single extrusion (recipe A) along each input axis;
  // they are then built in the order of their models' IoU with the input until one gives a valid
  // solid. When none does, the next-ranked pairs follow, up to max_pairs fitted in all.
  struct Trial {
    int pair = 0;
    std::vector<LoopResult> loops;
    PreparedModel prep;  ///< quick preparation (planes searched, sketches as fitted): the ranking key
    double bits = 0;     ///< synthesis: fitted_bits of prep.model (the ranking key there), with the holes it fills
    /// synthesis with a fine input: the input axes of the round through holes of the input that
    /// prep.model fills, one entry per hole
    std::vector<int> filled_axes;
  };
  std::vector<bool> tried(res.ranking.pairs.size(), false);
  auto fit_trial = [&](int index, std::vector<Trial>& pool) -> Expected<bool> {
    tried[size_t(index)] = true;
    const RankedHead& pair = res.ranking.pairs[size_t(index)];
    const std::string tag = pair_tag(pair);
    auto att = fit_pair(im, pair, opt, res.timings, progress);
    if (!att) return att.error();
    if (!att->failure.empty()) {
      res.repairs.push_back(tag + ": " + att->failure);
      return false;
    }
    if (opt.input_profiles) {
      auto ti = Clock::now();
      const double counted = res.timings.loops_ms + res.timings.retrieval_ms + res.timings.fit_ms;
      std::vector<std::string> notes;
      const Status st = input_profile_loops(im, pair, att->loops, canonical_sdf, transform, opt, res.timings, notes, res.fine.get());
      if (!st) return st.error();
      for (auto& n : notes) res.repairs.push_back(tag + ": " + n);
      // The fits of the new loops count as fitting; the searches and optimal profiles as refinement.
      res.timings.refine_ms += ms_since(ti) - (res.timings.loops_ms + res.timings.retrieval_ms + res.timings.fit_ms - counted);
    }
    Trial t;
    t.pair = index;
    t.loops = std::move(att->loops);
    auto prep = prepare_model(pair, t.loops, transform, res.input.get(), quick_options(opt), res.timings);
    if (prep) t.prep = std::move(*prep);
    pool.push_back(std::move(t));
    return true;
  };

  // A single extrusion straight from the input (profile_fitting.cpp fit_single). No decoded loop is
  // fitted: the decoded profile of a head the network did not rank first is rarely the closer one.
  auto fit_single_trial = [&](int index, std::vector<Trial>& pool, const ReconstructOptions& o) -> Status {
    tried[size_t(index)] = true;
    const RankedHead& pair = res.ranking.pairs[size_t(index)];
    auto fitted_loops = fit_single(im, pair, canonical_sdf, transform, o, res.timings, res.fine.get());
    if (!fitted_loops) return fitted_loops.error();
    if (fitted_loops->empty()) return {};
    Trial t;
    t.pair = index;
    t.loops = std::move(*fitted_loops);
    auto prep = prepare_model(pair, t.loops, transform, res.input.get(), quick_options(o), res.timings);
    if (prep) t.prep = std::move(*prep);
    res.repairs.push_back(pair_tag(pair) + ": one extrusion from the input's profile (model IoU " + std::to_string(t.prep.iou) + ")");
    pool.push_back(std::move(t));
    return {};
  };

  // A model against the fine input, voxelized there once: how well it explains the input, its IoU
  // with the fine input (a thin part's 64³ grid is a voxel thick where the part is thinner; without a
  // fine input, `grid_iou`, its IoU with the 64³ grid), and with `holes` the input axes of the round
  // through holes of the fine input that it fills (through_holes.h), one entry per hole.
  struct FineCheck {
    double iou = 0;
    std::vector<int> filled_axes;
  };
  // A model's hole features (hole_features.h) are left out: the search judges a recipe by its own
  // extrusions, and the one kept gets its hole features when it is built.
  // The fine input's round through holes in a recipe frame, found once per orientation (every trial
  // the search scores asks for them).
  std::deque<std::pair<Orientation, std::vector<ThroughHole>>> holes_by_frame;
  auto input_holes = [&](const Orientation& o, const FineOccupancy& recipe_input) -> const std::vector<ThroughHole>& {
    for (const auto& [frame, found] : holes_by_frame)
      if (frame == o) return found;
    holes_by_frame.emplace_back(o, round_through_holes(recipe_input));
    return holes_by_frame.back().second;
  };
  auto fine_check = [&](const ParametricModel& with_holes, double grid_iou, bool holes) {
    FineCheck fc{grid_iou, {}};
    if (!res.fine || res.fine->empty() || with_holes.extrusions.empty()) return fc;
    ParametricModel recipe_only;
    if (with_holes.has_hole_features()) {
      recipe_only = with_holes;
      recipe_only.extrusions.resize(with_holes.recipe_extrusions());
    }
    const ParametricModel& m = with_holes.has_hole_features() ? recipe_only : with_holes;
    auto ts = Clock::now();
    if (auto fv = FineModelVoxelizer::create(m, *res.fine)) {
      fc.iou = fv->iou();
      const std::vector<ThroughHole> none;
      const std::vector<ThroughHole>& th = holes ? input_holes(m.orientation, fv->input()) : none;
      if (!th.empty())
        for (int i : filled_holes(th, fv->occupancy())) fc.filled_axes.push_back(m.orientation.src[size_t(th[size_t(i)].axis)]);
    }
    if (holes) res.timings.search_ms += ms_since(ts);
    return fc;
  };
  auto explained = [&](const ParametricModel& m, double grid_iou) { return fine_check(m, grid_iou, false).iou; };
  // A pool trial's description length: fitted_bits of its model, with SynthesisOptions::
  // bits_per_missed_hole for each through hole it fills.
  auto score_trial = [&](Trial& t, const ReconstructOptions& o) -> Status {
    auto bits = fitted_bits(t.prep.model, canonical_sdf, o.synthesis);
    if (!bits) return bits.error();
    t.bits = *bits;
    if (o.synthesis.bits_per_missed_hole <= 0) return {};
    t.filled_axes = fine_check(t.prep.model, 0.0, true).filled_axes;
    t.bits += o.synthesis.bits_per_missed_hole * double(t.filled_axes.size());
    return {};
  };

  // Builds the pool's pairs in order until one gives a valid solid (repair.cpp build_with_swaps). The
  // first pair's result is kept when none is valid; the first valid one is the answer. With
  // `best_of`, every pair is built and the valid one that explains the input best is the answer.
  bool have = false;
  auto build_pool = [&](std::vector<Trial>& pool, bool best_of = false) -> Status {
    double best_explained = -1;
    if (progress) progress->report(0.85, "CAD");
      for (Trial& t : pool) {
        ReconstructResult trial;
        trial.transform = transform;
        trial.input = res.input;
        trial.fine = res.fine;
        trial.pair = t.pair;
        trial.loops = std::move(t.loops);
        std::swap(trial.ranking, res.ranking);
        trial.repairs = std::move(res.repairs);
        trial.timings = res.timings;
        const Status built = build_with_swaps(trial, opt, opt.max_candidate_swaps);
        std::swap(trial.ranking, res.ranking);
        res.repairs = std::move(trial.repairs);
        res.timings = trial.timings;
        if (!built) return built.error();
        if (!trial.model.extrusions.empty()) {
          auto iou = model_input_iou(trial.model, canonical_sdf);
          trial.model_iou = iou ? *iou : 0.0;
        }
        const std::string tag = pair_tag(res.ranking.pairs[size_t(t.pair)]);
        const double trial_explained = best_of && trial.valid ? explained(trial.model, trial.model_iou) : -1;
        if (best_of && trial.valid && best_explained >= 0 && trial_explained <= best_explained) {
          res.repairs.push_back(tag + ": built (IoU with the input " + std::to_string(trial_explained).substr(0, 5) + "), not kept");
          continue;
        }
        // The first pair's result is kept when none is valid; the first valid one is the answer.
        if (!have || trial.valid) {
          res.pair = trial.pair;
          res.loops = std::move(trial.loops);
          res.model = std::move(trial.model);
          res.solid = trial.solid;
          res.valid = trial.valid;
          res.model_iou = trial.model_iou;
          res.refine = trial.refine;
          res.relations = std::move(trial.relations);
          have = true;
        }
        if (trial.valid && best_of) {
          best_explained = trial_explained;
          res.repairs.push_back(tag + ": built (IoU with the input " + std::to_string(trial_explained).substr(0, 5) + ")");
          continue;
        }
        if (trial.valid) {
          if (pool.size() > 1) res.repairs.push_back(tag + ": kept (model IoU " + std::to_string(trial.model_iou) + ")");
          break;
        }
        res.repairs.push_back(tag + ": no valid solid; trying the next pair");
      }
    return {};
  };

  // Synthesis (RankCriterion::Synthesis, pair_search.h): the best-scored pairs with their loops fitted
  // from the synthesis's profiles, built in the order of their fitted models' description length.
  if (opt.rank == RankCriterion::Synthesis && opt.head < 0) {
    if (progress) progress->report(0.15, "pair search");
    // One round: the classes synthesis_pairs picks under `o` (those of `taken` left out) fitted,
    // ordered by their fitted bits and built until one is valid (the wider round: all built, the one
    // that explains the input best kept).
    std::vector<SynthesizedPair> taken;
    auto synthesis_round = [&](const ReconstructOptions& o, bool wider) -> Status {
      auto ts = Clock::now();
      auto synth = synthesis_pairs(canonical_sdf, o, res.ranking, taken);
      if (!synth) return synth.error();
      res.timings.search_ms += ms_since(ts);
      tried.resize(res.ranking.pairs.size(), false);
      std::vector<Trial> pool;
      for (const SynthesizedPair& sp : *synth) {
        if (progress && progress->cancelled()) return Error(ErrorKind::Cancelled, "reconstruct: cancelled");
        taken.push_back(sp);
        tried[size_t(sp.pair)] = true;
        const RankedHead& pair = res.ranking.pairs[size_t(sp.pair)];
        const std::string tag = pair_tag(pair);
        auto loops = fit_synthesized(im, pair, sp.fit, canonical_sdf, o, res.timings, res.fine.get());
        if (!loops) return loops.error();
        if (loops->empty()) {
          res.repairs.push_back(tag + ": the synthesis profile of the base gives no loop");
          continue;
        }
        Trial t;
        t.pair = sp.pair;
        t.loops = std::move(*loops);
        auto prep = prepare_model(pair, t.loops, transform, res.input.get(), quick_options(o), res.timings);
        if (!prep) {
          res.repairs.push_back(tag + ": " + prep.error().message);
          continue;
        }
        t.prep = std::move(*prep);
        if (Status st = score_trial(t, o); !st) return st.error();
        pool.push_back(std::move(t));
      }
      // Through holes (SynthesisOptions::bits_per_missed_hole): when the best model fills holes of
      // the input, the single extrusion along each of their axes competes too (in the round that
      // weighs single extrusions: the wider search leaves them out).
      auto shortest = [&pool]() -> const Trial& {
        return *std::min_element(pool.begin(), pool.end(), [](const Trial& a, const Trial& b) { return a.bits < b.bits; });
      };
      if (!pool.empty() && o.synthesis.bits_per_missed_hole > 0 && o.synthesis_single) {
        std::vector<int> axes = shortest().filled_axes;
        std::sort(axes.begin(), axes.end());
        axes.erase(std::unique(axes.begin(), axes.end()), axes.end());
        for (int axis : axes) {
          bool have_single = false;
          for (const Trial& t : pool) {
            const RankedHead& p = res.ranking.pairs[size_t(t.pair)];
            have_single = have_single || (p.result.recipe == 0 && p.result.orient.src[2] == axis);
          }
          const int single = best_single_extrusion_pair(res.ranking, axis);
          if (have_single || single < 0) continue;
          const size_t before = pool.size();
          if (Status st = fit_single_trial(single, pool, o); !st) return st.error();
          if (pool.size() == before) continue;
          if (Status st = score_trial(pool.back(), o); !st) return st.error();
        }
      }
      // A model with fewer extrusions than the best carries the part's shape in fewer sketches with
      // more sides each, and as fitted (before refinement) their placement is the furthest off: its
      // preparation is refined like the one that is built, and scored again.
      if (!pool.empty() && o.synthesis_refine_simpler) {
        const size_t best_extrusions = shortest().prep.model.extrusions.size();
        for (Trial& t : pool) {
          if (t.prep.model.extrusions.empty() || t.prep.model.extrusions.size() >= best_extrusions) continue;
          const RankedHead& pair = res.ranking.pairs[size_t(t.pair)];
          auto refined = prepare_model(pair, t.loops, transform, res.input.get(), o, res.timings);
          if (!refined) continue;
          Trial r;
          r.prep = std::move(*refined);
          if (Status st = score_trial(r, o); !st) return st.error();
          if (r.bits >= t.bits) continue;
          t.prep = std::move(r.prep);
          t.bits = r.bits;
          t.filled_axes = std::move(r.filled_axes);
        }
      }
      auto bce_of = [&](const Trial& t) {
        const double b = res.ranking.pairs[size_t(t.pair)].result.bce;
        return b < 0 ? 1e300 : b;
      };
      std::stable_sort(pool.begin(), pool.end(), [&](const Trial& a, const Trial& b) {
        if (a.bits != b.bits) return a.bits < b.bits;
        return bce_of(a) < bce_of(b);
      });
      // Models within less than one parameter's bits of the best are the same length at the code's
      // resolution (SynthesisOptions::tie_bits): the network's BCE orders them.
      if (!pool.empty()) {
        size_t ties = 1;
        while (ties < pool.size() && pool[ties].bits - pool.front().bits < o.synthesis.tie_bits) ++ties;
        std::stable_sort(pool.begin(), pool.begin() + long(ties), [&](const Trial& a, const Trial& b) { return bce_of(a) < bce_of(b); });
      }
      std::string line = "pairs by fitted bits (synthesis):";
      for (const Trial& t : pool)
        line += " " + pair_tag(res.ranking.pairs[size_t(t.pair)]).substr(5) + " " + std::to_string(long(std::lround(t.bits))) +
                " (IoU " + std::to_string(t.prep.iou).substr(0, 5) +
                (t.filled_axes.empty() ? std::string()
                                       : ", fills " + std::to_string(t.filled_axes.size()) + " through hole" +
                                             (t.filled_axes.size() > 1 ? "s" : "")) +
                ")";
      res.repairs.push_back(line);
      // The wider round is judged by how well its model explains the input (its IoU with the
      // fine input): every pair is built, the best kept.
      return build_pool(pool, wider);
    };
    if (Status st = synthesis_round(opt, false); !st) return st.error();
    // A model that fills round through holes of the input also gets the wider search: a plate's holes
    // need the plate as an extrusion of its own when a rib or boss stands on it.
    const bool count_holes = opt.synthesis.bits_per_missed_hole > 0;
    const FineCheck first_check = res.valid ? fine_check(res.model, res.model_iou, count_holes) : FineCheck{1.0, {}};
    const double first_explained = first_check.iou;
    const int first_filled = int(first_check.filled_axes.size());
    if (res.valid && (first_explained < opt.synthesis_retry_below || first_filled > 0) &&
        opt.synthesis_wide_combinations > opt.synthesis.max_combinations) {
      // The model kept explains the input poorly: search again with more plane assignments per pair
      // (a join or cut along another axis gets the layer planes too) and keep the model that explains
      // the input better by a clear margin (synthesis_retry_margin).
      struct Kept {
        int pair;
        std::vector<LoopResult> loops;
        ParametricModel model;
        CadSolid solid;
        double model_iou;
        RefineReport refine;
        std::vector<std::string> relations;
      } first{res.pair, std::move(res.loops), std::move(res.model), res.solid, res.model_iou, res.refine, std::move(res.relations)};
      ReconstructOptions wide = opt;
      wide.synthesis.max_combinations = opt.synthesis_wide_combinations;
      wide.synthesis_single = false;
      res.repairs.push_back((first_explained < opt.synthesis_retry_below
                                 ? "IoU with the input " + std::to_string(first_explained).substr(0, 5) + " below " +
                                       std::to_string(opt.synthesis_retry_below).substr(0, 4)
                                 : "the model fills " + std::to_string(first_filled) + " round through hole" + (first_filled > 1 ? "s" : "") +
                                       " of the input") +
                            ": the pair search again with up to " + std::to_string(wide.synthesis.max_combinations) +
                            " plane assignments per pair");
      have = false;
      res.valid = false;
      if (Status st = synthesis_round(wide, true); !st) return st.error();
      const FineCheck wide_check = res.valid ? fine_check(res.model, res.model_iou, first_filled > 0) : FineCheck{0.0, {}};
      const double wide_explained = wide_check.iou;
      // Kept when it explains the input clearly better, or fills fewer of its through holes and
      // explains it about as well (synthesis_hole_tolerance).
      const int wide_filled = res.valid && first_filled > 0 ? int(wide_check.filled_axes.size()) : first_filled;
      const bool better_fit = wide_explained > first_explained + opt.synthesis_retry_margin;
      const bool fewer_holes = wide_filled < first_filled && wide_explained >= first_explained - opt.synthesis_hole_tolerance;
      if (res.valid && (better_fit || fewer_holes)) {
        res.repairs.push_back(pair_tag(res.ranking.pairs[size_t(res.pair)]) + ": kept from the wider search (IoU with the input " +
                              std::to_string(wide_explained).substr(0, 5) + " against " + std::to_string(first_explained).substr(0, 5) +
                              (fewer_holes ? "; fills " + std::to_string(wide_filled) + " through holes against " + std::to_string(first_filled)
                                           : std::string()) + ")");
      } else {
        res.pair = first.pair;
        res.loops = std::move(first.loops);
        res.model = std::move(first.model);
        res.solid = first.solid;
        res.valid = true;
        res.model_iou = first.model_iou;
        res.refine = first.refine;
        res.relations = std::move(first.relations);
        have = true;
        res.repairs.push_back("the wider search explains the input no better (IoU " + std::to_string(wide_explained).substr(0, 5) +
                              "): the first model kept");
      }
    }
  }

  size_t next = 0;
  int fitted = 0;
  bool first_round = true;
  while (!res.valid) {
    std::vector<Trial> pool;
    const int target = first_round ? std::max(1, opt.compare_pairs) : fitted + 1;
    while (next < order.size() && fitted < std::min(target, std::max(1, opt.max_pairs))) {
      if (progress && progress->cancelled()) return Error(ErrorKind::Cancelled, "reconstruct: cancelled");
      if (progress) progress->report(0.2 + 0.6 * double(fitted) / double(std::max(1, opt.max_pairs)), "sketches");
      auto ok = fit_trial(order[next++], pool);
      if (!ok) return ok.error();
      if (*ok) ++fitted;
    }
    double best_prepared = 0;
    for (const Trial& t : pool) best_prepared = std::max(best_prepared, t.prep.iou);
    if (first_round && opt.single_extrusion_pairs && opt.input_profiles && opt.head < 0 &&
        best_prepared < opt.single_extrusion_below) {
      // The best-ranked recipe A pair for each input axis as recipe z (not counted in max_pairs).
      for (int axis = 0; axis < 3; ++axis) {
        const int best = best_single_extrusion_pair(res.ranking, axis);
        if (best < 0 || tried[size_t(best)]) continue;
        if (progress && progress->cancelled()) return Error(ErrorKind::Cancelled, "reconstruct: cancelled");
        if (Status ok = fit_single_trial(best, pool, opt); !ok) return ok.error();
      }
    }
    first_round = false;
    if (pool.empty()) break;
    std::stable_sort(pool.begin(), pool.end(), [](const Trial& a, const Trial& b) { return a.prep.iou > b.prep.iou; });
    if (pool.size() > 1) {
      std::string line = "pairs by model IoU:";
      for (const Trial& t : pool)
        line += " " + pair_tag(res.ranking.pairs[size_t(t.pair)]).substr(5) + " " + std::to_string(t.prep.iou).substr(0, 5);
      res.repairs.push_back(line);
    }
    if (Status st = build_pool(pool); !st) return st.error();
    if (fitted >= std::max(1, opt.max_pairs) || next >= order.size()) break;
  }
  if (!have) res.pair = order.empty() ? 0 : order.front();
  if (order.empty()) res.repairs.push_back("the network ranked no pair");
  if (!have && !order.empty()) res.repairs.push_back("no pair decodes a loop in every extrusion");
  res.timings.total_ms = ms_since(t0);
  if (progress) progress->report(1.0, "done");
  return res;
}

Expected<LoopResult> Reconstructor::fit_loop(const Grid2u8& mask, const Grid2f& sdf, const RasterFrame& frame,
                                             const ReconstructOptions& opt, LoopTimings* timings) const {
  LoopTimings t;
  auto t0 = Clock::now();
  auto emb = impl_->ae.encode({sdf});
  if (!emb) return emb.error().context("fit loop: embedding");
  t.embed_ms = ms_since(t0);
  LoopResult lr = fit_one(*impl_, mask, frame, emb->front(), opt, t, &sdf);
  if (timings) *timings = t;
  return lr;
}

std::string Reconstructor::template_family(const std::string& name) const {
  const Sketch* s = impl_->lib.find(name);
  return s ? s->family : std::string();
}

}  // namespace prismcad
