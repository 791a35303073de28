#include "core/infer/refine_model.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>

#include "core/common/bit_count.h"
#include "core/common/format.h"
#include "core/infer/fit_sketch.h"
#include "core/recipe/orientation.h"
#include "core/sketch/geometry.h"
#include "core/sketch/rasterize.h"

namespace prismcad {

namespace {

constexpr int kN = 64;
constexpr size_t kCells = size_t(kN) * kN;

/// Voxel slices k along an axis whose centre lies in [start, end] (start_array_from_plane's rule).
uint64_t slab_bits(double start, double end) {
  uint64_t b = 0;
  for (int k = 0; k < kN; ++k) {
    const double c = k + 0.5;
    if (c >= start && c <= end) b |= uint64_t(1) << k;
  }
  return b;
}

}  // namespace

Expected<ModelVoxelizer> ModelVoxelizer::create(const ParametricModel& m, const Grid3f& canonical_sdf) {
  if (canonical_sdf.nx() != kN || canonical_sdf.ny() != kN || canonical_sdf.nz() != kN)
    return Error(ErrorKind::InvalidValue, "model voxelization: the input grid must be 64^3");
  if (Status st = hole_features_follow_recipe(m, "model voxelization"); !st) return st.error();
  ModelVoxelizer v;
  const Grid3u8 rec = to_recipe_frame(input_occupancy(canonical_sdf), m.orientation);
  v.input_.assign(kCells, 0);
  for (size_t c = 0; c < kCells; ++c) {
    uint64_t w = 0;
    const uint8_t* col = rec.data() + c * kN;
    for (int k = 0; k < kN; ++k) w |= uint64_t(col[k] != 0) << k;
    v.input_[c] = w;
  }
  // Packed along x (word 64 j + k, bit i) and along y (word 64 k + i, bit j).
  for (auto& in : v.input_xy_) in.assign(kCells, 0);
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j)
      for (int k = 0; k < kN; ++k)
        if (rec(i, j, k)) {
          v.input_xy_[0][size_t(j) * kN + size_t(k)] |= uint64_t(1) << i;
          v.input_xy_[1][size_t(k) * kN + size_t(i)] |= uint64_t(1) << j;
        }
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    const ModelExtrusion& mx = m.extrusions[e];
    Extrusion x;
    x.axis = int(mx.axis);
    x.op = int(mx.op);
    x.start = mx.start;
    x.end = mx.end;
    x.mask = extrusion_mask(mx);
    v.x_.push_back(std::move(x));
    v.rebuild(int(e));
  }
  return v;
}

Grid3u8 ModelVoxelizer::input_occupancy(const Grid3f& canonical_sdf) {
  Grid3u8 input(canonical_sdf.nx(), canonical_sdf.ny(), canonical_sdf.nz(), 0);
  for (size_t i = 0; i < input.size(); ++i) input.data()[i] = canonical_sdf.data()[i] < 0 ? 1 : 0;
  return input;
}

void ModelVoxelizer::add_profile(const Profile& placed, std::vector<uint8_t>& mask) {
  mask.resize(kCells, 0);
  const auto polys = flatten_profile(placed, 0.05);
  std::vector<double> xs;
  for (int j = 0; j < kN; ++j) {
    scanline_crossings(polys, j + 0.5, xs);
    for (size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Voxel centres i + 0.5 in [x0, x1).
      const int i0 = std::max(0, int(std::ceil(xs[k] - 0.5)));
      const int i1 = std::min(kN, int(std::ceil(xs[k + 1] - 0.5)));
      for (int i = i0; i < i1; ++i) mask[size_t(i) * kN + size_t(j)] = 1;
    }
  }
}

std::vector<uint8_t> ModelVoxelizer::extrusion_mask(const ModelExtrusion& x) {
  std::vector<uint8_t> mask(kCells, 0);
  for (const ModelSketch& s : x.sketches) add_profile(s.placed_profile(), mask);
  return mask;
}

namespace {

/// Words of one extrusion, profile `p` (64², by u) between the planes, along `axis`, packed along
/// `layout`: bit l of word 64 a + b is the voxel whose coordinate along `layout` is l and whose
/// coordinates along the next two axes (cyclic: x -> y -> z -> x) are a and b. Layout z is the
/// voxelizer's own (bit k of word 64 i + j: voxel (i, j, k)). Along its own axis a word is one profile
/// column (word p = the slab where p is inside); along the others one row or column of the profile.
void extrusion_words(int axis, const std::vector<uint8_t>& p, double start, double end, std::vector<uint64_t>& words,
                     int layout = int(Axis::Z)) {
  words.assign(kCells, 0);
  const uint64_t slab = slab_bits(start, end);
  const auto inside = [&](int k) { return (slab >> k) & 1u; };
  if (axis == layout) {
    for (size_t c = 0; c < kCells; ++c)
      if (p[c]) words[c] = slab;
  } else if (axis == (layout + 1) % 3) {  // word (a, b): a along the axis, b = the profile's u: row b
    std::vector<uint64_t> row(kN, 0);
    for (int u = 0; u < kN; ++u)
      for (int v = 0; v < kN; ++v) row[size_t(u)] |= uint64_t(p[size_t(u) * kN + size_t(v)] != 0) << v;
    for (int a = 0; a < kN; ++a)
      if (inside(a))
        for (int b = 0; b < kN; ++b) words[size_t(a) * kN + size_t(b)] = row[size_t(b)];
  } else {  // word (a, b): a = the profile's v, b along the axis: column a
    std::vector<uint64_t> col(kN, 0);
    for (int v = 0; v < kN; ++v)
      for (int u = 0; u < kN; ++u) col[size_t(v)] |= uint64_t(p[size_t(u) * kN + size_t(v)] != 0) << u;
    for (int b = 0; b < kN; ++b)
      if (inside(b))
        for (int a = 0; a < kN; ++a) words[size_t(a) * kN + size_t(b)] = col[size_t(a)];
  }
}

/// m op= w for the recipe's Boolean.
void apply_op(int op, const std::vector<uint64_t>& w, std::vector<uint64_t>& m) {
  switch (BoolOp(op)) {
    case BoolOp::New:
    case BoolOp::Join:
      for (size_t c = 0; c < kCells; ++c) m[c] |= w[c];
      break;
    case BoolOp::Cut:
      for (size_t c = 0; c < kCells; ++c) m[c] &= ~w[c];
      break;
    case BoolOp::Intersect:
      for (size_t c = 0; c < kCells; ++c) m[c] &= w[c];
      break;
  }
}

}  // namespace

void ModelVoxelizer::rebuild(int e) {
  Extrusion& x = x_[size_t(e)];
  extrusion_words(x.axis, x.mask, x.start, x.end, x.words);
  x.along_xy_ok = {false, false};
  dirty_ = true;
}

const std::vector<uint64_t>& ModelVoxelizer::layout_words(int e, int layout) const {
  const Extrusion& x = x_[size_t(e)];
  if (layout == int(Axis::Z)) return x.words;
  if (!x.along_xy_ok[size_t(layout)]) {
    extrusion_words(x.axis, x.mask, x.start, x.end, x.along_xy[size_t(layout)], layout);
    x.along_xy_ok[size_t(layout)] = true;
  }
  return x.along_xy[size_t(layout)];
}

double ModelVoxelizer::set_optimal_profiles(const std::vector<std::vector<uint8_t>>& neutral, const std::vector<BoolOp>& ops,
                                            bool two_orders) {
  const int n = int(x_.size());
  std::vector<std::vector<uint8_t>> first;
  double first_iou = -1;
  for (int order = 0; order < (two_orders ? 2 : 1); ++order) {
    for (int e = 0; e < n; ++e) set_profile(e, neutral[size_t(e)]);
    std::vector<int> seq;
    if (order == 1) {  // a full base slab, what cuts it, then the base, then the joins
      set_profile(0, std::vector<uint8_t>(kCells, 1));
      for (int e = 1; e < n; ++e)
        if (ops[size_t(e)] != BoolOp::Join) seq.push_back(e);
      seq.push_back(0);
      for (int e = 1; e < n; ++e)
        if (ops[size_t(e)] == BoolOp::Join) seq.push_back(e);
    } else {
      for (int e = 0; e < n; ++e) seq.push_back(e);
    }
    // A single extrusion's optimal profile does not depend on its own: one sweep is the fixed point.
    for (int sweep = 0; sweep < (n > 1 ? 2 : 1); ++sweep)
      for (int e : seq) set_profile(e, optimal_profile(e));
    const double v = iou();
    if (order == 0) {
      first_iou = v;
      for (int e = 0; e < n; ++e) first.push_back(profile(e));
    } else if (v < first_iou) {
      for (int e = 0; e < n; ++e) set_profile(e, first[size_t(e)]);
    }
  }
  return iou();
}

std::vector<uint8_t> ModelVoxelizer::optimal_profile(int e) const {
  const Extrusion& xe = x_[size_t(e)];
  // In the words packed along the extrusion's axis, word p is the voxels of profile column p: the
  // model with extrusion e's profile full (every column on) and empty.
  const int layout = xe.axis;
  const std::vector<uint64_t>& input = layout == int(Axis::Z) ? input_ : input_xy_[size_t(layout)];
  std::vector<uint64_t> full, on(kCells, 0), off(kCells, 0);
  extrusion_words(xe.axis, std::vector<uint8_t>(kCells, 1), xe.start, xe.end, full, layout);
  const std::vector<uint64_t> none(kCells, 0);
  for (size_t i = 0; i < x_.size(); ++i) {
    const std::vector<uint64_t>& w = int(i) == e ? full : layout_words(int(i), layout);
    apply_op(x_[i].op, w, on);
    apply_op(x_[i].op, int(i) == e ? none : w, off);
  }
  // Per profile column: the change of intersection and union when it is on. Outside the slab both
  // models agree, so whole voxel columns can be summed.
  std::vector<int32_t> di(kCells, 0), du(kCells, 0);
  long i_off = 0, u_off = 0;
  count_and_or(off.data(), input.data(), kCells, i_off, u_off);
  column_deltas(on.data(), off.data(), input.data(), kCells, 1, di.data(), du.data());
  return optimal_columns(di, du, i_off, u_off, kN);
}

template <class Gain>
std::vector<uint8_t> optimal_columns(const std::vector<Gain>& di, const std::vector<Gain>& du, long inter0, long uni0, int n) {
  const size_t cells = di.size();
  std::vector<uint8_t> mask(cells, 0), best(cells, 0);
  double lambda = uni0 ? double(inter0) / double(uni0) : 0.0, best_iou = lambda;
  for (int it = 0; it < 30; ++it) {
    long inter = inter0, uni = uni0;
    for (size_t c = 0; c < cells; ++c) {
      mask[c] = double(di[c]) - lambda * double(du[c]) > 0 ? 1 : 0;
      if (mask[c]) {
        inter += di[c];
        uni += du[c];
      }
    }
    const double iou = uni ? double(inter) / double(uni) : 1.0;
    if (!(iou > best_iou + 1e-12)) break;
    best_iou = lambda = iou;
    best = mask;
  }
  std::vector<uint8_t> free(cells, 0);
  for (size_t c = 0; c < cells; ++c) free[c] = di[c] == 0 && du[c] == 0;
  simplify_free_columns(best, n, free);
  return best;
}

template std::vector<uint8_t> optimal_columns<long>(const std::vector<long>&, const std::vector<long>&, long, long, int);
template std::vector<uint8_t> optimal_columns<int32_t>(const std::vector<int32_t>&, const std::vector<int32_t>&, long, long, int);

void simplify_free_columns(std::vector<uint8_t>& mask, int n, const std::vector<uint8_t>& free) {
  const size_t cells = size_t(n) * size_t(n);
  if (mask.size() != cells || free.size() != cells) return;
  // A component changes only when all of its cells are free, so the floods start at free cells and
  // run through free cells only: meeting a cell of the same value that is not free (or the border,
  // for a hole) rules the whole component out. Cells a flood reached are not started from again.
  std::vector<uint8_t> seen(cells, 0);
  std::vector<size_t> stack, comp;
  auto sweep = [&](uint8_t value, bool eight, bool enclosed_only) {
    std::fill(seen.begin(), seen.end(), 0);
    for (size_t s0 = 0; s0 < cells; ++s0) {
      if (!free[s0] || seen[s0] || (mask[s0] != 0) != (value != 0)) continue;
      comp.clear();
      stack.assign(1, s0);
      seen[s0] = 1;
      bool keep = true;  // every cell of the component free (and, for a hole, off the border)
      while (!stack.empty()) {
        const size_t c = stack.back();
        stack.pop_back();
        comp.push_back(c);
        const int u = int(c / size_t(n)), v = int(c % size_t(n));
        if (enclosed_only && (u == 0 || v == 0 || u == n - 1 || v == n - 1)) keep = false;
        for (int du = -1; du <= 1; ++du)
          for (int dv = -1; dv <= 1; ++dv) {
            if ((du == 0 && dv == 0) || (!eight && du != 0 && dv != 0)) continue;
            const int a = u + du, b = v + dv;
            if (a < 0 || b < 0 || a >= n || b >= n) continue;
            const size_t q = size_t(a) * size_t(n) + size_t(b);
            if ((mask[q] != 0) != (value != 0)) continue;
            if (!free[q]) {
              keep = false;
              continue;
            }
            if (seen[q]) continue;
            seen[q] = 1;
            stack.push_back(q);
          }
      }
      if (keep)
        for (size_t c : comp) mask[c] = value ? 0 : 1;
    }
  };
  if (std::none_of(free.begin(), free.end(), [](uint8_t f) { return f != 0; })) return;
  sweep(0, true, true);    // free holes filled
  sweep(1, false, false);  // free islands cleared
}

void ModelVoxelizer::combine() const {
  if (!dirty_) return;
  model_.assign(kCells, 0);
  for (const Extrusion& x : x_) apply_op(x.op, x.words, model_);
  dirty_ = false;
}

std::pair<long, long> ModelVoxelizer::counts() const {
  combine();
  long inter = 0, uni = 0;
  count_and_or(model_.data(), input_.data(), kCells, inter, uni);
  return {inter, uni};
}

double ModelVoxelizer::iou() const {
  const auto [inter, uni] = counts();
  return uni ? double(inter) / double(uni) : 1.0;
}

void ModelVoxelizer::set_profile(int e, const std::vector<uint8_t>& mask) {
  x_[size_t(e)].mask = mask;
  rebuild(e);
}

void ModelVoxelizer::set_planes(int e, double start, double end) {
  x_[size_t(e)].start = start;
  x_[size_t(e)].end = end;
  rebuild(e);
}

Grid3u8 ModelVoxelizer::occupancy() const {
  combine();
  Grid3u8 g(kN, kN, kN, 0);
  for (size_t c = 0; c < kCells; ++c)
    for (int k = 0; k < kN; ++k) g.data()[c * kN + size_t(k)] = uint8_t((model_[c] >> k) & 1u);
  return g;
}

namespace {

/// The planes of a recipe, one entry per envelope array (a shared plane is one array), each with the
/// extrusion sides that use it.
struct PlaneUse {
  int e = 0;
  bool end = false;
};
using PlaneGroups = std::map<int, std::vector<PlaneUse>>;

PlaneGroups plane_groups(const Recipe& recipe) {
  PlaneGroups planes;
  for (int e = 0; e < recipe.num_extrusions(); ++e) {
    planes[recipe.extrusions[size_t(e)].start.array].push_back({e, false});
    planes[recipe.extrusions[size_t(e)].end.array].push_back({e, true});
  }
  return planes;
}

/// Moves each plane (the extrusion sides that share it together) to the voxel boundary within `range`
/// of it that gives the highest IoU, keeping every extrusion at least a voxel deep. `best` is the
/// current IoU; returns the new one. Changes are described in `changes` when given.
///
/// With `reprofile` (mask fits, whose profiles are free) every extrusion takes its IoU-optimal
/// profile at every candidate position: a cut whose profile is empty changes nothing
/// wherever its plane is, so a plane and its profile are only found together.
double search_planes(ParametricModel& m, ModelVoxelizer& vox, const PlaneGroups& planes, int range, double best, int& evaluations,
                     std::vector<std::string>* changes, bool reprofile = false) {
  for (const auto& [array, uses] : planes) {
    const PlaneUse& u0 = uses.front();
    const double cur = u0.end ? m.extrusions[size_t(u0.e)].end : m.extrusions[size_t(u0.e)].start;
    double keep = cur;
    auto apply = [&](double value) {
      for (const PlaneUse& u : uses) {
        ModelExtrusion& x = m.extrusions[size_t(u.e)];
        (u.end ? x.end : x.start) = value;
        vox.set_planes(u.e, x.start, x.end);
      }
    };
    auto valid = [&](double value) {
      for (const PlaneUse& u : uses) {
        const ModelExtrusion& x = m.extrusions[size_t(u.e)];
        const double s = u.end ? x.start : value, e = u.end ? value : x.end;
        if (e - s < 1.0) return false;
      }
      return true;
    };
    // With reprofile every extrusion takes its optimal profile at each candidate (in recipe order:
    // a base, then what joins or cuts it).
    const int nx = reprofile ? int(m.extrusions.size()) : 0;
    std::vector<std::vector<uint8_t>> start_profiles, kept_profiles;
    for (int e = 0; e < nx; ++e) start_profiles.push_back(vox.profile(e));
    kept_profiles = start_profiles;
    const int lo = std::max(0, int(std::floor(cur)) - range);
    const int hi = std::min(kN, int(std::ceil(cur)) + range);
    for (int c = lo; c <= hi; ++c) {
      if ((double(c) == cur && !reprofile) || !valid(c)) continue;
      apply(c);
      for (int e = 0; e < nx; ++e) vox.set_profile(e, vox.optimal_profile(e));
      ++evaluations;
      const double iou = vox.iou();
      if (iou > best + 1e-12) {
        best = iou;
        keep = c;
        for (int e = 0; e < nx; ++e) kept_profiles[size_t(e)] = vox.profile(e);
      }
      for (int e = 0; e < nx; ++e) vox.set_profile(e, start_profiles[size_t(e)]);
    }
    apply(keep);
    for (int e = 0; e < nx; ++e) vox.set_profile(e, kept_profiles[size_t(e)]);
    if (keep != cur && changes) {
      std::string name;
      for (const PlaneUse& u : uses)
        name += (name.empty() ? "" : "=") + std::string("extrusion ") + std::to_string(u.e) + (u.end ? " end" : " start");
      changes->push_back(name + " " + format_sig(cur, 3) + " -> " + format_sig(keep, 3));
    }
  }
  return best;
}

}  // namespace

Expected<RefineReport> refine_model(ParametricModel& m, const Grid3f& canonical_sdf, const RefineOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (m.has_hole_features())
    return Error(ErrorKind::InvalidValue, "refine: the model has hole features; refine it before they are added");
  auto created = ModelVoxelizer::create(m, canonical_sdf);
  if (!created) return created.error().context("refine");
  ModelVoxelizer& vox = *created;
  RefineReport rep;
  rep.iou_before = vox.iou();
  const Recipe& recipe = m.recipe_row();

  const PlaneGroups planes = plane_groups(recipe);

  // Planes beyond the grid cut nothing more there: they are clamped to it (the voxels do not change).
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    ModelExtrusion& x = m.extrusions[e];
    const double s = std::max(0.0, x.start), t = std::min(double(kN), x.end);
    if ((s != x.start || t != x.end) && t - s >= 1.0) {
      rep.changes.push_back("extrusion " + std::to_string(e) + " clamped to the grid: [" + format_sig(x.start, 3) + ", " + format_sig(x.end, 3) + "] -> [" +
                            format_sig(s, 3) + ", " + format_sig(t, 3) + "]");
      x.start = s;
      x.end = t;
      vox.set_planes(int(e), s, t);
    }
  }
  double best = rep.iou_before;
  int sketch_evaluations = 0;
  for (int round = 0; round < opt.rounds; ++round) {
    const double round_start = best;
    ++rep.rounds;
    if (opt.planes) best = search_planes(m, vox, planes, opt.plane_range, best, rep.evaluations, &rep.changes);
    if (opt.sketches) {
      for (size_t e = 0; e < m.extrusions.size(); ++e) {
        ModelExtrusion& x = m.extrusions[e];
        for (size_t si = 0; si < x.sketches.size(); ++si) {
          const int left = opt.max_sketch_evaluations - sketch_evaluations;
          if (left < 20) break;
          std::vector<uint8_t> others(kCells, 0);
          for (size_t o = 0; o < x.sketches.size(); ++o)
            if (o != si) ModelVoxelizer::add_profile(x.sketches[o].placed_profile(), others);
          std::vector<uint8_t> mask;
          const PlacedProfileScore score = [&](const Profile& p, Vec2d t, double s) {
            mask = others;
            ModelVoxelizer::add_profile(transform_profile(p, t, s), mask);
            vox.set_profile(int(e), mask);
            return vox.iou();
          };
          // The IoU is flat between voxel centres: the first simplex must reach about a voxel and a
          // half, which for a small sketch is more than initial_step of its size.
          const Vec2d size = profile_bounds(x.sketches[si].placed_profile()).size();
          const double smallest = std::max(1e-3, std::min(size.x, size.y));
          FitOptions fo;
          fo.max_evaluations = std::min(opt.sketch_evaluations, left);
          fo.restarts = 1;
          fo.initial_step = std::min(0.3, std::max(opt.initial_step, 1.5 / smallest));
          fo.fit_scale = false;
          fo.stop_iou = 2.0;  // no early stop: the IoU of a whole model is not near 1 for blurred inputs
          auto r = refit_sketch(x.sketches[si], score, fo);
          if (r) {
            rep.evaluations += r->evaluations;
            sketch_evaluations += r->evaluations;
          }
          if (r && r->iou > best + 1e-12) {
            const double fitted = x.sketches[si].fitted_iou;
            rep.changes.push_back("extrusion " + std::to_string(e) + " sketch " + std::to_string(si) + " (" +
                                  x.sketches[si].template_name + "): model IoU " + format_sig(best, 3) + " -> " + format_sig(r->iou, 3));
            best = r->iou;
            x.sketches[si] = std::move(r->sketch);
            x.sketches[si].fitted_iou = fitted;
          }
          mask = others;
          ModelVoxelizer::add_profile(x.sketches[si].placed_profile(), mask);
          vox.set_profile(int(e), mask);
        }
      }
    }
    if (best - round_start < opt.min_gain) break;
  }
  rep.iou_after = vox.iou();
  rep.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

OccupancyExtent occupancy_extent(const Grid3u8& occupancy) {
  std::array<int, 3> lo{occupancy.nx(), occupancy.ny(), occupancy.nz()}, hi{0, 0, 0};
  for (int i = 0; i < occupancy.nx(); ++i)
    for (int j = 0; j < occupancy.ny(); ++j)
      for (int k = 0; k < occupancy.nz(); ++k)
        if (occupancy(i, j, k)) {
          const std::array<int, 3> p{i, j, k};
          for (size_t a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a] + 1);
          }
        }
  OccupancyExtent e;
  if (hi[0] > 0) {
    e.lo = lo;
    e.hi = hi;
  }
  return e;
}

Expected<MaskFit> fit_recipe_masks(int recipe_index, const Orientation& orientation, const Grid3f& canonical_sdf,
                                   const std::vector<std::pair<double, double>>& planes, const MaskFitOptions& opt) {
  if (recipe_index < 0 || recipe_index >= recipe_count()) return Error(ErrorKind::InvalidValue, "mask fit: recipe out of range");
  const Recipe& recipe = recipe_at(recipe_index);
  const int n = recipe.num_extrusions();
  if (!planes.empty() && int(planes.size()) != n)
    return Error(ErrorKind::InvalidValue, "mask fit: " + std::to_string(planes.size()) + " plane pairs for recipe " + recipe.id + " of " +
                                              std::to_string(n) + " extrusions");
  if (canonical_sdf.nx() != kN || canonical_sdf.ny() != kN || canonical_sdf.nz() != kN)
    return Error(ErrorKind::InvalidValue, "mask fit: the input grid must be 64^3");
  // The occupancy's extent along each recipe axis (voxel boundaries), for the default start.
  const Grid3u8 rec = to_recipe_frame(ModelVoxelizer::input_occupancy(canonical_sdf), orientation);
  const OccupancyExtent extent = occupancy_extent(rec);
  const std::array<int, 3>&lo = extent.lo, &hi = extent.hi;
  ParametricModel m;
  m.recipe = recipe_index;
  m.orientation = orientation;
  for (int e = 0; e < n; ++e) {
    const ExtrusionSpec& spec = recipe.extrusions[size_t(e)];
    ModelExtrusion x;
    x.axis = spec.axis;
    x.op = spec.op;
    const int a = int(spec.axis);
    x.start = planes.empty() ? (lo[size_t(a)] < hi[size_t(a)] ? lo[size_t(a)] : 0) : planes[size_t(e)].first;
    x.end = planes.empty() ? (lo[size_t(a)] < hi[size_t(a)] ? hi[size_t(a)] : kN) : planes[size_t(e)].second;
    m.extrusions.push_back(std::move(x));
  }
  // Shared planes start equal (the first use of each array sets it). Where an extrusion is then less
  // than a voxel deep (a boss starting on the top face that the extent also ends it at), its side that
  // no other extrusion shares moves out by a voxel.
  const PlaneGroups groups = plane_groups(recipe);
  std::map<int, double> value;
  for (const auto& [array, uses] : groups) {
    const PlaneUse& u0 = uses.front();
    value[array] = std::clamp(u0.end ? m.extrusions[size_t(u0.e)].end : m.extrusions[size_t(u0.e)].start, 0.0, double(kN));
  }
  for (int e = 0; e < n; ++e) {
    const int sa = recipe.extrusions[size_t(e)].start.array, ea = recipe.extrusions[size_t(e)].end.array;
    if (value[ea] - value[sa] >= 1.0) continue;
    if (groups.at(ea).size() == 1 && value[sa] + 1.0 <= kN) value[ea] = value[sa] + 1.0;
    else if (groups.at(sa).size() == 1 && value[ea] - 1.0 >= 0.0) value[sa] = value[ea] - 1.0;
  }
  for (int e = 0; e < n; ++e) {
    m.extrusions[size_t(e)].start = value[recipe.extrusions[size_t(e)].start.array];
    m.extrusions[size_t(e)].end = value[recipe.extrusions[size_t(e)].end.array];
  }
  auto created = ModelVoxelizer::create(m, canonical_sdf);
  if (!created) return created.error().context("mask fit");
  ModelVoxelizer& vox = *created;
  // An intersection starts full (it keeps everything), a join or a cut empty (it changes nothing).
  for (int e = 0; e < n; ++e)
    if (m.extrusions[size_t(e)].op == BoolOp::Intersect) vox.set_profile(e, std::vector<uint8_t>(kCells, 1));
  const std::vector<std::vector<uint8_t>> neutral = [&] {
    std::vector<std::vector<uint8_t>> p;
    for (int e = 0; e < n; ++e) p.push_back(vox.profile(e));
    return p;
  }();
  // Every plane lies where the part's cross-section changes. Without given planes, the layer
  // boundaries along each axis (the extent's ends and the slices where the section changes most) are
  // tried in every assignment to the recipe's planes, each with the optimal profiles of reprofile_all;
  // the best assignment is the start. Coordinate descent from the extent alone gets stuck where a
  // plane and a profile must move together (a boss under the base, a rib through a plate).
  auto set_all = [&](const std::map<int, double>& v) {
    for (int e = 0; e < n; ++e) {
      ModelExtrusion& x = m.extrusions[size_t(e)];
      x.start = v.at(recipe.extrusions[size_t(e)].start.array);
      x.end = v.at(recipe.extrusions[size_t(e)].end.array);
      vox.set_planes(e, x.start, x.end);
    }
  };
  // Optimal profiles in two orders, the better kept (ModelVoxelizer::set_optimal_profiles).
  std::vector<BoolOp> ops;
  for (const ModelExtrusion& x : m.extrusions) ops.push_back(x.op);
  auto reprofile_all = [&] { return vox.set_optimal_profiles(neutral, ops, n > 1); };
  if (planes.empty() && n > 1) {
    std::array<std::vector<double>, 3> cand;
    std::array<std::vector<std::pair<long, int>>, 3> layer;
    for (int a = 0; a < 3; ++a) {
      if (lo[size_t(a)] >= hi[size_t(a)]) continue;
      std::vector<long> diff(kN + 1, 0);
      for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j)
          for (int k = 0; k < kN; ++k) {
            const std::array<int, 3> p{i, j, k};
            const int c = p[size_t(a)];
            if (c == 0) continue;
            std::array<int, 3> q = p;
            --q[size_t(a)];
            diff[size_t(c)] += rec(p[0], p[1], p[2]) != rec(q[0], q[1], q[2]);
          }
      for (int c = lo[size_t(a)] + 1; c < hi[size_t(a)]; ++c)
        if (diff[size_t(c)] > 0) layer[size_t(a)].push_back({diff[size_t(c)], c});
      std::sort(layer[size_t(a)].begin(), layer[size_t(a)].end(), std::greater<>());
    }
    std::vector<int> arrays;
    for (const auto& [array, uses] : groups) arrays.push_back(array);
    auto array_axis = [&](int array) { return int(m.extrusions[size_t(groups.at(array).front().e)].axis); };
    auto candidates = [&](int keep_layers) {
      for (int a = 0; a < 3; ++a) {
        cand[size_t(a)] = {double(lo[size_t(a)]), double(hi[size_t(a)])};
        for (int t = 0; t < keep_layers && t < int(layer[size_t(a)].size()); ++t) cand[size_t(a)].push_back(layer[size_t(a)][size_t(t)].second);
      }
    };
    const int layers = std::max(0, opt.layers);
    int used_layers = layers;
    for (; used_layers >= 0; --used_layers) {
      candidates(used_layers);
      size_t combos = 1;
      for (int array : arrays) combos *= cand[size_t(array_axis(array))].size();
      if (combos <= size_t(std::max(1, opt.max_combinations))) break;
    }
    double best_start = -1;
    std::map<int, double> best_values = value, v = value;
    std::vector<size_t> idx(arrays.size(), 0);
    for (bool more = true; more;) {
      for (size_t g = 0; g < arrays.size(); ++g) v[arrays[g]] = cand[size_t(array_axis(arrays[g]))][idx[g]];
      bool ok = true;
      for (int e = 0; e < n && ok; ++e)
        ok = v[recipe.extrusions[size_t(e)].end.array] - v[recipe.extrusions[size_t(e)].start.array] >= 1.0;
      if (ok) {
        set_all(v);
        const double iou = reprofile_all();
        if (iou > best_start + 1e-12) {
          best_start = iou;
          best_values = v;
        }
      }
      more = false;
      for (size_t g = 0; g < arrays.size(); ++g) {
        if (++idx[g] < cand[size_t(array_axis(arrays[g]))].size()) {
          more = true;
          break;
        }
        idx[g] = 0;
      }
    }
    // Recipes with many planes got fewer layers each in the joint enumeration: then each extrusion's
    // two planes are enumerated over all the layers in turn, the others held (two passes).
    if (used_layers < layers) {
      candidates(layers);
      for (int pass = 0; pass < 2; ++pass)
        for (int e = 0; e < n; ++e) {
          const int sa = recipe.extrusions[size_t(e)].start.array, ea = recipe.extrusions[size_t(e)].end.array;
          const std::vector<double>& ce = cand[size_t(array_axis(sa))];
          for (double a : ce)
            for (double b : ce) {
              v = best_values;
              v[sa] = a;
              v[ea] = b;
              bool ok = true;
              for (int f = 0; f < n && ok; ++f)
                ok = v[recipe.extrusions[size_t(f)].end.array] - v[recipe.extrusions[size_t(f)].start.array] >= 1.0;
              if (!ok || v == best_values) continue;
              set_all(v);
              const double iou = reprofile_all();
              if (iou > best_start + 1e-12) {
                best_start = iou;
                best_values = v;
              }
            }
        }
    }
    set_all(best_values);
  } else {
    set_all(value);
  }
  reprofile_all();
  MaskFit out;
  double best = vox.iou();
  int evaluations = 0;
  for (int round = 0; round < opt.max_rounds; ++round) {
    const double round_start = best;
    ++out.rounds;
    for (int e = 0; e < n; ++e) {
      const std::vector<uint8_t> keep = vox.profile(e);
      vox.set_profile(e, vox.optimal_profile(e));
      const double iou = vox.iou();
      if (iou + 1e-12 < best) vox.set_profile(e, keep);  // optimal given the rest: never worse, but be safe
      else best = iou;
    }
    best = search_planes(m, vox, groups, kN, best, evaluations, nullptr, true);
    if (best - round_start < 1e-9) break;
  }
  out.iou = vox.iou();
  for (int e = 0; e < n; ++e) {
    out.planes.emplace_back(m.extrusions[size_t(e)].start, m.extrusions[size_t(e)].end);
    out.profiles.push_back(vox.profile(e));
  }
  return out;
}

}  // namespace prismcad
