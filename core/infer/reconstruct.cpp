#include "core/infer/reconstruct.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "core/infer/compose_sketch.h"
#include "core/infer/planes.h"
#include "core/infer/refine_model.h"
#include "core/infer/retrieval.h"
#include "core/model/model_repair.h"
#include "core/net/profile_autoencoder.h"
#include "core/recipe/assemble.h"
#include "core/recipe/orientation.h"
#include "core/sketch/rasterize.h"
#include "core/sketch/solver.h"
#include "core/sketch/template_library.h"
#include "core/sketch/variations_io.h"

namespace prismcad {

struct Reconstructor::Impl {
  ExtrusionNet net;
  ProfileAutoencoder ae;
  RetrievalIndex index;
  TemplateLibrary lib;
  /// Per index entry: its template (turned) and the variation's dimension values.
  std::vector<const Sketch*> entry_template;
  std::vector<std::vector<std::pair<std::string, double>>> entry_values;
  std::map<std::pair<std::string, int>, Sketch> turned;  ///< (template, quarter turns) -> turned template
  std::map<std::string, int> default_entry;  ///< template -> entry of its variation 0, not turned

  Impl(ExtrusionNet n, ProfileAutoencoder a) : net(std::move(n)), ae(std::move(a)) {}
};

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// The recipe's decoded arrays (recipe.arrays order) from per-extrusion start / end arrays (shared
/// planes applied, as a HeadResult holds them).
std::vector<std::vector<float>> decoded_arrays(const Recipe& recipe, const std::vector<std::vector<float>>& starts,
                                               const std::vector<std::vector<float>>& ends) {
  std::vector<std::vector<float>> arrays(size_t(recipe.num_arrays()));
  std::vector<bool> done(arrays.size(), false);
  for (int e = 0; e < recipe.num_extrusions(); ++e) {
    const ExtrusionSpec& x = recipe.extrusions[size_t(e)];
    for (int side = 0; side < 2; ++side) {
      const PlaneRef& ref = side == 0 ? x.start : x.end;
      const std::vector<float>& v = side == 0 ? starts[size_t(e)] : ends[size_t(e)];
      if (ref.array < 0 || done[size_t(ref.array)]) continue;
      std::vector<float> a(v.size());
      for (size_t k = 0; k < v.size(); ++k) a[k] = ref.sign * v[k];
      arrays[size_t(ref.array)] = std::move(a);
      done[size_t(ref.array)] = true;
    }
  }
  return arrays;
}

/// The recipe made of the extrusions `keep` of `recipe` (same axes and Booleans, in order), or -1.
/// A recipe whose second extrusion decodes nothing is the recipe without it: F (z+, x join) with an
/// empty join is A.
int reduced_recipe_of(const Recipe& recipe, const std::vector<int>& keep) {
  if (keep.empty() || keep.front() != 0) return -1;
  if (int(keep.size()) == recipe.num_extrusions()) return recipe.index;
  for (int e = 0; e < recipe.num_extrusions(); ++e)  // intersecting with nothing leaves nothing
    if (std::find(keep.begin(), keep.end(), e) == keep.end() && recipe.extrusions[size_t(e)].op == BoolOp::Intersect) return -1;
  // The array behind side s (0 start, 1 end) of extrusion e.
  auto array_of = [](const Recipe& r, int e, int side) {
    return side == 0 ? r.extrusions[size_t(e)].start.array : r.extrusions[size_t(e)].end.array;
  };
  int best = -1, best_violations = 1 << 30, best_shares = -1;
  for (const Recipe& r : all_recipes()) {
    if (r.num_extrusions() != int(keep.size())) continue;
    bool same = true;
    for (size_t i = 0; i < keep.size() && same; ++i) {
      const ExtrusionSpec& a = r.extrusions[i];
      const ExtrusionSpec& b = recipe.extrusions[size_t(keep[i])];
      same = a.axis == b.axis && a.op == b.op;
    }
    if (!same) continue;
    // Planes r shares should be planes the full recipe shares too (else r would force them equal).
    int violations = 0, shares = 0;
    const int n = r.num_extrusions();
    for (int p = 0; p < 2 * n; ++p)
      for (int q = p + 1; q < 2 * n; ++q) {
        const bool shared_r = array_of(r, p / 2, p % 2) == array_of(r, q / 2, q % 2);
        const bool shared_full =
            array_of(recipe, keep[size_t(p / 2)], p % 2) == array_of(recipe, keep[size_t(q / 2)], q % 2);
        if (shared_r && !shared_full) ++violations;
        if (shared_r && shared_full) ++shares;
      }
    if (violations < best_violations || (violations == best_violations && shares > best_shares)) {
      best = r.index;
      best_violations = violations;
      best_shares = shares;
    }
  }
  return best;
}

/// Extrusions of the pair's recipe with at least one outer loop.
std::vector<int> kept_extrusions(const Recipe& recipe, const std::vector<LoopResult>& loops) {
  std::vector<int> keep;
  for (int e = 0; e < recipe.num_extrusions(); ++e) {
    bool any = false;
    for (const auto& l : loops) any = any || (l.extrusion == e && !l.hole);
    if (any) keep.push_back(e);
  }
  return keep;
}

bool better(const LoopCandidate& a, const LoopCandidate& b) {
  if (a.score != b.score) return a.score > b.score;
  return a.embedding_distance < b.embedding_distance;
}

}  // namespace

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

namespace {

struct PairAttempt {
  std::vector<LoopResult> loops;
  std::string failure;  ///< why the pair gave no candidates (empty when it did)
};

/// Search and fits of one loop whose embedding is `emb`.
LoopResult fit_one(const Reconstructor::Impl& im, const Grid2u8& mask, const RasterFrame& frame, const std::vector<float>& emb,
                   const ReconstructOptions& opt, Reconstructor::LoopTimings& t) {
  auto tl = Clock::now();
  LoopResult lr;
  auto hits = nearest_entries(im.index, emb, opt.retrieval_k);
  const size_t retrieved_count = hits.size();
  for (const std::string& name : opt.always_try) {
    auto it = im.default_entry.find(name);
    if (it == im.default_entry.end()) continue;
    bool present = false;
    for (const auto& h : hits)
      present = present || (im.index.entries[size_t(h.entry)].template_name == name && im.index.entries[size_t(h.entry)].quarter_turns == 0);
    if (present) continue;
    double d = 0;
    const float* e = im.index.embedding(size_t(it->second));
    for (int j = 0; j < im.index.dim && size_t(j) < emb.size(); ++j) d += (double(e[j]) - emb[size_t(j)]) * (double(e[j]) - emb[size_t(j)]);
    hits.push_back({it->second, std::sqrt(d)});
  }
  t.search_ms += ms_since(tl);
  auto tf = Clock::now();
  FitOptions pose = opt.fit;
  pose.fit_dimensions = false;
  pose.max_evaluations = opt.pose_evaluations;
  pose.restarts = 1;
  std::vector<size_t> entry_of;
  for (const RetrievalHit& h : hits) {
    const RetrievalEntry& e = im.index.entries[size_t(h.entry)];
    auto fr = fit_sketch(*im.entry_template[size_t(h.entry)], im.entry_values[size_t(h.entry)], mask, frame, pose);
    if (!fr) continue;  // a variation that does not solve as given: not a candidate
    LoopCandidate c;
    c.template_name = e.template_name;
    c.variation = e.variation;
    c.quarter_turns = e.quarter_turns;
    c.embedding_distance = h.distance;
    c.retrieved = size_t(&h - hits.data()) < retrieved_count;
    c.pose_iou = c.fitted_iou = fr->iou;
    c.sketch = std::move(fr->sketch);
    c.score = c.fitted_iou - opt.dimension_penalty * double(c.sketch.parameters.size());
    lr.candidates.push_back(std::move(c));
    entry_of.push_back(size_t(h.entry));
  }
  // The best by pose-only IoU get the full fit.
  std::vector<size_t> order(lr.candidates.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return better(lr.candidates[a], lr.candidates[b]); });
  const size_t nfit = std::min<size_t>(size_t(std::max(0, opt.fit_candidates)), order.size());
  for (size_t oi = 0; oi < nfit; ++oi) {
    LoopCandidate& c = lr.candidates[order[oi]];
    const size_t entry = entry_of[order[oi]];
    auto fr = fit_sketch(*im.entry_template[entry], im.entry_values[entry], mask, frame, opt.fit);
    if (!fr || fr->iou < c.pose_iou) continue;  // keep the pose-only fit when the full fit does no better
    c.fitted = true;
    c.fitted_iou = fr->iou;
    c.sketch = std::move(fr->sketch);
    c.score = c.fitted_iou - opt.dimension_penalty * double(c.sketch.parameters.size());
  }
  std::stable_sort(lr.candidates.begin(), lr.candidates.end(), better);
  t.fit_ms += ms_since(tf);
  lr.seconds = ms_since(tl) / 1000.0;
  return lr;
}

/// Loops, retrieval and fits of one pair.
Expected<PairAttempt> fit_pair(const Reconstructor::Impl& im, const RankedHead& pair, const ReconstructOptions& opt,
                               ReconstructTimings& t, const Progress* progress) {
  PairAttempt out;
  const HeadResult& r = pair.result;
  const Recipe& recipe = recipe_at(r.recipe);
  auto t0 = Clock::now();
  std::vector<ProfileLoop> loops;
  std::vector<int> loop_extrusion, empty;
  for (int e = 0; e < recipe.num_extrusions(); ++e) {
    if (size_t(e) >= r.profiles.size()) return Error(ErrorKind::InvalidValue, "reconstruct: the pair kept no profile images");
    auto pl = extract_profile_loops(r.profiles[size_t(e)], opt.loops);
    if (!pl) return pl.error().context("extrusion " + std::to_string(e));
    if (pl->loops.empty()) {
      empty.push_back(e);
      continue;
    }
    for (auto& l : pl->loops) {
      loops.push_back(std::move(l));
      loop_extrusion.push_back(e);
    }
  }
  t.loops_ms += ms_since(t0);
  if (!empty.empty()) {
    std::vector<int> keep;
    for (int e = 0; e < recipe.num_extrusions(); ++e)
      if (std::find(empty.begin(), empty.end(), e) == empty.end()) keep.push_back(e);
    if (reduced_recipe_of(recipe, keep) < 0) {
      out.failure = "extrusion " + std::to_string(empty.front()) + " decodes no loop" +
                    (empty.front() == 0 ? "" : " (and no recipe is the same without it)");
      return out;
    }
  }

  auto t1 = Clock::now();
  std::vector<Grid2f> sdfs;
  for (const auto& l : loops) sdfs.push_back(l.query_sdf);
  auto emb = im.ae.encode(sdfs);
  if (!emb) return emb.error().context("reconstruct: embedding loops");
  t.retrieval_ms += ms_since(t1);

  for (size_t li = 0; li < loops.size(); ++li) {
    if (progress && progress->cancelled()) return Error(ErrorKind::Cancelled, "reconstruct: cancelled");
    const ProfileLoop& loop = loops[li];
    Reconstructor::LoopTimings lt;
    LoopResult lr = fit_one(im, loop.query_mask, loop.frame, (*emb)[li], opt, lt);
    t.retrieval_ms += lt.search_ms;
    t.fit_ms += lt.fit_ms;
    lr.extrusion = loop_extrusion[li];
    lr.component = loop.component;
    lr.hole = loop.hole;
    lr.pixels = loop.pixels;
    if (lr.candidates.empty()) {
      out.failure = "extrusion " + std::to_string(lr.extrusion) + ": no retrieved template fits a loop";
      return out;
    }
    out.loops.push_back(std::move(lr));
  }
  return out;
}

Expected<ParametricModel> assemble(const RankedHead& pair, const std::vector<LoopResult>& loops, const CanonicalTransform& tr,
                                   std::vector<std::string>* notes) {
  const HeadResult& r = pair.result;
  const Recipe& full = recipe_at(r.recipe);
  // Extrusions that decode no loop are dropped when the recipe without them is one of the 18.
  const std::vector<int> keep = kept_extrusions(full, loops);
  const int ri = reduced_recipe_of(full, keep);
  if (ri < 0) return Error(ErrorKind::InvalidValue, "extrusions: some decode no loop and no recipe is the same without them");
  const Recipe& recipe = recipe_at(ri);
  std::vector<std::vector<float>> starts, ends;
  for (int e : keep) {
    starts.push_back(r.starts[size_t(e)]);
    ends.push_back(r.ends[size_t(e)]);
  }
  auto planes = extrusion_planes(recipe, decoded_arrays(recipe, starts, ends));
  if (!planes) return planes.error().context("planes");
  if (ri != full.index && notes)
    notes->push_back(std::string("recipe ") + full.id + " read as " + recipe.id + ": " + std::to_string(full.num_extrusions() - recipe.num_extrusions()) +
                     " extrusion(s) decode no loop");
  ParametricModel m;
  m.recipe = ri;
  m.orientation = r.orient;
  m.grid_size = 64.0;
  m.transform = tr;
  for (int ke = 0; ke < recipe.num_extrusions(); ++ke) {
    const int e = keep[size_t(ke)];
    ModelExtrusion x;
    x.axis = recipe.extrusions[size_t(ke)].axis;
    x.op = recipe.extrusions[size_t(ke)].op;
    x.start = planes->extrusions[size_t(ke)].first;
    x.end = planes->extrusions[size_t(ke)].second;
    for (const LoopResult& outer : loops) {
      if (outer.extrusion != e || outer.hole) continue;
      ModelSketch s = outer.candidates[size_t(outer.chosen)].sketch;
      int holes = 0;
      for (const LoopResult& h : loops) {
        if (h.extrusion != e || !h.hole || h.component != outer.component) continue;
        const std::string prefix = "hole" + std::to_string(holes + 1) + "_";
        bool merged = false;
        // The chosen candidate first, then the others in rank order, until one merges and solves.
        for (size_t k = 0; k < h.candidates.size() && !merged; ++k) {
          const size_t ci = k == 0 ? size_t(h.chosen) : (k <= size_t(h.chosen) ? k - 1 : k);
          auto ms = merge_hole_sketch(s, h.candidates[ci].sketch, prefix);
          if (!ms) continue;
          if (ci != size_t(h.chosen) && notes)
            notes->push_back("extrusion " + std::to_string(e) + ": hole candidate " + std::to_string(ci) + " (" +
                             h.candidates[ci].template_name + ") used: the chosen one does not merge");
          s = std::move(*ms);
          merged = true;
        }
        if (merged) {
          ++holes;
        } else if (notes) {
          notes->push_back("extrusion " + std::to_string(e) + ": a hole dropped (no candidate merges into the outer sketch)");
        }
      }
      x.sketches.push_back(std::move(s));
    }
    m.extrusions.push_back(std::move(x));
  }
  return m;
}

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
    if (c.fitted_iou < best_iou - opt.iou_window || !seen.insert(c.template_name).second) continue;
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
  const int k = choose_boundary(scores);
  if (k < 0) return;
  // The winner keeps its boundary refit when that explains the surface closely (RMS at most
  // opt.place_rms: a sub-voxel placement, e.g. a hole's true diameter); the others, and a winner whose
  // boundary stays far from the surface (a rounded input the template does not describe), keep their
  // pixel fits (the refinement fits them to the model's IoU next).
  for (size_t q = 0; q < pick.size(); ++q)
    if (int(q) != k || scores[q].rms > opt.place_rms) lr.candidates[pick[q]].sketch = std::move(pixel_fits[q]);
  const size_t w = pick[size_t(k)];
  std::rotate(lr.candidates.begin(), lr.candidates.begin() + long(w), lr.candidates.begin() + long(w) + 1);
  lr.chosen = 0;
}

/// Loops of one profile image, embedded, retrieved and fitted (fit_one), tagged with extrusion e; with
/// `field` (the input's, loop_choice.h) each loop's candidates are chosen by it.
Expected<std::vector<LoopResult>> fit_image_loops(const Reconstructor::Impl& im, const Grid2f& image, const ProfileLoopOptions& lo,
                                                  int e, const ReconstructOptions& opt, ReconstructTimings& t,
                                                  const Grid2f* field = nullptr) {
  auto t0 = Clock::now();
  auto pl = extract_profile_loops(image, lo);
  if (!pl) return pl.error();
  t.loops_ms += ms_since(t0);
  std::vector<LoopResult> out;
  if (pl->loops.empty()) return out;
  auto t1 = Clock::now();
  std::vector<Grid2f> sdfs;
  for (const auto& l : pl->loops) sdfs.push_back(l.query_sdf);
  auto emb = im.ae.encode(sdfs);
  if (!emb) return emb.error().context("embedding loops");
  t.retrieval_ms += ms_since(t1);
  for (size_t li = 0; li < pl->loops.size(); ++li) {
    const ProfileLoop& loop = pl->loops[li];
    Reconstructor::LoopTimings lt;
    LoopResult lr = fit_one(im, loop.query_mask, loop.frame, (*emb)[li], opt, lt);
    t.retrieval_ms += lt.search_ms;
    t.fit_ms += lt.fit_ms;
    if (lr.candidates.empty()) return std::vector<LoopResult>();  // a loop nothing fits: not usable
    if (field) {
      auto tc = Clock::now();
      choose_by_boundary(lr, *field, opt.loop_choice);
      t.fit_ms += ms_since(tc);
    }
    lr.extrusion = e;
    lr.component = loop.component;
    lr.hole = loop.hole;
    lr.pixels = loop.pixels;
    out.push_back(std::move(lr));
  }
  return out;
}

/// Loop extraction from an optimal profile (64², one pixel per voxel column, -1 inside).
ProfileLoopOptions input_loop_options(const ReconstructOptions& opt) {
  ProfileLoopOptions lo = opt.loops;
  lo.image_origin = 0.0;  // pixel p covers [p, p + 1]
  lo.image_spacing = 1.0;
  // Specks under 8 voxel columns are where a rounded input and the prisms disagree, not features.
  lo.min_pixels = std::max(8, opt.loops.min_pixels / 4);
  lo.threshold = 0.0f;
  lo.inside_below = true;
  return lo;
}

/// The input-profile stage (ReconstructOptions::input_profiles): extrusion by extrusion, the loops of
/// the IoU-optimal profile given the input replace the decoded ones when the model gets closer to the
/// input. The planes are first searched against the input (refine_model, planes only) so that the
/// optimal profiles are taken between planes where the part is.
Status input_profile_loops(const Reconstructor::Impl& im, const RankedHead& pair, std::vector<LoopResult>& loops,
                           const Grid3f& input, const CanonicalTransform& tr, const ReconstructOptions& opt,
                           ReconstructTimings& t, std::vector<std::string>& notes) {
  auto m = assemble(pair, loops, tr, nullptr);
  if (!m) return {};  // the build reports it
  RefineOptions planes_only = opt.refine_options;
  planes_only.sketches = false;
  planes_only.rounds = 1;
  if (auto r = refine_model(*m, input, planes_only); !r) return {};
  auto vox = ModelVoxelizer::create(*m, input);
  if (!vox) return {};
  double current = vox->iou();
  const std::vector<int> keep = kept_extrusions(recipe_at(pair.result.recipe), loops);
  const ProfileLoopOptions lo = input_loop_options(opt);
  const Grid3f recipe_sdf = to_recipe_frame(input, m->orientation);
  for (size_t ke = 0; ke < keep.size(); ++ke) {
    const std::vector<uint8_t> mask = vox->optimal_profile(int(ke));
    // Nothing to gain where the decoded loops already give the optimal profile.
    long same = 0, either = 0;
    for (size_t c = 0; c < mask.size(); ++c) {
      same += mask[c] && vox->profile(int(ke))[c];
      either += mask[c] || vox->profile(int(ke))[c];
    }
    if (either == 0 || double(same) / double(either) >= opt.input_profile_skip_iou) continue;
    Grid2f image(64, 64, 1.0f);
    for (size_t c = 0; c < mask.size(); ++c)
      if (mask[c]) image.data()[c] = -1.0f;
    const ModelExtrusion& xk = m->extrusions[ke];
    auto field = extrusion_field(recipe_sdf, xk.axis, xk.start, xk.end, opt.loop_choice);
    auto fitted = fit_image_loops(im, image, lo, keep[ke], opt, t, field ? &*field : nullptr);
    if (!fitted) return fitted.error().context("input profile of extrusion " + std::to_string(keep[ke]));
    bool outer = false;
    for (const auto& l : *fitted) outer = outer || !l.hole;
    if (!outer) continue;
    std::vector<LoopResult> trial;
    for (const auto& l : loops)
      if (l.extrusion != keep[ke]) trial.push_back(l);
    for (auto& l : *fitted) {
      l.from_input = true;
      trial.push_back(l);
    }
    std::stable_sort(trial.begin(), trial.end(), [](const LoopResult& a, const LoopResult& b) { return a.extrusion < b.extrusion; });
    auto m2 = assemble(pair, trial, tr, nullptr);
    if (!m2 || m2->recipe != m->recipe) continue;
    for (size_t x = 0; x < m2->extrusions.size(); ++x) {
      m2->extrusions[x].start = m->extrusions[x].start;
      m2->extrusions[x].end = m->extrusions[x].end;
    }
    auto v2 = ModelVoxelizer::create(*m2, input);
    if (!v2) continue;
    const double iou = v2->iou();
    if (iou > current + 1e-4) {
      notes.push_back("extrusion " + std::to_string(keep[ke]) + ": loops from the input's profile (model IoU " + std::to_string(current) +
                      " -> " + std::to_string(iou) + ")");
      loops = std::move(trial);
      *m = std::move(*m2);
      *vox = std::move(*v2);
      current = iou;
    }
  }
  return {};
}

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

/// A pair's model ready to build: assembled from the loops' chosen candidates, refined against the
/// input and snapped (as the options say), with the unrefined model kept as the fallback.
struct PreparedModel {
  ParametricModel model;
  ParametricModel unrefined;
  RefineReport refine;
  bool refined = false;
  double iou = -1;                 ///< model_input_iou of `model`
  std::vector<std::string> notes;  ///< what assembly, refinement and snapping did
  std::vector<std::string> relations;  ///< design-intent relations applied to `model`
};

/// Applies the design-intent relations to `m`, guarded by its IoU with the input; notes what it did.
std::vector<std::string> relations_for(ParametricModel& m, const Grid3f* input, const DesignIntentOptions& o,
                                       std::vector<std::string>& notes) {
  ModelScore score;
  if (input)
    score = [input](const ParametricModel& x) {
      Expected<double> v = model_input_iou(x, *input);
      return v ? *v : 0.0;
    };
  const DesignIntentReport di = apply_design_intent(m, o, score);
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

Expected<PreparedModel> prepare_model(const RankedHead& pair, const std::vector<LoopResult>& loops, const CanonicalTransform& tr,
                                      const Grid3f* input, const ReconstructOptions& opt, ReconstructTimings& t,
                                      const FineOccupancy* fine = nullptr) {
  PreparedModel p;
  auto tc = Clock::now();
  auto m = assemble(pair, loops, tr, &p.notes);
  t.cad_ms += ms_since(tc);
  if (!m) return m.error();
  p.unrefined = *m;
  p.model = std::move(*m);
  if (opt.refine && input) {
    auto tr0 = Clock::now();
    auto rr = refine_model(p.model, *input, opt.refine_options);
    t.refine_ms += ms_since(tr0);
    if (rr) {
      p.refine = *rr;
      p.refined = !rr->changes.empty();
      if (p.refined)
        p.notes.push_back("refined against the input: model IoU " + std::to_string(rr->iou_before) + " -> " + std::to_string(rr->iou_after) +
                          " (" + std::to_string(rr->changes.size()) + " changes)");
    } else {
      p.notes.push_back("refinement skipped: " + rr.error().message);
      p.model = p.unrefined;
    }
  }
  if (fine && !fine->empty() && opt.fine_refine.enabled) {
    auto tf = Clock::now();
    auto fr = fine_refine(p.model, *fine, opt.fine_refine, input);
    t.fine_ms += ms_since(tf);
    if (fr) {
      p.refine.fine = *fr;
      p.refined = p.refined || !fr->changes.empty();
      p.notes.push_back("fine refinement (" + std::to_string(fr->n) + "^3): fine IoU " + std::to_string(fr->iou_before) + " -> " +
                        std::to_string(fr->iou_after) + " (" + std::to_string(fr->changes.size()) + " changes)");
    } else {
      p.notes.push_back("fine refinement skipped: " + fr.error().message);
    }
  }
  if (opt.snap) {
    const RepairReport pl = snap_planes(p.model, opt.repair.snap);
    const RepairReport ci = snap_concentric_circles(p.model, opt.repair.snap);
    const RepairReport eq = equal_circle_holes(p.model, opt.repair.snap);
    for (const RepairReport* r : {&pl, &ci, &eq})
      for (const RepairAction& a : r->actions) p.notes.push_back("consistency: " + a.what);
  }
  if (opt.relations) p.relations = relations_for(p.model, input, opt.relation_options, p.notes);
  if (input) {
    auto iou = model_input_iou(p.model, *input);
    p.iou = iou ? *iou : 0.0;
  }
  return p;
}

/// The options of the quick preparation that ranks pairs: the planes are searched but the sketches
/// not refitted (the input's profiles already put them close); the pair built gets the full refinement.
ReconstructOptions quick_options(const ReconstructOptions& opt) {
  ReconstructOptions quick = opt;
  quick.refine_options.sketches = false;
  quick.refine_options.rounds = 1;
  return quick;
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

}  // namespace

Expected<ReconstructResult> Reconstructor::run(const Grid3f& canonical_sdf, const CanonicalTransform& transform,
                                               const ReconstructOptions& opt, const Progress* progress,
                                               std::shared_ptr<const FineOccupancy> fine) const {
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

  // The order in which pairs are tried: an override first, then the ranking.
  std::vector<int> order;
  if (opt.head >= 0) {
    if (opt.head >= recipe_count()) return Error(ErrorKind::InvalidValue, "reconstruct: head " + std::to_string(opt.head) + " out of range");
    if (opt.orientation >= int(all_orientations().size()))
      return Error(ErrorKind::InvalidValue, "reconstruct: orientation " + std::to_string(opt.orientation) + " out of range (0-11)");
    int found = -1;
    for (size_t i = 0; i < res.ranking.pairs.size() && found < 0; ++i) {
      const RankedHead& p = res.ranking.pairs[i];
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
      res.ranking.pairs.push_back(std::move(p));
      found = int(res.ranking.pairs.size()) - 1;
    }
    order.push_back(found);
  } else {
    for (int i = 0; i < int(res.ranking.pairs.size()); ++i) order.push_back(i);
  }

  // Pairs are fitted and prepared (loops, input profiles, refinement) in rank order, compare_pairs of
  // them that decode loops, plus the best-ranked single extrusion (recipe A) along each input axis;
  // they are then built in the order of their models' IoU with the input until one gives a valid
  // solid. When none does, the next-ranked pairs follow, up to max_pairs fitted in all.
  struct Trial {
    int pair = 0;
    std::vector<LoopResult> loops;
    PreparedModel prep;  ///< quick preparation (planes searched, sketches as fitted): the ranking key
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
      const Status st = input_profile_loops(im, pair, att->loops, canonical_sdf, transform, opt, res.timings, notes);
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

  // A single extrusion straight from the input: its planes span the part along the pair's recipe z,
  // its profile is the optimal one between them (for one extrusion, the majority of each column),
  // fitted like a decoded profile. No decoded loop is fitted: the decoded profile of a head the
  // network did not rank first is rarely the closer one.
  auto fit_single = [&](int index, std::vector<Trial>& pool) -> Status {
    tried[size_t(index)] = true;
    const RankedHead& pair = res.ranking.pairs[size_t(index)];
    ParametricModel m;
    m.recipe = 0;
    m.orientation = pair.result.orient;
    m.transform = transform;
    ModelExtrusion x;
    x.axis = Axis::Z;
    x.op = BoolOp::New;
    m.extrusions.push_back(x);
    auto vox = ModelVoxelizer::create(m, canonical_sdf);
    if (!vox) return vox.error();
    const OccupancyExtent extent = occupancy_extent(to_recipe_frame(ModelVoxelizer::input_occupancy(canonical_sdf), m.orientation));
    if (extent.empty()) return {};
    vox->set_planes(0, extent.lo[2], extent.hi[2]);
    const std::vector<uint8_t> mask = vox->optimal_profile(0);
    Grid2f image(64, 64, 1.0f);
    for (size_t c = 0; c < mask.size(); ++c)
      if (mask[c]) image.data()[c] = -1.0f;
    auto field = extrusion_field(to_recipe_frame(canonical_sdf, m.orientation), Axis::Z, extent.lo[2], extent.hi[2], opt.loop_choice);
    auto fitted_loops = fit_image_loops(im, image, input_loop_options(opt), 0, opt, res.timings, field ? &*field : nullptr);
    if (!fitted_loops) return fitted_loops.error().context(pair_tag(pair) + ": input profile");
    bool outer = false;
    for (auto& l : *fitted_loops) {
      l.from_input = true;
      outer = outer || !l.hole;
    }
    if (!outer) return {};
    Trial t;
    t.pair = index;
    t.loops = std::move(*fitted_loops);
    auto prep = prepare_model(pair, t.loops, transform, res.input.get(), quick_options(opt), res.timings);
    if (prep) t.prep = std::move(*prep);
    res.repairs.push_back(pair_tag(pair) + ": one extrusion from the input's profile (model IoU " + std::to_string(t.prep.iou) + ")");
    pool.push_back(std::move(t));
    return {};
  };

  size_t next = 0;
  int fitted = 0;
  bool have = false, first_round = true;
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
        int best = -1;
        for (size_t i = 0; i < res.ranking.pairs.size() && best < 0; ++i) {
          const RankedHead& p = res.ranking.pairs[i];
          if (p.result.recipe == 0 && p.result.orient.src[2] == axis) best = int(i);
        }
        if (best < 0 || tried[size_t(best)]) continue;
        if (progress && progress->cancelled()) return Error(ErrorKind::Cancelled, "reconstruct: cancelled");
        if (Status ok = fit_single(best, pool); !ok) return ok.error();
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
      if (trial.valid) {
        if (pool.size() > 1) res.repairs.push_back(tag + ": kept (model IoU " + std::to_string(trial.model_iou) + ")");
        break;
      }
      res.repairs.push_back(tag + ": no valid solid; trying the next pair");
    }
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
  LoopResult lr = fit_one(*impl_, mask, frame, emb->front(), opt, t);
  if (timings) *timings = t;
  return lr;
}

std::string Reconstructor::template_family(const std::string& name) const {
  const Sketch* s = impl_->lib.find(name);
  return s ? s->family : std::string();
}

int reduced_recipe(int recipe, const std::vector<int>& keep) {
  if (recipe < 0 || recipe >= recipe_count()) return -1;
  return reduced_recipe_of(recipe_at(recipe), keep);
}

Expected<double> model_input_iou(const ParametricModel& m, const Grid3f& canonical_sdf) {
  auto v = ModelVoxelizer::create(m, canonical_sdf);
  if (!v) return v.error().context("model IoU");
  return v->iou();
}

Expected<ParametricModel> assemble_model(const ReconstructResult& r) {
  if (r.pair < 0 || size_t(r.pair) >= r.ranking.pairs.size()) return Error(ErrorKind::InvalidValue, "assemble: no chosen pair");
  for (const auto& l : r.loops)
    if (l.chosen < 0 || size_t(l.chosen) >= l.candidates.size()) return Error(ErrorKind::InvalidValue, "assemble: a loop has no chosen candidate");
  return assemble(r.ranking.pairs[size_t(r.pair)], r.loops, r.transform, nullptr);
}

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
