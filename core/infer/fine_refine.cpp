#include "core/infer/fine_refine.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "core/common/bit_count.h"
#include "core/common/format.h"
#include "core/infer/corner_fillets.h"
#include "core/infer/edge_moves.h"
#include "core/infer/fit_sketch.h"
#include "core/infer/loop_choice.h"
#include "core/infer/polygon_sketch.h"
#include "core/infer/refine_model.h"
#include "core/infer/through_holes.h"
#include "core/model/model_repair.h"
#include "core/sketch/rasterize.h"
#include "core/sketch/solver.h"

namespace prismcad {

namespace {

uint64_t reverse_bits(uint64_t v) {
  v = ((v >> 1) & 0x5555555555555555ull) | ((v & 0x5555555555555555ull) << 1);
  v = ((v >> 2) & 0x3333333333333333ull) | ((v & 0x3333333333333333ull) << 2);
  v = ((v >> 4) & 0x0F0F0F0F0F0F0F0Full) | ((v & 0x0F0F0F0F0F0F0F0Full) << 4);
  v = ((v >> 8) & 0x00FF00FF00FF00FFull) | ((v & 0x00FF00FF00FF00FFull) << 8);
  v = ((v >> 16) & 0x0000FFFF0000FFFFull) | ((v & 0x0000FFFF0000FFFFull) << 16);
  return (v >> 32) | (v << 32);
}

/// Words of the slices k along an axis whose cell centre (k + 0.5) h lies in [start, end].
std::vector<uint64_t> slab_words(int n, double start, double end) {
  const double h = 64.0 / double(n);
  std::vector<uint64_t> w(size_t(n / 64), 0);
  for (int k = 0; k < n; ++k) {
    const double c = (k + 0.5) * h;
    if (c >= start && c <= end) w[size_t(k / 64)] |= uint64_t(1) << (k % 64);
  }
  return w;
}

/// Words of one extrusion (column (i, j) of the recipe frame is words [(i n + j) W, + W)): profile
/// `p` (n², by u) between the planes, along `axis`; the layout of refine_model.cpp's, n / 64 words deep.
void extrusion_words(int n, int axis, const std::vector<uint8_t>& p, double start, double end, std::vector<uint64_t>& words) {
  const size_t W = size_t(n / 64), cols = size_t(n) * size_t(n);
  words.assign(cols * W, 0);
  const std::vector<uint64_t> slab = slab_words(n, start, end);
  const auto inside = [&](int k) { return (slab[size_t(k / 64)] >> (k % 64)) & 1u; };
  if (axis == int(Axis::Z)) {  // (u, v) = (x, y)
    for (size_t c = 0; c < cols; ++c)
      if (p[c]) std::copy(slab.begin(), slab.end(), words.begin() + long(c * W));
    return;
  }
  // Along x the profile is (u, v) = (y, z): a column's bits are profile row u = j; along y it is
  // (z, x): the column's bits are the profile cells (k, i).
  std::vector<uint64_t> col(size_t(n) * W, 0);
  for (int a = 0; a < n; ++a)
    for (int k = 0; k < n; ++k) {
      const size_t pi = axis == int(Axis::X) ? size_t(a) * size_t(n) + size_t(k) : size_t(k) * size_t(n) + size_t(a);
      if (p[pi]) col[size_t(a) * W + size_t(k / 64)] |= uint64_t(1) << (k % 64);
    }
  for (int s = 0; s < n; ++s) {
    if (!inside(s)) continue;
    for (int t = 0; t < n; ++t) {
      // X: slab along i (s), column j = t reads col[t]; Y: slab along j (s), column i = t reads col[t].
      const size_t c = axis == int(Axis::X) ? size_t(s) * size_t(n) + size_t(t) : size_t(t) * size_t(n) + size_t(s);
      std::copy(col.begin() + long(size_t(t) * W), col.begin() + long(size_t(t + 1) * W), words.begin() + long(c * W));
    }
  }
}

void apply_op(int op, const std::vector<uint64_t>& w, std::vector<uint64_t>& m) {
  const size_t n = m.size();
  switch (BoolOp(op)) {
    case BoolOp::New:
    case BoolOp::Join:
      for (size_t c = 0; c < n; ++c) m[c] |= w[c];
      break;
    case BoolOp::Cut:
      for (size_t c = 0; c < n; ++c) m[c] &= ~w[c];
      break;
    case BoolOp::Intersect:
      for (size_t c = 0; c < n; ++c) m[c] &= w[c];
      break;
  }
}

}  // namespace

FineOccupancy fine_to_recipe_frame(const FineOccupancy& in, const Orientation& o) {
  if (o.is_identity() || in.empty()) return in;
  const int n = in.n;
  const size_t W = size_t(in.words_per_column());
  FineOccupancy out(n);
  // Input coordinate along input axis src[r] for recipe coordinate p: p or n - 1 - p.
  auto input_cell = [&](int r, int p) { return o.flip[size_t(r)] ? n - 1 - p : p; };
  if (o.src[2] == 2) {  // recipe z is input z: whole columns, reversed when flipped
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        std::array<int, 3> q{0, 0, 0};
        q[size_t(o.src[0])] = input_cell(0, i);
        q[size_t(o.src[1])] = input_cell(1, j);
        const uint64_t* src = in.bits.data() + in.word(q[0], q[1], 0);
        uint64_t* dst = out.bits.data() + out.word(i, j, 0);
        for (size_t w = 0; w < W; ++w) dst[w] = o.flip[2] ? reverse_bits(src[W - 1 - w]) : src[w];
      }
    return out;
  }
  // Recipe z runs along input x or y: the bits are gathered. Input z is recipe axis rz; iterating it
  // innermost on the input side reads whole words.
  int rz = 0;
  for (int r = 0; r < 3; ++r)
    if (o.src[size_t(r)] == 2) rz = r;
  std::array<int, 3> p{0, 0, 0}, q{0, 0, 0};
  for (p[2] = 0; p[2] < n; ++p[2]) {
    q[size_t(o.src[2])] = input_cell(2, p[2]);
    const int ra = rz == 0 ? 1 : 0;  // the recipe axis (of x, y) that is not rz
    for (p[size_t(ra)] = 0; p[size_t(ra)] < n; ++p[size_t(ra)]) {
      q[size_t(o.src[size_t(ra)])] = input_cell(ra, p[size_t(ra)]);
      q[2] = 0;
      const uint64_t* src = in.bits.data() + in.word(q[0], q[1], 0);
      for (size_t w = 0; w < W; ++w) {
        uint64_t v = src[w];
        while (v) {
          const int b = __builtin_ctzll(v);
          v &= v - 1;
          const int qz = int(w) * 64 + b;
          p[size_t(rz)] = o.flip[size_t(rz)] ? n - 1 - qz : qz;
          out.set(p[0], p[1], p[2]);
        }
      }
    }
  }
  return out;
}

Expected<FineModelVoxelizer> FineModelVoxelizer::create(const ParametricModel& m, const FineOccupancy& fine) {
  if (fine.empty() || fine.n % 64 != 0 || fine.n < 64)
    return Error(ErrorKind::InvalidValue, "fine voxelization: the fine input must have n a positive multiple of 64 (n = " +
                                              std::to_string(fine.n) + ")");
  const size_t expect = size_t(fine.n) * size_t(fine.n) * size_t(fine.n / 64);
  if (fine.bits.size() != expect)
    return Error(ErrorKind::InvalidValue, "fine voxelization: the fine input holds " + std::to_string(fine.bits.size()) +
                                              " words, not the " + std::to_string(expect) + " of n = " + std::to_string(fine.n));
  if (Status st = hole_features_follow_recipe(m, "fine voxelization"); !st) return st.error();
  FineModelVoxelizer v;
  v.n_ = fine.n;
  v.input_ = fine_to_recipe_frame(fine, m.orientation);
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    const ModelExtrusion& mx = m.extrusions[e];
    Extrusion x;
    x.axis = int(mx.axis);
    x.op = int(mx.op);
    x.start = mx.start;
    x.end = mx.end;
    x.mask = extrusion_mask(mx, v.n_);
    v.x_.push_back(std::move(x));
    v.rebuild(int(e));
  }
  return v;
}

void FineModelVoxelizer::add_profile(const Profile& placed, int n, std::vector<uint8_t>& mask) {
  const double h = 64.0 / double(n);
  mask.resize(size_t(n) * size_t(n), 0);
  const auto polys = flatten_profile(placed, 0.05 * h);
  std::vector<double> xs;
  for (int j = 0; j < n; ++j) {
    scanline_crossings(polys, (j + 0.5) * h, xs);
    for (size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Cell centres (i + 0.5) h in [x0, x1).
      const int i0 = std::max(0, int(std::ceil(xs[k] / h - 0.5)));
      const int i1 = std::min(n, int(std::ceil(xs[k + 1] / h - 0.5)));
      for (int i = i0; i < i1; ++i) mask[size_t(i) * size_t(n) + size_t(j)] = 1;
    }
  }
}

std::vector<uint8_t> FineModelVoxelizer::extrusion_mask(const ModelExtrusion& x, int n) {
  std::vector<uint8_t> mask(size_t(n) * size_t(n), 0);
  for (const ModelSketch& s : x.sketches) add_profile(s.placed_profile(), n, mask);
  return mask;
}

void FineModelVoxelizer::rebuild(int e) {
  Extrusion& x = x_[size_t(e)];
  extrusion_words(n_, x.axis, x.mask, x.start, x.end, x.words);
  dirty_ = true;
}

void FineModelVoxelizer::combine() const {
  if (!dirty_) return;
  model_.assign(input_.bits.size(), 0);
  for (const Extrusion& x : x_) apply_op(x.op, x.words, model_);
  dirty_ = false;
}

std::pair<long, long> FineModelVoxelizer::counts() const {
  combine();
  long inter = 0, uni = 0;
  count_and_or(model_.data(), input_.bits.data(), model_.size(), inter, uni);
  return {inter, uni};
}

double FineModelVoxelizer::iou() const {
  const auto [inter, uni] = counts();
  return uni ? double(inter) / double(uni) : 1.0;
}

void FineModelVoxelizer::set_profile(int e, const std::vector<uint8_t>& mask) {
  x_[size_t(e)].mask = mask;
  rebuild(e);
}

void FineModelVoxelizer::set_planes(int e, double start, double end) {
  x_[size_t(e)].start = start;
  x_[size_t(e)].end = end;
  rebuild(e);
}

FineOccupancy FineModelVoxelizer::occupancy() const {
  combine();
  FineOccupancy out(n_);
  out.bits = model_;
  return out;
}

FineModelVoxelizer::ColumnGains FineModelVoxelizer::column_gains(int e) const {
  const Extrusion& xe = x_[size_t(e)];
  const size_t cells = size_t(n_) * size_t(n_), W = size_t(n_ / 64), words = cells * W;
  std::vector<uint64_t> full, on(words, 0), off(words, 0);
  extrusion_words(n_, xe.axis, std::vector<uint8_t>(cells, 1), xe.start, xe.end, full);
  for (size_t i = 0; i < x_.size(); ++i) {
    apply_op(x_[i].op, int(i) == e ? full : x_[i].words, on);
    if (int(i) != e) apply_op(x_[i].op, x_[i].words, off);
    else if (BoolOp(x_[i].op) == BoolOp::Intersect) std::fill(off.begin(), off.end(), 0);  // an empty intersection keeps nothing
  }
  ColumnGains g;
  g.di.assign(cells, 0);
  g.du.assign(cells, 0);
  const uint64_t* in = input_.bits.data();
  count_and_or(off.data(), in, words, g.inter, g.uni);
  if (xe.axis == int(Axis::Z)) {
    column_deltas(on.data(), off.data(), in, cells, W, g.di.data(), g.du.data());
    return g;
  }
  for (size_t c = 0; c < cells; ++c) {
    for (size_t w = 0; w < W; ++w) {
      const size_t a = c * W + w;
      const uint64_t oi = on[a] & in[a], fi = off[a] & in[a], ou = on[a] | in[a], fu = off[a] | in[a];
      uint64_t diff = (oi ^ fi) | (ou ^ fu);
      if (!diff) continue;
      const int i = int(c / size_t(n_)), j = int(c % size_t(n_));
      while (diff) {
        const int b = __builtin_ctzll(diff);
        diff &= diff - 1;
        const int k = int(w) * 64 + b;
        // Along x the column is (u, v) = (j, k); along y it is (k, i).
        const size_t p = xe.axis == int(Axis::X) ? size_t(j) * size_t(n_) + size_t(k) : size_t(k) * size_t(n_) + size_t(i);
        g.di[p] += int(((oi >> b) & 1u)) - int(((fi >> b) & 1u));
        g.du[p] += int(((ou >> b) & 1u)) - int(((fu >> b) & 1u));
      }
    }
  }
  return g;
}

std::vector<uint8_t> FineModelVoxelizer::optimal_profile(int e) const {
  const ColumnGains g = column_gains(e);
  return optimal_columns(g.di, g.du, g.inter, g.uni, n_);
}

namespace {

struct PlaneUse {
  int e = 0;
  bool end = false;
};

/// A face along `axis` near `value` in the 64³ SDF (recipe frame): in every voxel column along the
/// axis, the linear zero crossing between neighbouring voxel centres nearest `value` (within a voxel);
/// the median of those crossings when at least `min_columns` columns have one. An exact SDF is linear
/// across a planar face away from its edges, so the crossings there are the face's position.
std::optional<double> sdf_plane(const Grid3f& r, int axis, double value, int min_columns = 8) {
  const int n = r.nx();
  const int k0 = int(std::floor(value - 0.5));
  std::vector<double> zs;
  for (int p = 0; p < n; ++p)
    for (int q = 0; q < n; ++q) {
      auto at = [&](int k) { return axis == 0 ? r(k, p, q) : axis == 1 ? r(p, k, q) : r(p, q, k); };
      double bestz = 0, bestd = 1.0;
      for (int k = k0 - 1; k <= k0 + 1; ++k) {
        if (k < 0 || k + 1 >= n) continue;
        const double s0 = at(k), s1 = at(k + 1);
        if ((s0 < 0) == (s1 < 0)) continue;
        const double z = k + 0.5 + s0 / (s0 - s1);
        if (std::abs(z - value) < bestd) {
          bestd = std::abs(z - value);
          bestz = z;
        }
      }
      if (bestd < 1.0) zs.push_back(bestz);
    }
  if (int(zs.size()) < min_columns) return std::nullopt;
  std::nth_element(zs.begin(), zs.begin() + long(zs.size() / 2), zs.end());
  return zs[zs.size() / 2];
}

/// The input's exact faces normal to recipe axis r (FineOccupancy::faces, canonical frame) in the recipe
/// frame of `o`: input axis src[r], the position and the normal reversed where flip[r].
std::vector<AxisFace> recipe_faces(const FineOccupancy& fine, const Orientation& o, int r) {
  std::vector<AxisFace> out = fine.faces[size_t(o.src[size_t(r)])];
  if (o.flip[size_t(r)]) {
    for (AxisFace& f : out) {
      f.at = 64.0 - f.at;
      f.sign = -f.sign;
    }
    std::reverse(out.begin(), out.end());
  }
  return out;
}

/// The moves of a sketch's `loops` loops all at once (`find(-1)`, applied by `apply`, which says
/// whether it kept them); where that is refused, each loop's (`find(l)`) on its own, when they are not
/// all of them.
template <typename Find, typename Apply>
void all_or_loop_by_loop(size_t loops, const Find& find, const Apply& apply) {
  const auto all = find(-1);
  if (all.empty() || apply(all)) return;
  for (size_t l = 0; l < loops; ++l) {
    const auto one = find(long(l));
    if (!one.empty() && one.size() < all.size()) apply(one);
  }
}

/// The fine IoU of extrusion e with one sketch's placed profile added to the fixed mask of its other
/// sketches, from the column gains (see the header): per-row prefix sums of the gains of the columns
/// the others leave free.
class SketchObjective {
 public:
  SketchObjective(const FineModelVoxelizer::ColumnGains& g, const std::vector<uint8_t>& others, int n) : n_(n) {
    inter_ = g.inter;
    uni_ = g.uni;
    const size_t N = size_t(n);
    pi_.assign(N * (N + 1), 0);
    pu_.assign(N * (N + 1), 0);
    for (size_t j = 0; j < N; ++j) {
      long* ri = &pi_[j * (N + 1)];
      long* ru = &pu_[j * (N + 1)];
      for (size_t i = 0; i < N; ++i) {
        const size_t c = i * N + j;
        const bool taken = others[c] != 0;
        if (taken) {
          inter_ += g.di[c];
          uni_ += g.du[c];
        }
        ri[i + 1] = ri[i] + (taken ? 0 : g.di[c]);
        ru[i + 1] = ru[i] + (taken ? 0 : g.du[c]);
      }
    }
  }
  double operator()(const Profile& placed) {
    const double h = 64.0 / double(n_);
    const size_t N = size_t(n_);
    const auto polys = flatten_profile(placed, 0.05 * h);
    long inter = inter_, uni = uni_;
    for (int j = 0; j < n_; ++j) {
      scanline_crossings(polys, (j + 0.5) * h, xs_);
      const long* ri = &pi_[size_t(j) * (N + 1)];
      const long* ru = &pu_[size_t(j) * (N + 1)];
      for (size_t k = 0; k + 1 < xs_.size(); k += 2) {
        const int i0 = std::clamp(int(std::ceil(xs_[k] / h - 0.5)), 0, n_);
        const int i1 = std::clamp(int(std::ceil(xs_[k + 1] / h - 0.5)), 0, n_);
        if (i1 <= i0) continue;
        inter += ri[i1] - ri[i0];
        uni += ru[i1] - ru[i0];
      }
    }
    return uni ? double(inter) / double(uni) : 1.0;
  }

 private:
  int n_;
  long inter_ = 0, uni_ = 0;
  std::vector<long> pi_, pu_;
  std::vector<double> xs_;
};

/// The n² mask of extrusion x's sketches other than `si` (what SketchObjective holds fixed).
std::vector<uint8_t> other_sketches_mask(const ModelExtrusion& x, size_t si, int n) {
  std::vector<uint8_t> others(size_t(n) * size_t(n), 0);
  for (size_t o = 0; o < x.sketches.size(); ++o)
    if (o != si) FineModelVoxelizer::add_profile(x.sketches[o].placed_profile(), n, others);
  return others;
}

/// FineRefineOptions::hole_radius_share for one sketch of an extrusion along `axis`: each circle with a
/// driving Diameter or Radius dimension whose placed centre lies inside a round through hole of `holes`
/// along that axis, with a radius within a factor 2 of the hole's and off it by more than the share,
/// is given the hole's radius (the sketch solved again) when `objective` (the fine IoU with the placed
/// profile) does not drop and `swap` (the 64³ guard) allows it. Returns the number of circles changed.
template <typename Swap>
int circles_onto_holes(ModelSketch& sk, Axis axis, const std::vector<ThroughHole>& holes, SketchObjective& objective,
                       const FineRefineOptions& opt, Swap& swap) {
  if (!(sk.scale > 0) || holes.empty()) return 0;
  const auto [au, av] = profile_axes(axis);
  int changed = 0;
  for (size_t ci = 0; ci < sk.sketch.circles.size(); ++ci) {
    std::string name;
    bool radius_dim = false;
    for (const Constraint& c : sk.sketch.constraints)
      if ((c.kind == ConstraintKind::Diameter || c.kind == ConstraintKind::Radius) && !c.dimension.empty() &&
          c.refs.size() == 1 && c.refs[0].kind == EntityKind::Circle && c.refs[0].index == int(ci)) {
        name = c.dimension;
        radius_dim = c.kind == ConstraintKind::Radius;
      }
    const SketchCircle& circle = sk.sketch.circles[ci];
    if (name.empty() || circle.construction) continue;
    const Vec2d centre = sk.translation + sk.sketch.pos(circle.center) * sk.scale;
    const double r = circle.radius * sk.scale;
    for (const ThroughHole& h : holes) {
      if (h.axis != int(axis)) continue;
      // The hole's centre in (u, v): its (a, b) are the two other axes in increasing order.
      const Vec2d hc = int(au) < int(av) ? h.centre : Vec2d{h.centre.y, h.centre.x};
      if (!(norm(centre - hc) < h.radius) || !(r < 2 * h.radius && r > 0.5 * h.radius)) continue;
      if (!(std::abs(r - h.radius) > opt.hole_radius_share * h.radius)) break;
      // The other dimensions keep their values (instantiate_template starts from the sketch itself;
      // an unknown name fails there).
      auto solved = instantiate_template(sk.sketch, {{name, (radius_dim ? 1.0 : 2.0) * h.radius / sk.scale}});
      if (!solved) break;
      auto trial = make_model_sketch(*solved, sk.translation, sk.scale, sk.fitted_iou);
      if (!trial) break;
      trial->template_name = sk.template_name;
      if (objective(trial->placed_profile()) >= objective(sk.placed_profile()) && swap(sk, *trial)) ++changed;
      break;
    }
  }
  return changed;
}

}  // namespace

AxisCylinder recipe_cylinder(const AxisCylinder& c, const Orientation& o, Axis r) {
  const int src = o.src[size_t(r)];
  const int i0 = src == 0 ? 1 : 0;  // the canonical axis of c.a (c.b: the other one)
  auto coord = [&](Axis q) {
    const double v = o.src[size_t(q)] == i0 ? c.a : c.b;
    return o.flip[size_t(q)] ? 64.0 - v : v;
  };
  const auto [au, av] = profile_axes(r);
  AxisCylinder out = c;
  out.a = coord(au);
  out.b = coord(av);
  if (o.flip[size_t(r)]) {
    out.lo = 64.0 - c.hi;
    out.hi = 64.0 - c.lo;
  }
  return out;
}

Expected<FineRefineReport> fine_refine(ParametricModel& m, const FineOccupancy& fine, const FineRefineOptions& opt,
                                       const Grid3f* canonical_sdf) {
  const auto t0 = std::chrono::steady_clock::now();
  if (canonical_sdf && (canonical_sdf->nx() != 64 || canonical_sdf->ny() != 64 || canonical_sdf->nz() != 64))
    return Error(ErrorKind::InvalidValue, "fine refinement: the input SDF must be 64^3");
  const Grid3f recipe_sdf = canonical_sdf && (opt.sdf_planes || opt.sdf_sketches || opt.max_iou64_drop >= 0)
                                ? to_recipe_frame(*canonical_sdf, m.orientation)
                                : Grid3f();
  const LoopChoiceOptions lc;
  if (m.has_hole_features())
    return Error(ErrorKind::InvalidValue, "fine refinement: the model has hole features; refine it before they are added");
  auto created = FineModelVoxelizer::create(m, fine);
  if (!created) return created.error().context("fine refinement");
  FineModelVoxelizer& vox = *created;
  const int n = vox.n();
  const double h = vox.cell();
  FineRefineReport rep;
  rep.n = n;
  rep.iou_before = vox.iou();
  const Recipe& recipe = m.recipe_row();
  std::map<int, std::vector<PlaneUse>> planes;
  for (int e = 0; e < recipe.num_extrusions(); ++e) {
    planes[recipe.extrusions[size_t(e)].start.array].push_back({e, false});
    planes[recipe.extrusions[size_t(e)].end.array].push_back({e, true});
  }
  double best = rep.iou_before;
  int sketch_evaluations = 0;
  // The 64³ guard (FineRefineOptions::max_iou64_drop): true when the model as it is now keeps the
  // 64³ IoU within the allowed drop; a change that fails it is undone.
  const bool guard = canonical_sdf && opt.max_iou64_drop >= 0;
  auto iou64 = [&]() -> double {
    auto v = ModelVoxelizer::create(m, *canonical_sdf);
    if (!v) return -1.0;
    const Grid3u8 occ = v->occupancy();  // recipe frame, as recipe_sdf
    long inter = 0, uni = 0;
    for (size_t i = 0; i < occ.size(); ++i) {
      const float d = recipe_sdf.data()[i];
      if (std::abs(d) < opt.iou64_band) continue;  // on the surface: the fine cells decide
      const bool a = occ.data()[i] != 0, b = d < 0;
      inter += a && b;
      uni += a || b;
    }
    return uni ? double(inter) / double(uni) : 1.0;
  };
  if (canonical_sdf) rep.iou64_before = iou64();
  auto guard_ok = [&]() {
    if (!guard || rep.iou64_before < 0) return true;
    const double gain = std::max(0.0, vox.iou() - rep.iou_before);  // in fine IoU since the stage began
    if (iou64() >= rep.iou64_before - std::max(opt.max_iou64_drop, opt.iou64_drop_per_fine_gain * gain)) return true;
    ++rep.guarded;
    return false;
  };
  // A sketch replaced by `trial` when the guard allows it (then `trial` holds the old one).
  auto guarded_swap = [&](ModelSketch& current, ModelSketch& trial) {
    std::swap(current, trial);
    if (guard_ok()) return true;
    std::swap(current, trial);
    return false;
  };
  // A plane shared by `uses` set to `value` in each extrusion (and the voxelizer); the least thickness
  // of those extrusions with it there; its name in the report ("extrusion 0 end=extrusion 1 start").
  auto set_plane = [&](const std::vector<PlaneUse>& uses, double value) {
    for (const PlaneUse& u : uses) {
      ModelExtrusion& x = m.extrusions[size_t(u.e)];
      (u.end ? x.end : x.start) = value;
      vox.set_planes(u.e, x.start, x.end);
    }
  };
  auto min_thickness = [&](const std::vector<PlaneUse>& uses, double value) {
    double least = std::numeric_limits<double>::infinity();
    for (const PlaneUse& u : uses) {
      const ModelExtrusion& x = m.extrusions[size_t(u.e)];
      least = std::min(least, u.end ? value - x.start : x.end - value);
    }
    return least;
  };
  auto plane_name = [](const std::vector<PlaneUse>& uses) {
    std::string name;
    for (const PlaneUse& u : uses)
      name += (name.empty() ? "" : "=") + std::string("extrusion ") + std::to_string(u.e) + (u.end ? " end" : " start");
    return name;
  };
  const int range = std::max(1, int(std::ceil(opt.plane_range / h)));
  for (int round = 0; round < opt.rounds; ++round) {
    const double round_start = best;
    ++rep.rounds;
    if (opt.planes) {
      for (const auto& [array, uses] : planes) {
        const PlaneUse& u0 = uses.front();
        const double cur = u0.end ? m.extrusions[size_t(u0.e)].end : m.extrusions[size_t(u0.e)].start;
        double keep = cur;
        auto apply = [&](double value) { set_plane(uses, value); };
        auto valid = [&](double value) { return min_thickness(uses, value) >= h - 1e-9; };
        // Only a fine cell centre crossed changes the cells: the boundaries are all the choices.
        const long b0 = std::lround(cur / h);
        for (long b = std::max(0L, b0 - range); b <= std::min(long(n), b0 + range); ++b) {
          const double c = double(b) * h;
          if (c == cur || !valid(c)) continue;
          apply(c);
          ++rep.evaluations;
          const double iou = vox.iou();
          if (iou > best + 1e-12) {
            best = iou;
            keep = c;
          }
        }
        // Every value strictly between the fine cell centres on either side of the chosen boundary (or
        // of the current value, when it stays) gives the same cells: within that range the plane goes to
        // the input SDF's face (sdf_planes), else with nearest_consistent to the value closest to the
        // current one (an earlier stage's estimate, moved no further than the cells require), else it
        // stays on the boundary (the middle of the range).
        {
          const double lo_c = keep != cur ? keep - 0.5 * h : (std::floor(cur / h - 0.5) + 0.5) * h;
          const double margin = 0.01 * h;
          std::optional<double> target;
          if (!recipe_sdf.empty() && opt.sdf_planes) target = sdf_plane(recipe_sdf, int(m.extrusions[size_t(u0.e)].axis), keep);
          if (!target && keep != cur && opt.nearest_consistent) target = cur;
          if (target) {
            const double v = std::clamp(*target, lo_c + margin, lo_c + h - margin);
            if (v != keep && valid(v)) {
              apply(v);
              if (vox.iou() == best) keep = v;
            }
          }
        }
        apply(keep);
        if (std::abs(keep - cur) > 1e-9 && !guard_ok()) {
          apply(cur);
          keep = cur;
          best = vox.iou();
        }
        if (std::abs(keep - cur) > 1e-9) rep.changes.push_back(plane_name(uses) + " " + format_sig(cur) + " -> " + format_sig(keep));
      }
    }
    if (opt.sketches) {
      for (size_t e = 0; e < m.extrusions.size(); ++e) {
        ModelExtrusion& x = m.extrusions[e];
        if (x.sketches.empty()) continue;
        const FineModelVoxelizer::ColumnGains gains = vox.column_gains(int(e));
        std::optional<Grid2f> field;
        if (!recipe_sdf.empty() && opt.sdf_sketches) {
          auto f = extrusion_field(recipe_sdf, x.axis, x.start, x.end, lc);
          if (f) field = std::move(*f);
        }
        for (size_t si = 0; si < x.sketches.size(); ++si) {
          const int left = opt.max_sketch_evaluations - sketch_evaluations;
          if (left < 20) break;
          SketchObjective objective(gains, other_sketches_mask(x, si, n), n);
          const double start = objective(x.sketches[si].placed_profile());
          const PlacedProfileScore score = [&](const Profile& p, Vec2d t, double s) { return objective(transform_profile(p, t, s)); };
          const Vec2d size = profile_bounds(x.sketches[si].placed_profile()).size();
          const double smallest = std::max(1e-3, std::min(size.x, size.y));
          FitOptions fo;
          fo.max_evaluations = std::min(opt.sketch_evaluations, left);
          fo.restarts = 1;
          fo.initial_step = std::clamp(opt.step_voxels / smallest, 0.002, 0.3);
          fo.fit_scale = false;
          fo.xtol_rel = 1e-6;
          fo.ftol_abs = 1e-7;
          fo.stop_iou = 2.0;  // no early stop
          fo.widen = opt.widen_dimensions;
          auto r = refit_sketch(x.sketches[si], score, fo);
          if (r) {
            rep.evaluations += r->evaluations;
            sketch_evaluations += r->evaluations;
          }
          if (r && r->iou > start + 1e-12 && guarded_swap(x.sketches[si], r->sketch)) {
            x.sketches[si].fitted_iou = r->sketch.fitted_iou;  // the 2D fit's, which the old sketch holds now
            rep.changes.push_back("extrusion " + std::to_string(e) + " sketch " + std::to_string(si) + " (" +
                                  x.sketches[si].template_name + "): fine IoU " + format_sig(start) + " -> " + format_sig(r->iou));
          }
          // The cells fix the sketch's edges only to within a fine cell: with the input SDF, the sketch
          // then moves (Nelder-Mead again) to where its boundary lies closest to the SDF's zero level set
          // (loop_choice.h's boundary RMS), never losing a cell of fine IoU.
          if (field) {
            const double ref = objective(x.sketches[si].placed_profile());
            const double rms0 = boundary_rms(x.sketches[si].placed_profile(), *field, lc);
            const PlacedProfileScore polish = [&](const Profile& p, Vec2d t, double sc) {
              const Profile placed = transform_profile(p, t, sc);
              const double f = objective(placed);
              if (f < ref) return f - 1.0;
              return 1.0 - boundary_rms(placed, *field, lc) / lc.clamp;
            };
            FitOptions po = fo;
            po.max_evaluations = opt.sdf_sketch_evaluations;
            po.initial_step = std::clamp(0.25 * opt.step_voxels / smallest, 0.001, 0.3);
            auto q = po.max_evaluations > 0 ? refit_sketch(x.sketches[si], polish, po) : Expected<FitResult>(Error(ErrorKind::InvalidValue, "off"));
            if (q) {
              rep.evaluations += q->evaluations;
              sketch_evaluations += q->evaluations;
            }
            if (q && q->iou > 1.0 - rms0 / lc.clamp + 1e-9 && guarded_swap(x.sketches[si], q->sketch)) {
              x.sketches[si].fitted_iou = q->sketch.fitted_iou;
              rep.changes.push_back("extrusion " + std::to_string(e) + " sketch " + std::to_string(si) + " (" +
                                    x.sketches[si].template_name + "): boundary RMS to the input SDF " + format_sig(rms0) + " -> " +
                                    format_sig((1.0 - q->iou) * lc.clamp));
            }
          }
        }
        vox.set_profile(int(e), FineModelVoxelizer::extrusion_mask(x, n));
        best = vox.iou();
      }
    }
    if (best - round_start < opt.min_gain) break;
  }
  // Exact faces (FineOccupancy::faces, a mesh or STEP input): the cells place a plane only to within a
  // cell, the surface says where the face is. Each plane goes to the largest face within
  // exact_face_range cells of it whose outward normal is the one the plane's first extrusion gives it
  // (an added extrusion's end faces +axis, its start -axis; a cut's the other way) and whose area is at
  // least exact_face_min_area of that extrusion's profile; both faces of a sheet thinner than a cell,
  // which the cells keep one cell thick, are then where they are.
  if (opt.exact_face_range > 0) {
    for (const auto& [array, uses] : planes) {
      const PlaneUse& u0 = uses.front();
      const ModelExtrusion& x0 = m.extrusions[size_t(u0.e)];
      const std::vector<AxisFace> faces = recipe_faces(fine, m.orientation, int(x0.axis));
      if (faces.empty()) continue;
      const int sign = (u0.end != (x0.op == BoolOp::Cut)) ? 1 : -1;
      const double cur = u0.end ? x0.end : x0.start;
      const std::vector<uint8_t> mask = FineModelVoxelizer::extrusion_mask(x0, n);
      const double profile_area = double(std::count(mask.begin(), mask.end(), uint8_t(1))) * h * h;
      const AxisFace* pick = nullptr;
      for (const AxisFace& f : faces)
        if (f.sign == sign && std::abs(f.at - cur) <= opt.exact_face_range * h && f.area >= opt.exact_face_min_area * profile_area &&
            (!pick || f.area > pick->area))
          pick = &f;
      if (!pick || std::abs(pick->at - cur) < 1e-9 || !(min_thickness(uses, pick->at) > opt.exact_min_thickness)) continue;
      set_plane(uses, pick->at);
      if (!guard_ok()) {
        set_plane(uses, cur);
        continue;
      }
      rep.changes.push_back(plane_name(uses) + " " + format_sig(cur) + " -> " + format_sig(pick->at) + " (exact face)");
      ++rep.exact_faces;
    }
  }
  // Exact faces for sketch edges: a straight edge of a placed profile along u or v whose outward side
  // (outer loops are counter-clockwise, holes clockwise: the right-hand side; reversed for a cut) has
  // an exact face within exact_edge_range voxels, facing that way, of at least exact_face_min_area of
  // the edge's length times the extrusion's depth, goes onto the nearest such face. The sketch is
  // refitted (libslvs keeps its constraints) to bring the matched edges onto their faces while every
  // other line stays on its line and every arc and circle where it is; the refit is kept when the
  // matched edges end within a tenth of a cell of their faces and nothing else moved more than that.
  // Where the refit of all of a sketch's matched edges is refused, each loop's are tried on their own.
  if (opt.exact_edges) {
    for (size_t e = 0; e < m.extrusions.size(); ++e) {
      ModelExtrusion& x = m.extrusions[e];
      const auto [au, av] = profile_axes(x.axis);
      const std::vector<AxisFace> fu = recipe_faces(fine, m.orientation, int(au));
      const std::vector<AxisFace> fv = recipe_faces(fine, m.orientation, int(av));
      if (fu.empty() && fv.empty()) continue;
      const int turn = x.op == BoolOp::Cut ? -1 : 1;
      const double depth = x.end - x.start;
      for (size_t si = 0; si < x.sketches.size(); ++si) {
        // The matched edges of the sketch as it is, of loop `only` (all loops: -1).
        auto find_matches = [&](long only) {
          const Profile p0 = x.sketches[si].placed_profile();
          std::vector<SketchEdgeMove> matches;
          for (size_t l = 0; l < p0.loops.size(); ++l)
            for (size_t c = 0; c < p0.loops[l].size(); ++c) {
              if (only >= 0 && size_t(only) != l) break;
              const Curve2& cv = p0.loops[l][c];
              int coord, sign;
              double at;
              if (!axis_edge(cv, h, coord, sign, at)) continue;
              sign *= turn;
              const double len = cv.length();
              const AxisFace* pick = nullptr;
              for (const AxisFace& f : coord == 0 ? fu : fv)
                if (f.sign == sign && std::abs(f.at - at) <= opt.exact_edge_range && f.area >= opt.exact_face_min_area * len * depth &&
                    (!pick || std::abs(f.at - at) < std::abs(pick->at - at)))
                  pick = &f;
              if (pick && std::abs(pick->at - at) > 1e-9) matches.push_back({l, c, coord, at, pick->at});
            }
          return matches;
        };
        int moved_all = 0;
        auto try_moves = [&](const std::vector<SketchEdgeMove>& matches) {
          int moved = 0;
          auto r = move_sketch_edges(x.sketches[si], matches, h, &moved, &rep.evaluations);
          if (!r || !guarded_swap(x.sketches[si], *r)) return false;
          vox.set_profile(int(e), FineModelVoxelizer::extrusion_mask(x, n));
          moved_all += moved;
          return true;
        };
        // All at once; where that refit is refused, each loop's edges on their own, so that a hole
        // whose arcs would have to move with its edges (a slot's, a rounded rectangle's) does not keep
        // the outline's edges off their faces.
        all_or_loop_by_loop(x.sketches[si].profile.loops.size(), find_matches, try_moves);
        if (moved_all == 0) continue;
        rep.exact_edges += moved_all;
        rep.changes.push_back("extrusion " + std::to_string(e) + " sketch " + std::to_string(si) + " (" + x.sketches[si].template_name +
                              "): " + std::to_string(moved_all) + " edges onto exact faces");
      }
    }
  }
  // Arcs and circles onto the input's exact cylinders (FineRefineOptions::exact_arcs).
  if (opt.exact_arcs) {
    for (size_t e = 0; e < m.extrusions.size(); ++e) {
      ModelExtrusion& x = m.extrusions[e];
      std::vector<AxisCylinder> cyls;
      for (const AxisCylinder& c : fine.cylinders[size_t(m.orientation.src[size_t(x.axis)])])
        cyls.push_back(recipe_cylinder(c, m.orientation, x.axis));
      if (cyls.empty()) continue;
      const int turn = x.op == BoolOp::Cut ? -1 : 1;
      const double depth = x.end - x.start;
      auto overlaps = [&](const AxisCylinder& f) { return std::min(f.hi, x.end) - std::max(f.lo, x.start) > 0.25 * std::min(depth, f.hi - f.lo); };
      // The input's face for an arc or circle of a placed profile: the nearest cylinder that bends the
      // same way, overlaps the extrusion and covers the arc; null when none, or when the arc is on it
      // already.
      auto face_of = [&](const Curve2& cv) -> const AxisCylinder* {
        if (cv.kind == CurveKind::Line || !(cv.radius > 0)) return nullptr;
        // Material on the left of the traversal: a counter-clockwise arc bends round it (convex).
        const int sign = (cv.sweep > 0 ? 1 : -1) * turn;
        const double sweep = std::min(std::abs(cv.sweep), 2 * M_PI);
        const AxisCylinder* pick = nullptr;
        double pick_cost = 0;
        for (const AxisCylinder& f : cyls) {
          const double dc = norm(Vec2d{f.a, f.b} - cv.center), dr = std::abs(f.radius - cv.radius);
          if (f.sign != sign || dc > std::max(0.5, opt.exact_arc_centre * cv.radius) || dr > opt.exact_arc_radius * cv.radius ||
              f.turn < opt.exact_arc_turn * sweep || !overlaps(f))
            continue;
          if (!pick || dc + dr < pick_cost) {
            pick = &f;
            pick_cost = dc + dr;
          }
        }
        return pick && pick_cost > 1e-9 ? pick : nullptr;
      };
      // The faces seen along the extrusion, for the polygons' runs of corners and the sharp corners.
      std::vector<PolygonFace> faces;
      for (const AxisCylinder& f : cyls)
        if (overlaps(f)) faces.push_back({Vec2d{f.a, f.b}, f.radius, f.turn, f.sign * turn});
      // Measured cylinders (a grid's, sdf_cylinders.h) are no truer than the fit a sketch has: a
      // fitted arc is moved onto one only where the fine IoU does not fall (by more than this).
      constexpr double kMeasuredLoss = 1e-12;
      // Puts back the sketch a swap replaced by `trial` (which holds it now).
      auto undo = [&](size_t si, ModelSketch& trial) {
        std::swap(x.sketches[si], trial);
        vox.set_profile(int(e), FineModelVoxelizer::extrusion_mask(x, n));
      };
      // A trial outline (a polygon's, or a sketch with corners rounded) is kept when no two loops come
      // to touch, the guard allows it and the fine IoU does not fall by more than `max_loss`
      // (polygon_arc_max_loss: an arc on a face of another feature along the axis). Returns whether it
      // was kept.
      auto keep_within = [&](size_t si, Expected<ModelSketch>& trial, int count, const std::string& what, double max_loss) {
        if (!trial || comes_to_touch(x.sketches[si].placed_profile(), trial->placed_profile()) || !guarded_swap(x.sketches[si], *trial))
          return false;
        const double before = vox.iou();
        vox.set_profile(int(e), FineModelVoxelizer::extrusion_mask(x, n));
        if (vox.iou() < before - max_loss) {
          undo(si, *trial);
          return false;
        }
        rep.changes.push_back("extrusion " + std::to_string(e) + " sketch " + std::to_string(si) + " (" + x.sketches[si].template_name +
                              "): " + std::to_string(count) + " " + what);
        return true;
      };
      auto keep = [&](size_t si, Expected<ModelSketch>& trial, int count, const std::string& what) {
        return keep_within(si, trial, count, what, opt.polygon_arc_max_loss);
      };
      // Sharp corners between two curves that a face rounds get its fillet (corner_fillets.h).
      auto round_corners = [&](size_t si) {
        if (!opt.exact_corner_fillets || faces.empty()) return;
        const std::vector<CornerFillet> fillets = corner_fillets_of(x.sketches[si], faces, opt.exact_arc_tangent);
        if (fillets.empty()) return;
        int made = 0;
        auto r = fillet_corners(x.sketches[si], fillets, opt.equal_fillet_tolerance, &made);
        if (keep(si, r, made, "sharp corners rounded onto exact cylinders")) rep.corner_fillets += made;
      };
      for (size_t si = 0; si < x.sketches.size(); ++si) {
        if (x.sketches[si].sketch.family == polygon_family()) {
          // A polygon's outline (its holes stay).
          // Runs of its corners that trace a face where the tracing found no arc become arcs of the
          // face's circle (polygon_sketch.h polygon_arcs_onto_faces).
          if (opt.exact_polygon_arcs && !faces.empty()) {
            int made = 0;
            PolygonSketchOptions po;
            auto r = polygon_arcs_onto_faces(x.sketches[si], faces, opt.exact_arc_tangent, po, &made);
            bool kept = keep(si, r, made, "runs of corners made arcs of exact cylinders");
            // InvalidValue: no run on any face, or an outline the step does not take; fewer faces then
            // give nothing either (what costs is an outline rebuilt and refused).
            const bool none = !r && r.error().kind == ErrorKind::InvalidValue;
            // A chamfer that is not a round corner can spoil the runs that are: then the runs alone.
            if (!kept && !none) {
              po.chamfer_arcs = false;
              r = polygon_arcs_onto_faces(x.sketches[si], faces, opt.exact_arc_tangent, po, &made);
              kept = keep(si, r, made, "runs of corners made arcs of exact cylinders");
            }
            if (kept) rep.exact_arcs += made;
            // One arc whose outline does not solve, or that is another feature's, keeps the others
            // off too: then face by face, each on the outline the ones before left.
            if (!kept && !none && faces.size() > 1) {
              po.chamfer_arcs = true;
              for (const PolygonFace& f : faces) {
                auto one = polygon_arcs_onto_faces(x.sketches[si], {f}, opt.exact_arc_tangent, po, &made);
                if (keep(si, one, made, "runs of corners made arcs of exact cylinders")) rep.exact_arcs += made;
              }
            }
          }
          // Its arcs go onto the faces that are the fillets of the edges beside them
          // (polygon_sketch.h move_polygon_arcs).
          const Profile p0 = x.sketches[si].placed_profile();
          std::vector<PolygonArcMove> matches;
          for (size_t c = 0; !p0.loops.empty() && c < p0.loops[0].size(); ++c)
            if (const AxisCylinder* f = face_of(p0.loops[0][c])) matches.push_back({c, Vec2d{f->a, f->b}, f->radius});
          if (!matches.empty()) {
            int moved = 0;
            auto r = move_polygon_arcs(x.sketches[si], matches, opt.exact_arc_tangent, &moved);
            if (keep_within(si, r, moved, "outline arcs onto exact cylinders", fine.cylinders_measured ? kMeasuredLoss : opt.polygon_arc_max_loss))
              rep.exact_arcs += moved;
          }
          round_corners(si);
          continue;
        }
        auto find_matches = [&](long only) {
          const Profile p0 = x.sketches[si].placed_profile();
          std::vector<SketchArcMove> matches;
          for (size_t l = 0; l < p0.loops.size(); ++l) {
            if (only >= 0 && size_t(only) != l) continue;
            for (size_t c = 0; c < p0.loops[l].size(); ++c)
              if (const AxisCylinder* f = face_of(p0.loops[l][c])) matches.push_back({l, c, Vec2d{f->a, f->b}, f->radius});
          }
          return matches;
        };
        int moved_all = 0;
        auto try_moves = [&](const std::vector<SketchArcMove>& matches) {
          int moved = 0;
          auto r = move_sketch_arcs(x.sketches[si], matches, h, &moved, &rep.evaluations);
          // A loop moved onto a cylinder that is another feature's can come to touch the loop beside
          // it, which the face would not survive: such a move is refused.
          if (!r || comes_to_touch(x.sketches[si].placed_profile(), r->placed_profile())) return false;
          const double before = vox.iou();
          if (!guarded_swap(x.sketches[si], *r)) return false;
          vox.set_profile(int(e), FineModelVoxelizer::extrusion_mask(x, n));
          if (fine.cylinders_measured && vox.iou() < before - kMeasuredLoss) {
            undo(si, *r);
            return false;
          }
          moved_all += moved;
          return true;
        };
        // All at once; where that is refused, each loop's arcs on their own (a hole whose arcs the
        // constraints tie to another's that has no cylinder to go to).
        all_or_loop_by_loop(x.sketches[si].profile.loops.size(), find_matches, try_moves);
        if (moved_all > 0) {
          rep.exact_arcs += moved_all;
          rep.changes.push_back("extrusion " + std::to_string(e) + " sketch " + std::to_string(si) + " (" + x.sketches[si].template_name +
                                "): " + std::to_string(moved_all) + " arcs onto exact cylinders");
        }
        round_corners(si);
      }
    }
  }
  // Circles onto the fine input's round through holes (FineRefineOptions::hole_radius_share).
  if (opt.sketches && opt.hole_radius_share > 0) {
    const std::vector<ThroughHole> holes = round_through_holes(vox.input());
    for (size_t e = 0; e < m.extrusions.size() && !holes.empty(); ++e) {
      ModelExtrusion& x = m.extrusions[e];
      if (x.sketches.empty()) continue;
      const FineModelVoxelizer::ColumnGains gains = vox.column_gains(int(e));
      int changed = 0;
      for (size_t si = 0; si < x.sketches.size(); ++si) {
        SketchObjective objective(gains, other_sketches_mask(x, si, n), n);
        const int c = circles_onto_holes(x.sketches[si], x.axis, holes, objective, opt, guarded_swap);
        if (c > 0)
          rep.changes.push_back("extrusion " + std::to_string(e) + " sketch " + std::to_string(si) + " (" + x.sketches[si].template_name +
                                "): " + std::to_string(c) + " circle(s) given the radius of the through hole they stand on");
        changed += c;
      }
      rep.hole_radii += changed;
      if (changed > 0) {
        vox.set_profile(int(e), FineModelVoxelizer::extrusion_mask(x, n));
        best = vox.iou();
      }
    }
  }
  rep.iou_after = vox.iou();
  if (canonical_sdf) rep.iou64_after = iou64();
  rep.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace prismcad
