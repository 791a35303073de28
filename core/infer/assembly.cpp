// Assembly, the fourth stage of Reconstructor::run (reconstruct_stages.h): a pair's model from its
// loops' chosen candidates (planes from the envelope arrays, holes merged into their outer sketch),
// refined against the input and given its intent (prepare_model); and the public assemble_model,
// model_input_iou and reduced_recipe.
#include <algorithm>

#include "core/infer/compose_sketch.h"
#include "core/infer/edge_moves.h"
#include "core/infer/planes.h"
#include "core/infer/reconstruct_stages.h"
#include "core/infer/refine_model.h"
#include "core/recipe/orientation.h"

namespace prismcad {
namespace reconstruct_stages {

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

Expected<PreparedModel> prepare_model(const RankedHead& pair, const std::vector<LoopResult>& loops, const CanonicalTransform& tr,
                                      const Grid3f* input, const ReconstructOptions& opt, ReconstructTimings& t,
                                      const FineOccupancy* fine) {
  PreparedModel p;
  auto tc = Clock::now();
  auto m = assemble(pair, loops, tr, &p.notes);
  t.cad_ms += ms_since(tc);
  if (!m) return m.error();
  p.unrefined = *m;
  p.model = std::move(*m);
  if (opt.refine && input) {
    auto tr0 = Clock::now();
    // A thin part's 64³ grid was made from the fine cells (FineOccupancy::made_grid): its walls are
    // thicker than the part's, so its sketches are not refitted to it where the fine refinement below
    // refits them to the fine cells (ReconstructOptions::thin_sketches_64).
    RefineOptions ro = opt.refine_options;
    if (fine && fine->made_grid && !fine->empty() && opt.fine_refine.enabled && opt.fine_refine.sketches && !opt.thin_sketches_64)
      ro.sketches = false;
    auto rr = refine_model(p.model, *input, ro);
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
    // A thin part's 64³ grid was made from the fine cells (FineOccupancy::made_grid): its walls are
    // thicker than the part's, so it does not guard the fine changes (max_iou64_drop).
    FineRefineOptions fo = opt.fine_refine;
    if (fine->made_grid) fo.max_iou64_drop = -1;
    auto fr = fine_refine(p.model, *fine, fo, input);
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
  // Cuts the fitting left narrower than a cell, or a cell short of the body's faces (reconstruct.h).
  const double cell = fine && !fine->empty() ? fine->cell() : 1.0;
  if (opt.sliver_cut_cells > 0)
    for (const RepairAction& a : drop_sliver_cuts(p.model, opt.sliver_cut_cells * cell).actions) p.notes.push_back("cleanup: " + a.what);
  if (opt.faces_meet_cells > 0) {
    SnapOptions so = opt.repair.snap;
    so.plane_tolerance = opt.faces_meet_cells * cell;
    so.cut_through = cell;
    for (const RepairAction& a : snap_planes_to_faces(p.model, so).actions) p.notes.push_back("cleanup: " + a.what);
    for (const std::string& a : extend_cuts_to_faces(p.model, so.plane_tolerance, cell)) p.notes.push_back("cleanup: " + a);
  }
  apply_design_intent(p.model, opt, p.notes);
  if (opt.relations) p.relations = relations_for(p.model, input, opt.relation_options, p.notes);
  if (fine && !fine->empty() && opt.hole_features.enabled) {
    auto th = Clock::now();
    ParametricModel before = p.model;
    auto hf = add_hole_features(p.model, *fine, opt.hole_features);
    t.fine_ms += ms_since(th);
    if (!hf) {
      p.notes.push_back("hole features skipped: " + hf.error().message);
    } else if (hf->features > 0) {
      p.without_holes = std::move(before);
      for (const std::string& c : hf->changes) p.notes.push_back("hole feature: " + c);
    }
  }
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
  quick.hole_features.enabled = false;
  return quick;
}

}  // namespace reconstruct_stages
}  // namespace prismcad

namespace prismcad {

using namespace reconstruct_stages;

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

}  // namespace prismcad
