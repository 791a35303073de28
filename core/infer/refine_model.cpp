#include "core/infer/refine_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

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

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

Expected<ModelVoxelizer> ModelVoxelizer::create(const ParametricModel& m, const Grid3f& canonical_sdf) {
  if (canonical_sdf.nx() != kN || canonical_sdf.ny() != kN || canonical_sdf.nz() != kN)
    return Error(ErrorKind::InvalidValue, "model voxelization: the input grid must be 64^3");
  if (m.recipe < 0 || m.recipe >= recipe_count()) return Error(ErrorKind::InvalidValue, "model voxelization: recipe out of range");
  const Recipe& recipe = m.recipe_row();
  if (int(m.extrusions.size()) != recipe.num_extrusions())
    return Error(ErrorKind::InvalidValue, "model voxelization: " + std::to_string(m.extrusions.size()) + " extrusions for recipe " +
                                              recipe.id + " of " + std::to_string(recipe.num_extrusions()));
  ModelVoxelizer v;
  const Grid3u8 rec = to_recipe_frame(input_occupancy(canonical_sdf), m.orientation);
  v.input_.assign(kCells, 0);
  for (size_t c = 0; c < kCells; ++c) {
    uint64_t w = 0;
    const uint8_t* col = rec.data() + c * kN;
    for (int k = 0; k < kN; ++k) w |= uint64_t(col[k] != 0) << k;
    v.input_[c] = w;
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

/// Words (bit k of word 64 i + j: voxel (i, j, k)) of one extrusion: profile `p` (64², by u) between
/// the planes, along `axis`.
void extrusion_words(int axis, const std::vector<uint8_t>& p, double start, double end, std::vector<uint64_t>& words) {
  words.assign(kCells, 0);
  const uint64_t slab = slab_bits(start, end);
  const auto inside = [&](int k) { return (slab >> k) & 1u; };
  if (axis == int(Axis::Z)) {  // (u, v) = (x, y)
    for (size_t c = 0; c < kCells; ++c)
      if (p[c]) words[c] = slab;
  } else if (axis == int(Axis::X)) {  // (u, v) = (y, z): a word's bits are one profile row
    std::vector<uint64_t> col(kN, 0);
    for (int j = 0; j < kN; ++j)
      for (int k = 0; k < kN; ++k) col[size_t(j)] |= uint64_t(p[size_t(j) * kN + size_t(k)] != 0) << k;
    for (int i = 0; i < kN; ++i)
      if (inside(i))
        for (int j = 0; j < kN; ++j) words[size_t(i) * kN + size_t(j)] = col[size_t(j)];
  } else {  // Y: (u, v) = (z, x)
    std::vector<uint64_t> col(kN, 0);
    for (int i = 0; i < kN; ++i)
      for (int k = 0; k < kN; ++k) col[size_t(i)] |= uint64_t(p[size_t(k) * kN + size_t(i)] != 0) << k;
    for (int j = 0; j < kN; ++j)
      if (inside(j))
        for (int i = 0; i < kN; ++i) words[size_t(i) * kN + size_t(j)] = col[size_t(i)];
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
  dirty_ = true;
}

std::vector<uint8_t> ModelVoxelizer::optimal_profile(int e) const {
  const Extrusion& xe = x_[size_t(e)];
  // The model with extrusion e's profile full (every column on) and empty.
  std::vector<uint64_t> full, on(kCells, 0), off(kCells, 0);
  extrusion_words(xe.axis, std::vector<uint8_t>(kCells, 1), xe.start, xe.end, full);
  const std::vector<uint64_t> none(kCells, 0);
  for (size_t i = 0; i < x_.size(); ++i) {
    apply_op(x_[i].op, int(i) == e ? full : x_[i].words, on);
    apply_op(x_[i].op, int(i) == e ? none : x_[i].words, off);
  }
  // Per profile column: the change of intersection and union when it is on. Outside the slab both
  // models agree, so whole voxel columns can be summed.
  std::vector<long> di(kCells, 0), du(kCells, 0);
  long i_off = 0, u_off = 0;
  for (size_t c = 0; c < kCells; ++c) {
    const uint64_t in = input_[c];
    i_off += __builtin_popcountll(off[c] & in);
    u_off += __builtin_popcountll(off[c] | in);
    if (xe.axis == int(Axis::Z)) {
      di[c] = __builtin_popcountll(on[c] & in) - __builtin_popcountll(off[c] & in);
      du[c] = __builtin_popcountll(on[c] | in) - __builtin_popcountll(off[c] | in);
      continue;
    }
    const uint64_t ci = (on[c] & in) ^ (off[c] & in), cu = (on[c] | in) ^ (off[c] | in);
    if (!(ci | cu)) continue;
    const int i = int(c / kN), j = int(c % kN);
    for (int k = 0; k < kN; ++k) {
      const int bi = int((ci >> k) & 1u), bu = int((cu >> k) & 1u);
      if (!(bi | bu)) continue;
      // Along x the column is (u, v) = (j, k); along y it is (k, i). "on" only adds voxels for a join
      // and only removes them for a cut or an intersection: the sign follows from which model has the bit.
      const size_t p = xe.axis == int(Axis::X) ? size_t(j) * kN + size_t(k) : size_t(k) * kN + size_t(i);
      const int si = ((on[c] & in) >> k) & 1u ? 1 : -1, su = ((on[c] | in) >> k) & 1u ? 1 : -1;
      di[p] += bi * si;
      du[p] += bu * su;
    }
  }
  // Dinkelbach's iteration for the ratio: take the columns with di - lambda du > 0, lambda the IoU.
  std::vector<uint8_t> mask(kCells, 0), best(kCells, 0);
  double lambda = u_off ? double(i_off) / double(u_off) : 0.0, best_iou = lambda;
  for (int it = 0; it < 30; ++it) {
    long inter = i_off, uni = u_off;
    for (size_t c = 0; c < kCells; ++c) {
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
  return best;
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
  for (size_t c = 0; c < kCells; ++c) {
    inter += __builtin_popcountll(model_[c] & input_[c]);
    uni += __builtin_popcountll(model_[c] | input_[c]);
  }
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

Expected<RefineReport> refine_model(ParametricModel& m, const Grid3f& canonical_sdf, const RefineOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  auto created = ModelVoxelizer::create(m, canonical_sdf);
  if (!created) return created.error().context("refine");
  ModelVoxelizer& vox = *created;
  RefineReport rep;
  rep.iou_before = vox.iou();
  const Recipe& recipe = m.recipe_row();

  // The planes, one entry per envelope array of the recipe (a shared plane is one array).
  struct Use {
    int e = 0;
    bool end = false;
  };
  std::map<int, std::vector<Use>> planes;
  for (int e = 0; e < recipe.num_extrusions(); ++e) {
    planes[recipe.extrusions[size_t(e)].start.array].push_back({e, false});
    planes[recipe.extrusions[size_t(e)].end.array].push_back({e, true});
  }
  auto plane_name = [&](const std::vector<Use>& uses) {
    std::string s;
    for (const Use& u : uses) s += (s.empty() ? "" : "=") + std::string("extrusion ") + std::to_string(u.e) + (u.end ? " end" : " start");
    return s;
  };

  // Planes beyond the grid cut nothing more there: they are clamped to it (the voxels do not change).
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    ModelExtrusion& x = m.extrusions[e];
    const double s = std::max(0.0, x.start), t = std::min(double(kN), x.end);
    if ((s != x.start || t != x.end) && t - s >= 1.0) {
      rep.changes.push_back("extrusion " + std::to_string(e) + " clamped to the grid: [" + fmt(x.start) + ", " + fmt(x.end) + "] -> [" +
                            fmt(s) + ", " + fmt(t) + "]");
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
    if (opt.planes) {
      for (const auto& [array, uses] : planes) {
        const Use& u0 = uses.front();
        const double cur = u0.end ? m.extrusions[size_t(u0.e)].end : m.extrusions[size_t(u0.e)].start;
        double keep = cur;
        auto apply = [&](double value) {
          for (const Use& u : uses) {
            ModelExtrusion& x = m.extrusions[size_t(u.e)];
            (u.end ? x.end : x.start) = value;
            vox.set_planes(u.e, x.start, x.end);
          }
        };
        auto valid = [&](double value) {
          for (const Use& u : uses) {
            const ModelExtrusion& x = m.extrusions[size_t(u.e)];
            const double s = u.end ? x.start : value, e = u.end ? value : x.end;
            if (e - s < 1.0) return false;
          }
          return true;
        };
        const int lo = std::max(0, int(std::floor(cur)) - opt.plane_range);
        const int hi = std::min(kN, int(std::ceil(cur)) + opt.plane_range);
        for (int c = lo; c <= hi; ++c) {
          if (double(c) == cur || !valid(c)) continue;
          apply(c);
          ++rep.evaluations;
          const double iou = vox.iou();
          if (iou > best + 1e-12) {
            best = iou;
            keep = c;
          }
        }
        apply(keep);
        if (keep != cur) rep.changes.push_back(plane_name(uses) + " " + fmt(cur) + " -> " + fmt(keep));
      }
    }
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
                                  x.sketches[si].template_name + "): model IoU " + fmt(best) + " -> " + fmt(r->iou));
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

}  // namespace prismcad
