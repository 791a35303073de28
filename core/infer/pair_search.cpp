// Pair search, the first stage of Reconstructor::run (reconstruct_stages.h): which (recipe,
// orientation) pairs are fitted and built, in which order; and the synthesis of every pair from the
// input that orders them under RankCriterion::Synthesis (pair_search.h).
#include "core/infer/pair_search.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "core/infer/reconstruct_stages.h"
#include "core/recipe/orientation.h"

namespace prismcad {

std::string pair_symmetry_key(int recipe, const Orientation& o) {
  const Recipe& r = recipe_at(recipe);
  const bool shares = !r.shared_text.empty();
  // Input axis of each extrusion.
  std::vector<int> axis;
  for (const ExtrusionSpec& x : r.extrusions) axis.push_back(o.src[size_t(int(x.axis))]);
  bool all_join = true, all_intersect = true, all_cut = true;
  for (size_t e = 1; e < r.extrusions.size(); ++e) {
    all_join = all_join && r.extrusions[e].op == BoolOp::Join;
    all_intersect = all_intersect && r.extrusions[e].op == BoolOp::Intersect;
    all_cut = all_cut && r.extrusions[e].op == BoolOp::Cut;
  }
  std::string key = std::string(1, r.id) + ":";
  if (shares) {
    // Planes are shared between z extrusions only: their input axis and the sign of recipe z matter,
    // except for the stacks of joins that read the same upside down (B, G, K: the boss on the top face
    // is a base on the boss's top face; the flipped stack is the same stack).
    for (int a : axis) key += char('0' + a);
    const bool flip_symmetric = r.id == 'B' || r.id == 'G' || r.id == 'K';
    key += flip_symmetric ? "" : (o.flip[2] ? "-" : "+");
    return key;
  }
  if (r.extrusions.size() > 1 && (all_join || all_intersect)) {
    std::sort(axis.begin(), axis.end());
  } else if (r.extrusions.size() > 2 && all_cut) {
    std::sort(axis.begin() + 1, axis.end());
  }
  for (int a : axis) key += char('0' + a);
  return key;
}

int count_mask_loops(const std::vector<uint8_t>& mask, int min_pixels) {
  constexpr int n = 64;
  if (mask.size() != size_t(n * n)) return 0;
  std::vector<int> label(mask.size(), 0);
  int loops = 0, next = 0;
  std::vector<int> stack;
  // Inside components (4-connected) and outside components (8-connected); an outside component that
  // does not touch the border is a hole.
  for (int pass = 0; pass < 2; ++pass) {
    const uint8_t want = pass == 0 ? 1 : 0;
    for (int start = 0; start < n * n; ++start) {
      if ((mask[size_t(start)] != 0) != (want != 0) || label[size_t(start)]) continue;
      label[size_t(start)] = ++next;
      stack.assign(1, start);
      int pixels = 0;
      bool border = false;
      while (!stack.empty()) {
        const int c = stack.back();
        stack.pop_back();
        ++pixels;
        const int u = c / n, v = c % n;
        border = border || u == 0 || v == 0 || u == n - 1 || v == n - 1;
        for (int du = -1; du <= 1; ++du)
          for (int dv = -1; dv <= 1; ++dv) {
            if ((du == 0 && dv == 0) || (pass == 0 && du != 0 && dv != 0)) continue;
            const int uu = u + du, vv = v + dv;
            if (uu < 0 || vv < 0 || uu >= n || vv >= n) continue;
            const int q = uu * n + vv;
            if ((mask[size_t(q)] != 0) != (want != 0) || label[size_t(q)]) continue;
            label[size_t(q)] = next;
            stack.push_back(q);
          }
      }
      if (pixels >= min_pixels && (pass == 0 || !border)) ++loops;
    }
  }
  return loops;
}

Grid3f surface_weights(const Grid3f& canonical_sdf, double band) {
  Grid3f w(canonical_sdf.nx(), canonical_sdf.ny(), canonical_sdf.nz(), 1.0f);
  if (band <= 0) return w;
  for (size_t i = 0; i < w.size(); ++i) w.data()[i] = float(std::min(1.0, std::abs(double(canonical_sdf.data()[i])) / band));
  return w;
}

double soft_errors(const Grid3u8& occupancy, const Grid3u8& input, const Grid3f& weights) {
  double e = 0;
  const size_t n = std::min({occupancy.size(), input.size(), weights.size()});
  for (size_t i = 0; i < n; ++i)
    if ((occupancy.data()[i] != 0) != (input.data()[i] != 0)) e += double(weights.data()[i]);
  return e;
}

double synthesis_bits(double errors, int extrusions, int loops, const SynthesisOptions& opt) {
  return opt.bits_per_voxel * double(errors) + opt.bits_per_plane * 2.0 * extrusions + opt.bits_per_loop * loops;
}

Expected<double> fitted_bits(const ParametricModel& m, const Grid3f& canonical_sdf, const SynthesisOptions& opt) {
  auto vox = ModelVoxelizer::create(m, canonical_sdf);
  if (!vox) return vox.error();
  const Grid3u8 input = to_recipe_frame(ModelVoxelizer::input_occupancy(canonical_sdf), m.orientation);
  const Grid3f weights = to_recipe_frame(surface_weights(canonical_sdf, opt.surface_band), m.orientation);
  return fitted_bits(m, soft_errors(vox->occupancy(), input, weights), opt);
}

double fitted_bits(const ParametricModel& m, double errors, const SynthesisOptions& opt) {
  double bits = opt.bits_per_voxel * double(errors);
  for (const ModelExtrusion& x : m.extrusions) {
    bits += opt.bits_per_plane * 2.0;
    for (const ModelSketch& s : x.sketches) bits += opt.bits_per_parameter * double(s.parameters.size() + 3);
  }
  return bits;
}

namespace {

/// The input in one orientation's recipe frame: its extent and, per recipe axis, the slices where
/// its cross-section changes most (the layer boundaries planes are tried at).
struct FrameLayers {
  OccupancyExtent extent;
  std::array<std::vector<int>, 3> layers;
  Grid3u8 input;    ///< the input's occupancy, recipe frame
  Grid3f weights;   ///< surface_weights, recipe frame
};

FrameLayers frame_layers(const Grid3u8& rec, int keep) {
  FrameLayers f;
  f.extent = occupancy_extent(rec);
  const int n = 64;
  std::array<std::vector<long>, 3> diff;
  for (auto& d : diff) d.assign(size_t(n + 1), 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const bool v = rec(i, j, k) != 0;
        if (i > 0) diff[0][size_t(i)] += v != (rec(i - 1, j, k) != 0);
        if (j > 0) diff[1][size_t(j)] += v != (rec(i, j - 1, k) != 0);
        if (k > 0) diff[2][size_t(k)] += v != (rec(i, j, k - 1) != 0);
      }
  for (int a = 0; a < 3; ++a) {
    std::vector<std::pair<long, int>> l;
    for (int c = f.extent.lo[size_t(a)] + 1; c < f.extent.hi[size_t(a)]; ++c)
      if (diff[size_t(a)][size_t(c)] > 0) l.push_back({diff[size_t(a)][size_t(c)], c});
    std::sort(l.begin(), l.end(), std::greater<>());
    for (int t = 0; t < keep && t < int(l.size()); ++t) f.layers[size_t(a)].push_back(l[size_t(t)].second);
  }
  return f;
}

/// The best planes (the extent's ends and the layer boundaries, in every assignment to the recipe's
/// envelope arrays) with the IoU-optimal profiles for each: fit_recipe_masks's start, leaner (one
/// order of profiles unless the recipe cuts or intersects, no coordinate descent after it).
Expected<MaskFit> synthesize_masks(int recipe_index, const Orientation& o, const Grid3f& canonical_sdf, const FrameLayers& fl,
                                   const SynthesisOptions& opt) {
  const Recipe& recipe = recipe_at(recipe_index);
  const int n = recipe.num_extrusions();
  ParametricModel m;
  m.recipe = recipe_index;
  m.orientation = o;
  for (int e = 0; e < n; ++e) {
    ModelExtrusion x;
    x.axis = recipe.extrusions[size_t(e)].axis;
    x.op = recipe.extrusions[size_t(e)].op;
    x.start = fl.extent.lo[size_t(int(x.axis))];
    x.end = fl.extent.hi[size_t(int(x.axis))];
    m.extrusions.push_back(x);
  }
  auto created = ModelVoxelizer::create(m, canonical_sdf);
  if (!created) return created.error();
  ModelVoxelizer& vox = *created;
  const size_t cells = 64 * 64;
  std::vector<std::vector<uint8_t>> neutral;
  bool reorder = false;
  for (int e = 0; e < n; ++e) {
    const BoolOp op = recipe.extrusions[size_t(e)].op;
    neutral.push_back(std::vector<uint8_t>(cells, op == BoolOp::Intersect ? 1 : 0));
    reorder = reorder || op == BoolOp::Cut || op == BoolOp::Intersect;
  }
  // Array -> its axis and candidate values.
  const int na = recipe.num_arrays();
  std::vector<int> array_axis(size_t(na), 2);
  for (int e = n - 1; e >= 0; --e) {
    array_axis[size_t(recipe.extrusions[size_t(e)].start.array)] = int(recipe.extrusions[size_t(e)].axis);
    array_axis[size_t(recipe.extrusions[size_t(e)].end.array)] = int(recipe.extrusions[size_t(e)].axis);
  }
  std::array<std::vector<double>, 3> cand;
  int keep = opt.layers;
  for (; keep >= 0; --keep) {
    size_t combos = 1;
    for (int a = 0; a < 3; ++a) {
      cand[size_t(a)] = {double(fl.extent.lo[size_t(a)]), double(fl.extent.hi[size_t(a)])};
      for (int t = 0; t < keep && t < int(fl.layers[size_t(a)].size()); ++t) cand[size_t(a)].push_back(fl.layers[size_t(a)][size_t(t)]);
      std::sort(cand[size_t(a)].begin(), cand[size_t(a)].end());
    }
    for (int g = 0; g < na; ++g) combos *= cand[size_t(array_axis[size_t(g)])].size();
    if (combos <= size_t(std::max(1, opt.max_combinations))) break;
  }
  std::vector<BoolOp> ops;
  for (int e = 0; e < n; ++e) ops.push_back(recipe.extrusions[size_t(e)].op);
  auto reprofile = [&] { return vox.set_optimal_profiles(neutral, ops, reorder); };
  MaskFit best;
  best.iou = -1;
  std::vector<size_t> idx(size_t(na), 0);
  std::vector<double> v(static_cast<size_t>(na), 0.0);
  for (bool more = true; more;) {
    for (int g = 0; g < na; ++g) v[size_t(g)] = cand[size_t(array_axis[size_t(g)])][idx[size_t(g)]];
    bool ok = true;
    for (int e = 0; e < n && ok; ++e)
      ok = v[size_t(recipe.extrusions[size_t(e)].end.array)] - v[size_t(recipe.extrusions[size_t(e)].start.array)] >= 1.0;
    if (ok) {
      for (int e = 0; e < n; ++e)
        vox.set_planes(e, v[size_t(recipe.extrusions[size_t(e)].start.array)], v[size_t(recipe.extrusions[size_t(e)].end.array)]);
      const double iou = reprofile();
      if (iou > best.iou + 1e-12) {
        best.iou = iou;
        best.planes.clear();
        best.profiles.clear();
        for (int e = 0; e < n; ++e) {
          best.planes.emplace_back(v[size_t(recipe.extrusions[size_t(e)].start.array)], v[size_t(recipe.extrusions[size_t(e)].end.array)]);
          best.profiles.push_back(vox.profile(e));
        }
      }
    }
    more = false;
    for (int g = 0; g < na; ++g) {
      if (++idx[size_t(g)] < cand[size_t(array_axis[size_t(g)])].size()) {
        more = true;
        break;
      }
      idx[size_t(g)] = 0;
    }
  }
  if (best.iou < 0) {  // no assignment leaves every extrusion a voxel deep: the extent
    for (int e = 0; e < n; ++e) {
      best.planes.emplace_back(m.extrusions[size_t(e)].start, m.extrusions[size_t(e)].end);
      best.profiles.push_back(neutral[size_t(e)]);
    }
    best.iou = 0;
  }
  return best;
}

}  // namespace

Expected<std::vector<PairSynthesis>> synthesize_pairs(const Grid3f& canonical_sdf, const SynthesisOptions& opt,
                                                      const std::vector<std::vector<double>>& bce) {
  if (canonical_sdf.nx() != 64 || canonical_sdf.ny() != 64 || canonical_sdf.nz() != 64)
    return Error(ErrorKind::InvalidValue, "pair search: the canonical grid must be 64^3");
  const auto& orients = all_orientations();
  std::vector<PairSynthesis> distinct, copies;
  std::map<std::string, size_t> first;
  std::vector<std::unique_ptr<FrameLayers>> layers(orients.size());
  const Grid3f weights = surface_weights(canonical_sdf, opt.surface_band);
  for (int r = 0; r < recipe_count(); ++r)
    for (size_t oi = 0; oi < orients.size(); ++oi) {
      PairSynthesis p;
      p.recipe = r;
      p.orientation = int(oi);
      if (size_t(r) < bce.size() && oi < bce[size_t(r)].size()) p.bce = bce[size_t(r)][oi];
      const std::string key = pair_symmetry_key(r, orients[oi]);
      auto it = first.find(key);
      if (it != first.end()) {
        p.same_as = int(it->second);
        copies.push_back(std::move(p));
        continue;
      }
      if (!layers[oi]) {
        const Grid3u8 rec = to_recipe_frame(ModelVoxelizer::input_occupancy(canonical_sdf), orients[oi]);
        layers[oi] = std::make_unique<FrameLayers>(frame_layers(rec, opt.layers));
        layers[oi]->input = rec;
        layers[oi]->weights = to_recipe_frame(weights, orients[oi]);
      }
      auto fit = synthesize_masks(r, orients[oi], canonical_sdf, *layers[oi], opt);
      if (!fit) return fit.error().context("pair search");
      p.fit = std::move(*fit);
      ParametricModel m;
      m.recipe = r;
      m.orientation = orients[oi];
      const Recipe& rr = recipe_at(r);
      for (int e = 0; e < rr.num_extrusions(); ++e) {
        ModelExtrusion x;
        x.axis = rr.extrusions[size_t(e)].axis;
        x.op = rr.extrusions[size_t(e)].op;
        m.extrusions.push_back(x);
      }
      auto vox = ModelVoxelizer::create(m, canonical_sdf);
      if (!vox) return vox.error().context("pair search");
      for (int e = 0; e < rr.num_extrusions(); ++e) {
        vox->set_planes(e, p.fit.planes[size_t(e)].first, p.fit.planes[size_t(e)].second);
        vox->set_profile(e, p.fit.profiles[size_t(e)]);
        const int loops = count_mask_loops(p.fit.profiles[size_t(e)], opt.min_loop_pixels);
        p.loops += loops;
        if (loops > 0) ++p.extrusions;
      }
      const auto [inter, uni] = vox->counts();
      p.errors = uni - inter;
      p.soft = opt.surface_band > 0 ? soft_errors(vox->occupancy(), layers[oi]->input, layers[oi]->weights) : double(p.errors);
      p.bits = synthesis_bits(p.soft, p.extrusions, p.loops, opt);
      first.emplace(key, distinct.size());
      distinct.push_back(std::move(p));
    }
  // A class's ties with other classes are broken by the best BCE of its pairs.
  std::vector<double> class_bce(distinct.size());
  for (size_t i = 0; i < distinct.size(); ++i) class_bce[i] = distinct[i].bce;
  for (const PairSynthesis& c : copies) {
    double& b = class_bce[size_t(c.same_as)];
    if (c.bce >= 0 && (b < 0 || c.bce < b)) b = c.bce;
  }
  std::vector<size_t> order(distinct.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (distinct[a].bits != distinct[b].bits) return distinct[a].bits < distinct[b].bits;
    const double ba = class_bce[a] < 0 ? 1e300 : class_bce[a], bb = class_bce[b] < 0 ? 1e300 : class_bce[b];
    return ba < bb;  // then recipe and orientation order (stable)
  });
  std::vector<size_t> rank_of(distinct.size());
  std::vector<PairSynthesis> out;
  for (size_t i : order) {
    rank_of[i] = out.size();
    out.push_back(distinct[i]);
  }
  for (PairSynthesis& c : copies) {
    const PairSynthesis& d = distinct[size_t(c.same_as)];
    c.errors = d.errors;
    c.soft = d.soft;
    c.loops = d.loops;
    c.extrusions = d.extrusions;
    c.bits = d.bits;
    c.same_as = int(rank_of[size_t(c.same_as)]);
    out.push_back(std::move(c));
  }
  return out;
}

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

Expected<std::vector<SynthesizedPair>> synthesis_pairs(const Grid3f& canonical_sdf, const ReconstructOptions& opt,
                                                       HeadRanking& ranking, const std::vector<SynthesizedPair>& taken) {
  const auto& orients = all_orientations();
  std::vector<std::vector<double>> bce(size_t(recipe_count()), std::vector<double>(orients.size(), -1.0));
  for (const RankedHead& p : ranking.pairs)
    if (!p.synthesized) bce[size_t(p.result.recipe)][size_t(p.orientation_index)] = p.result.bce;
  auto scored = synthesize_pairs(canonical_sdf, opt.synthesis, bce);
  if (!scored) return scored.error();
  std::map<std::string, double> bits_of;
  for (const PairSynthesis& s : *scored)
    bits_of.emplace(pair_symmetry_key(s.recipe, orients[size_t(s.orientation)]), s.bits);
  for (RankedHead& p : ranking.pairs)
    if (!p.synthesized) p.synthesis_bits = bits_of[pair_symmetry_key(p.result.recipe, p.result.orient)];
  std::vector<SynthesizedPair> out;
  // A single extrusion (recipe A) taken. A class of another recipe whose profiles happen to make one
  // extrusion (a cut with an empty profile) does not count: fitted, it takes the input's profile for
  // every extrusion of its recipe (a plate's hole becomes a cut of its own), so it is no single
  // extrusion once fitted.
  bool have_single = false;
  for (const PairSynthesis& s : *scored) {
    const bool full = int(out.size()) >= std::max(0, opt.synthesis_pairs);
    if (full && (have_single || !opt.synthesis_single)) break;
    if (s.same_as >= 0) continue;
    // Past the synthesis_pairs best: only the best single extrusion (ReconstructOptions::synthesis_single).
    if (full && s.recipe != 0) continue;
    // A pair that explains the input exactly as well with as many extrusions and loops as one taken
    // already is the same explanation (B and D for a boss that D starts at the base's start): fitted
    // once. A single extrusion (recipe A) along another input axis is not: a box is one rectangle
    // extruded along any of its three axes, but only the one through a plate's thickness is the
    // plate's outline.
    const int z_axis = orients[size_t(s.orientation)].src[2];
    bool same = false;
    for (const std::vector<SynthesizedPair>* list : {static_cast<const std::vector<SynthesizedPair>*>(&out), &taken})
      for (const SynthesizedPair& o : *list)
        same = same || (o.errors == s.errors && o.extrusions == s.extrusions && o.loops == s.loops &&
                        (o.z_axis == z_axis || (o.recipe != 0 && s.recipe != 0)));
    if (same) continue;
    RankedHead h;
    for (const RankedHead& p : ranking.pairs)
      if (!p.synthesized && p.result.recipe == s.recipe && p.orientation_index == s.orientation) h = p;
    h.result.recipe = s.recipe;
    h.result.orient = orients[size_t(s.orientation)];
    h.orientation_index = s.orientation;
    if (s.bce < 0) h.result.bce = -1;
    h.result.phi = Grid3f();
    h.result.profiles.clear();
    h.synthesized = true;
    h.synthesis_bits = s.bits;
    // Envelope arrays whose zero crossings are the synthesis's planes (reconstruct_stages.h assemble).
    h.result.starts.clear();
    h.result.ends.clear();
    for (const auto& [start, end] : s.fit.planes) {
      std::vector<float> a(64), b(64);
      for (int k = 0; k < 64; ++k) {
        a[size_t(k)] = float(start - (k + 0.5));
        b[size_t(k)] = float((k + 0.5) - end);
      }
      h.result.starts.push_back(std::move(a));
      h.result.ends.push_back(std::move(b));
    }
    ranking.pairs.push_back(std::move(h));
    out.push_back({int(ranking.pairs.size()) - 1, s.fit, s.errors, s.extrusions, s.loops, z_axis, s.recipe});
    have_single = have_single || s.recipe == 0;
  }
  return out;
}

}  // namespace reconstruct_stages
}  // namespace prismcad
