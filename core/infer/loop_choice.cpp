#include "core/infer/loop_choice.h"

#include <algorithm>
#include <cmath>

#include "core/infer/fit_sketch.h"
#include "core/sketch/geometry.h"
#include "core/voxel/distance_transform.h"

namespace prismcad {

Expected<Grid2f> extrusion_field(const Grid3f& recipe_sdf, Axis axis, double start, double end, const LoopChoiceOptions& opt) {
  const int n = recipe_sdf.nx();
  if (recipe_sdf.ny() != n || recipe_sdf.nz() != n || n <= 0)
    return Error(ErrorKind::InvalidValue, "extrusion field: the grid must be cubic");
  if (!(end > start)) return Error(ErrorKind::InvalidValue, "extrusion field: empty span");
  const double trim = std::clamp(opt.trim, 0.0, 0.49) * (end - start);
  const double lo = start + trim, hi = end - trim;
  // Slices whose centre k + 0.5 lies in [lo, hi], within the grid; else the one nearest the middle.
  int k0 = std::max(0, int(std::ceil(lo - 0.5))), k1 = std::min(n - 1, int(std::floor(hi - 0.5)));
  if (k1 < k0) {
    const int mid = std::clamp(int(std::floor(0.5 * (start + end))), 0, n - 1);
    k0 = k1 = mid;
  }
  Grid2f field(n, n, 0.0f);
  const double w = 1.0 / double(k1 - k0 + 1);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      double s = 0;
      for (int k = k0; k <= k1; ++k) {
        // Column (u, v) = (a, b): along z (x, y) = (u, v); along x (y, z) = (u, v); along y (z, x) = (u, v).
        const float v = axis == Axis::Z ? recipe_sdf(a, b, k) : axis == Axis::X ? recipe_sdf(k, a, b) : recipe_sdf(b, k, a);
        s += v;
      }
      field(a, b) = float(s * w);
    }
  return field;
}

Expected<Grid2f> fine_extrusion_field(const FineOccupancy& fine, Axis axis, double start, double end, const LoopChoiceOptions& opt) {
  const int n = fine.n;
  if (n <= 0 || n % 64 != 0 || fine.bits.size() != size_t(n) * size_t(n) * size_t(n / 64))
    return Error(ErrorKind::InvalidValue, "fine extrusion field: no fine input");
  if (!(end > start)) return Error(ErrorKind::InvalidValue, "fine extrusion field: empty span");
  const double h = fine.cell();
  const double trim = std::clamp(opt.trim, 0.0, 0.49) * (end - start);
  const double lo = (start + trim) / h, hi = (end - trim) / h;  // in cells
  int k0 = std::max(0, int(std::ceil(lo - 0.5))), k1 = std::min(n - 1, int(std::floor(hi - 0.5)));
  if (k1 < k0) k0 = k1 = std::clamp(int(std::floor(0.5 * (start + end) / h)), 0, n - 1);
  const int slices = k1 - k0 + 1;
  // Inside cells per column, mask layout (u * n + v).
  std::vector<int> count(size_t(n) * size_t(n), 0);
  const int W = fine.words_per_column();
  if (axis == Axis::Z) {
    for (int u = 0; u < n; ++u)
      for (int v = 0; v < n; ++v) {
        const uint64_t* col = fine.bits.data() + fine.word(u, v, 0);
        int c = 0;
        for (int w = k0 / 64; w <= k1 / 64 && w < W; ++w) {
          uint64_t bits = col[w];
          const int b0 = std::max(k0 - 64 * w, 0), b1 = std::min(k1 - 64 * w, 63);
          const uint64_t hi_mask = b1 >= 63 ? ~uint64_t(0) : ((uint64_t(1) << (b1 + 1)) - 1);
          const uint64_t lo_mask = ~((uint64_t(1) << b0) - 1);
          c += __builtin_popcountll(bits & hi_mask & lo_mask);
        }
        count[size_t(u) * size_t(n) + size_t(v)] = c;
      }
  } else {
    // Along x columns are (y, z); along y, (z, x). Each slice's cells are read a z column at a time.
    for (int k = k0; k <= k1; ++k)
      for (int a = 0; a < n; ++a) {
        const int i = axis == Axis::X ? k : a, j = axis == Axis::X ? a : k;  // cell (i, j, z)
        const uint64_t* col = fine.bits.data() + fine.word(i, j, 0);
        for (int w = 0; w < W; ++w) {
          uint64_t bits = col[w];
          while (bits) {
            const int z = 64 * w + __builtin_ctzll(bits);
            bits &= bits - 1;
            // along x: (u, v) = (y, z) = (a, z); along y: (u, v) = (z, x) = (z, a)
            const size_t c = axis == Axis::X ? size_t(a) * size_t(n) + size_t(z) : size_t(z) * size_t(n) + size_t(a);
            ++count[c];
          }
        }
      }
  }
  Grid2u8 inside(n, n, 0);
  for (size_t c = 0; c < count.size(); ++c) inside.data()[c] = 2 * count[c] > slices ? 1 : 0;
  Grid2f field = signed_distance_from_occupancy(inside);
  for (size_t c = 0; c < field.size(); ++c) field.data()[c] = float(double(field.data()[c]) * h);
  field.set_origin({0, 0});
  field.set_spacing(h);
  return field;
}

double sample_field(const Grid2f& f, Vec2d uv) {
  const int nu = f.nu(), nv = f.nv();
  const double sp = f.spacing() > 0 ? f.spacing() : 1.0;
  const double fx = (uv.x - f.origin().x) / sp, fy = (uv.y - f.origin().y) / sp;
  const double x = std::clamp(fx - 0.5, 0.0, double(nu - 1)), y = std::clamp(fy - 0.5, 0.0, double(nv - 1));
  const int i = std::min(int(x), nu - 2 < 0 ? 0 : nu - 2), j = std::min(int(y), nv - 2 < 0 ? 0 : nv - 2);
  const int i1 = std::min(i + 1, nu - 1), j1 = std::min(j + 1, nv - 1);
  const double tx = x - i, ty = y - j;
  return (1 - tx) * (1 - ty) * f(i, j) + tx * (1 - ty) * f(i1, j) + (1 - tx) * ty * f(i, j1) + tx * ty * f(i1, j1);
}

namespace {

/// RMS over samples every opt.spacing (more widely past opt.max_samples) along `placed`'s curves of
/// residual(point), each clamped at opt.clamp; opt.clamp for a profile of no length.
template <class Residual>
double sampled_rms(const Profile& placed, const LoopChoiceOptions& opt, Residual residual) {
  double length = 0;
  for (const Loop2& l : placed.loops)
    for (const Curve2& c : l) length += c.length();
  if (!(length > 0)) return opt.clamp;
  const double step = std::max(opt.spacing, length / double(std::max(1, opt.max_samples)));
  double sum = 0;
  long count = 0;
  for (const Loop2& l : placed.loops)
    for (const Curve2& c : l) {
      const int m = std::max(1, int(std::ceil(c.length() / step)));
      for (int s = 0; s < m; ++s) {
        const double d = std::min(opt.clamp, residual(c.at((s + 0.5) / m)));
        sum += d * d;
        ++count;
      }
    }
  return count ? std::sqrt(sum / double(count)) : opt.clamp;
}

}  // namespace

double boundary_rms(const Profile& placed, const Grid2f& field, const LoopChoiceOptions& opt) {
  return sampled_rms(placed, opt, [&](Vec2d q) { return std::abs(sample_field(field, q)); });
}

double boundary_gap_rms(const Profile& from, const Profile& to, const LoopChoiceOptions& opt) {
  if (to.loops.empty()) return opt.clamp;
  return sampled_rms(from, opt, [&](Vec2d q) { return profile_distance(to, q); });
}

SketchComplexity sketch_complexity(const ModelSketch& s) {
  SketchComplexity c;
  c.dimensions = int(s.parameters.size());
  for (const Loop2& l : s.profile.loops) c.curves += int(l.size());
  return c;
}

BoundaryScore score_boundary(ModelSketch& sketch, const Grid2f& field, const LoopChoiceOptions& opt) {
  BoundaryScore out;
  out.rms = boundary_rms(sketch.placed_profile(), field, opt);
  if (opt.refit_evaluations > 0) {
    FitOptions fo;
    fo.max_evaluations = opt.refit_evaluations;
    fo.restarts = 1;
    fo.initial_step = opt.refit_step;
    fo.stop_iou = 2.0;  // the score never reaches it: run the budget or the tolerances out
    fo.ftol_abs = 1e-6;
    // Scores as the fit wants them, in [0, 1] (1: on the surface): 1 - RMS / clamp.
    const double clamp = opt.clamp > 0 ? opt.clamp : 1.0;
    const PlacedProfileScore score = [&](const Profile& p, Vec2d t, double s) {
      return 1.0 - boundary_rms(transform_profile(p, t, s), field, opt) / clamp;
    };
    auto r = refit_sketch(sketch, score, fo);
    if (r && (1.0 - r->iou) * clamp < out.rms) {
      const double pixel_iou = sketch.fitted_iou;
      sketch = std::move(r->sketch);
      sketch.fitted_iou = pixel_iou;  // the pixel fit's IoU, as the candidate reports it
      out.rms = (1.0 - r->iou) * clamp;
      out.refitted = true;
    }
  }
  const SketchComplexity c = sketch_complexity(sketch);
  out.cost = out.rms + opt.per_dimension * c.dimensions + opt.per_edge * std::max(0, c.curves - 1);
  return out;
}

int choose_boundary(const std::vector<BoundaryScore>& scores) {
  int best = -1;
  for (size_t i = 0; i < scores.size(); ++i)
    if (best < 0 || scores[i].cost < scores[size_t(best)].cost) best = int(i);
  return best;
}

}  // namespace prismcad
