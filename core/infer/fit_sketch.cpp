#include "core/infer/fit_sketch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <optional>

#include "core/sketch/solver.h"

namespace prismcad {

namespace {

struct Variable {
  int dimension = -1;  ///< index into sketch.dimensions
  double base = 0, unit = 1;  ///< value = base + unit * x
  double lo = 0, hi = 0;      ///< bounds of x
};

// IoU of a profile (in target pixel coordinates) against the target mask, by an even-odd scanline
// fill at pixel centres (rasterize_mask's rule with one sample per pixel) that never builds an image:
// per row the inside spans are intersected with the target through per-row prefix sums, and the
// sketch's pixels outside the target image count too (no clipping). Buffers are reused across calls.
class IouRaster {
 public:
  explicit IouRaster(const Grid2u8& target) : nu_(target.nu()), nv_(target.nv()) {
    prefix_.assign(size_t(nv_) * size_t(nu_ + 1), 0);
    for (int j = 0; j < nv_; ++j) {
      int* row = &prefix_[size_t(j) * size_t(nu_ + 1)];
      for (int i = 0; i < nu_; ++i) row[i + 1] = row[i] + (target(i, j) != 0);
      total_ += row[nu_];
    }
  }
  long total() const { return total_; }

  double iou(const std::vector<std::vector<Vec2d>>& loops) {
    double ylo = 1e300, yhi = -1e300;
    for (const auto& l : loops) {
      for (const Vec2d& p : l) {
        ylo = std::min(ylo, p.y);
        yhi = std::max(yhi, p.y);
      }
    }
    if (!(yhi > ylo)) return total_ == 0 ? 1.0 : 0.0;
    // Rows whose centre j + 0.5 lies in (ylo, yhi), limited to a generous window around the target.
    const int j0 = std::max(int(std::ceil(ylo - 0.5)), -4 * nv_);
    const int j1 = std::min(int(std::floor(yhi - 0.5)), 5 * nv_);
    long inside = 0, inter = 0;
    for (int j = j0; j <= j1; ++j) {
      scanline_crossings(loops, j + 0.5, xs_);
      const int* row = (j >= 0 && j < nv_) ? &prefix_[size_t(j) * size_t(nu_ + 1)] : nullptr;
      for (size_t k = 0; k + 1 < xs_.size(); k += 2) {
        // Pixels whose centre i + 0.5 lies in [x0, x1).
        const long i0 = long(std::ceil(xs_[k] - 0.5)), i1 = long(std::ceil(xs_[k + 1] - 0.5));
        if (i1 <= i0) continue;
        inside += i1 - i0;
        if (row) {
          const long a = std::max(0L, std::min(long(nu_), i0)), b = std::max(0L, std::min(long(nu_), i1));
          inter += row[b] - row[a];
        }
      }
    }
    const long uni = inside + total_ - inter;
    return uni == 0 ? 1.0 : double(inter) / double(uni);
  }

 private:
  int nu_ = 0, nv_ = 0;
  long total_ = 0;
  std::vector<int> prefix_;  // per row j: prefix sums over i
  std::vector<double> xs_;
};

struct FitState {
  Sketch sketch;
  SketchSolver* solver = nullptr;
  double residual_tolerance = 1e-7;
  std::vector<Variable> vars;
  const PlacedProfileScore* score = nullptr;
  Vec2d t0{0, 0};
  double s0 = 1.0, extent = 1.0;
  int evaluations = 0, failed = 0, max_evaluations = 0;
  double best_iou = -1.0;
  std::vector<double> best_x;
  Sketch best_sketch;
  Vec2d best_t{0, 0};
  double best_s = 1.0;
  // Cache: dimension values of the sketch's current solution and its profile.
  std::vector<double> values;
  Profile profile;
  bool have_profile = false, solved_once = false;
  // Active variables of the current Nelder-Mead run (indices into x), the rest fixed at `fixed`.
  std::vector<int> active;
  std::vector<double> fixed;

  bool fit_scale = true;

  size_t n() const { return vars.size() + (fit_scale ? 3 : 2); }

  void pose(const std::vector<double>& x, Vec2d* t, double* s) const {
    const size_t k = vars.size();
    *t = t0 + Vec2d{x[k], x[k + 1]} * extent;
    *s = fit_scale ? s0 * std::exp(x[k + 2]) : s0;
  }

  double evaluate(const std::vector<double>& x) {
    ++evaluations;
    bool same = have_profile && values.size() == vars.size();
    values.resize(vars.size());
    for (size_t i = 0; i < vars.size(); ++i) {
      const Dimension& d = sketch.dimensions[size_t(vars[i].dimension)];
      const double v = std::min(d.max, std::max(d.min, vars[i].base + vars[i].unit * x[i]));
      same = same && v == values[i];
      values[i] = v;
    }
    // Pose-only moves reuse the last solved sketch and its profile (no solve).
    if (!same) {
      have_profile = false;
      for (size_t i = 0; i < vars.size(); ++i) sketch.dimensions[size_t(vars[i].dimension)].value = values[i];
      if (!vars.empty() || !solved_once) {
        const SolveReport r = solver->solve(sketch);
        const bool ok = r.solved() || (r.status == SolveStatus::Redundant && r.max_residual <= residual_tolerance);
        if (!ok) {
          ++failed;
          return 0.0;
        }
        solved_once = true;
      }
      Expected<Profile> prof = sketch_profile(sketch);
      if (!prof) {
        ++failed;
        return 0.0;
      }
      profile = std::move(*prof);
      have_profile = true;
    }
    Vec2d t;
    double s;
    pose(x, &t, &s);
    const double iou = (*score)(profile, t, s);
    if (iou > best_iou) {
      best_iou = iou;
      best_x = x;
      best_sketch = sketch;
      best_t = t;
      best_s = s;
    }
    return iou;
  }
};

double objective(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  FitState* st = static_cast<FitState*>(data);
  std::vector<double> full = st->fixed;
  for (size_t i = 0; i < st->active.size(); ++i) full[size_t(st->active[i])] = x[i];
  return st->evaluate(full);
}

// One Nelder-Mead run over the active variables from the best point so far.
void run_nelder_mead(FitState& st, const std::vector<int>& active, const std::vector<double>& lb,
                     const std::vector<double>& ub, double step, int max_evals, const FitOptions& opt) {
  st.active = active;
  st.fixed = st.best_x;
  std::vector<double> x, l, u, steps;
  for (int i : active) {
    x.push_back(st.best_x[size_t(i)]);
    l.push_back(lb[size_t(i)]);
    u.push_back(ub[size_t(i)]);
    steps.push_back(std::min(step, 0.5 * (ub[size_t(i)] - lb[size_t(i)])));
  }
  try {
    nlopt::opt o(nlopt::LN_NELDERMEAD, unsigned(active.size()));
    o.set_lower_bounds(l);
    o.set_upper_bounds(u);
    o.set_max_objective(objective, &st);
    o.set_maxeval(max_evals);
    o.set_xtol_rel(opt.xtol_rel);
    o.set_ftol_abs(opt.ftol_abs);
    o.set_stopval(opt.stop_iou);
    o.set_initial_step(steps);
    double f = 0;
    o.optimize(x, f);
  } catch (const std::exception&) {
    // Round-off or a forced stop ends this run; the best evaluated point is kept either way.
  }
}

// Bounding box of the mask's pixels in the frame's coordinates.
Box2d mask_box(const Grid2u8& m, const RasterFrame& f) {
  Box2d b;
  for (int i = 0; i < m.nu(); ++i) {
    for (int j = 0; j < m.nv(); ++j) {
      if (!m(i, j)) continue;
      b.add(f.to_sketch({double(i), double(j)}));
      b.add(f.to_sketch({double(i + 1), double(j + 1)}));
    }
  }
  return b;
}

}  // namespace

double mask_iou(const Grid2u8& a, const Grid2u8& b) {
  size_t inter = 0, uni = 0;
  const size_t n = std::min(a.size(), b.size());
  const uint8_t* pa = a.data();
  const uint8_t* pb = b.data();
  for (size_t i = 0; i < n; ++i) {
    const bool x = pa[i] != 0, y = pb[i] != 0;
    inter += size_t(x && y);
    uni += size_t(x || y);
  }
  for (size_t i = n; i < a.size(); ++i) uni += size_t(pa[i] != 0);
  for (size_t i = n; i < b.size(); ++i) uni += size_t(pb[i] != 0);
  return uni == 0 ? 1.0 : double(inter) / double(uni);
}

namespace {

// Sets the sketch's starting dimension values and creates its solver; the solved start in st.sketch.
Status start_fit(FitState& st, const Sketch& tmpl, const std::vector<std::pair<std::string, double>>& initial,
                 const std::string& where, std::optional<SketchSolver>& solver) {
  if (tmpl.loops.empty()) return Error{ErrorKind::InvalidValue, where + ": the template has no loops"};
  st.sketch = tmpl;
  for (const auto& [name, value] : initial) {
    const DimensionId id = st.sketch.find_dimension(name);
    if (!id.valid()) return Error{ErrorKind::InvalidValue, where + ": unknown dimension '" + name + "'"};
    Dimension& d = st.sketch.dimensions[size_t(id.v)];
    d.value = std::min(d.max, std::max(d.min, value));
  }
  SolveOptions sopt;
  sopt.find_failed = false;
  Expected<SketchSolver> created = SketchSolver::create(st.sketch, sopt);
  if (!created) return created.error().context(where);
  solver.emplace(std::move(*created));
  st.solver = &*solver;
  st.residual_tolerance = sopt.residual_tolerance;
  const SolveReport first = solver->solve(st.sketch);
  if (!first.solved() && !(first.status == SolveStatus::Redundant && first.max_residual <= sopt.residual_tolerance)) {
    return Error{ErrorKind::Solver, where + ": the starting dimensions do not solve: " + first.describe(st.sketch)};
  }
  return {};
}

// The Nelder-Mead stages from the pose st.t0 / st.s0 (st.extent set), scored by *st.score.
Expected<FitResult> drive_fit(FitState& st, const FitOptions& opt, const std::string& where,
                              std::chrono::steady_clock::time_point t_begin) {
  st.max_evaluations = opt.max_evaluations;
  std::vector<double> x0, lb, ub;
  if (opt.fit_dimensions) {
    for (size_t i = 0; i < st.sketch.dimensions.size(); ++i) {
      const Dimension& d = st.sketch.dimensions[i];
      if (!(d.max > d.min)) continue;
      Variable v;
      v.dimension = int(i);
      if (d.value > 1e-9) {
        v.base = 0;
        v.unit = d.value;
      } else {
        v.base = d.value;
        v.unit = d.max - d.min;
      }
      v.lo = (d.min - v.base) / v.unit;
      v.hi = (d.max - v.base) / v.unit;
      st.vars.push_back(v);
      x0.push_back((d.value - v.base) / v.unit);
      lb.push_back(v.lo);
      ub.push_back(v.hi);
    }
  }
  for (int k = 0; k < 2; ++k) {
    x0.push_back(0.0);
    lb.push_back(-1.0);
    ub.push_back(1.0);
  }
  // The scale is redundant with the dimensions; it is a variable when asked for, or when no
  // dimension is (pose-only fits).
  st.fit_scale = opt.fit_scale || st.vars.empty();
  if (st.fit_scale) {
    x0.push_back(0.0);
    lb.push_back(-std::log(4.0));
    ub.push_back(std::log(4.0));
  }

  const double start_iou = st.evaluate(x0);
  // Stage 1: pose only (no solves: the sketch's solution is reused).
  std::vector<int> all, pose;
  for (size_t i = 0; i < st.n(); ++i) {
    all.push_back(int(i));
    if (i >= st.vars.size()) pose.push_back(int(i));
  }
  if (opt.pose_first_evaluations > 0 && !st.vars.empty() && st.best_iou < opt.stop_iou) {
    run_nelder_mead(st, pose, lb, ub, opt.initial_step,
                    std::min(opt.pose_first_evaluations, opt.max_evaluations - st.evaluations), opt);
  }
  // Stage 2: everything, with restarts from the best point.
  double step = opt.initial_step;
  for (int r = 0; r <= opt.restarts; ++r) {
    const int left = opt.max_evaluations - st.evaluations;
    if (st.best_iou >= opt.stop_iou || left < int(st.n()) + 2) break;
    run_nelder_mead(st, all, lb, ub, step, left, opt);
    step *= opt.restart_step_factor;
  }

  // Leave the best solution in the sketch (its dimension values and solved points).
  Expected<ModelSketch> ms = make_model_sketch(st.best_sketch, st.best_t, st.best_s, st.best_iou);
  if (!ms) return ms.error().context(where);
  FitResult out;
  out.sketch = std::move(*ms);
  out.iou = st.best_iou;
  out.start_iou = start_iou;
  out.evaluations = st.evaluations;
  out.failed_solves = st.failed;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return out;
}

}  // namespace

Expected<FitResult> fit_sketch(const Sketch& tmpl, const std::vector<std::pair<std::string, double>>& initial,
                               const Grid2u8& target, const RasterFrame& target_frame, const FitOptions& opt) {
  const auto t_begin = std::chrono::steady_clock::now();
  const std::string where = "fit of template '" + tmpl.name + "'";
  if (!(target_frame.scale > 0)) return Error{ErrorKind::InvalidValue, where + ": the target frame's scale must be positive"};
  const Box2d tbox = mask_box(target, target_frame);
  if (tbox.empty()) return Error{ErrorKind::InvalidValue, where + ": the target mask is empty"};

  FitState st;
  std::optional<SketchSolver> solver;
  if (Status ok = start_fit(st, tmpl, initial, where, solver); !ok) return ok.error();
  Expected<Profile> prof0 = sketch_profile(st.sketch);
  if (!prof0) return prof0.error().context(where);
  const Box2d sbox = profile_bounds(*prof0);
  const Vec2d ss = sbox.size(), ts = tbox.size();
  if (!(ss.x > 0 && ss.y > 0)) return Error{ErrorKind::Geometry, where + ": the solved start sketch has an empty bounding box"};
  st.s0 = std::sqrt((ts.x * ts.y) / (ss.x * ss.y));
  st.t0 = tbox.center() - sbox.center() * st.s0;
  st.extent = std::max(ts.x, ts.y);
  IouRaster raster(target);
  // Sketch -> target pixels: x_px = (t + s p - frame.offset) / frame.scale.
  const PlacedProfileScore score = [&](const Profile& prof, Vec2d t, double s) {
    const Profile px = transform_profile(prof, (t - target_frame.offset) / target_frame.scale, s / target_frame.scale);
    return raster.iou(flatten_profile(px, opt.chord_tolerance));
  };
  st.score = &score;
  return drive_fit(st, opt, where, t_begin);
}

double rescale_for_room(const Sketch& sketch, const std::vector<std::pair<std::string, double>>& values, double room) {
  double lo = std::numeric_limits<double>::infinity(), hi = lo;  // the least value / min and max / value
  for (const auto& [name, value] : values) {
    const DimensionId id = sketch.find_dimension(name);
    if (!id.valid()) continue;
    const Dimension& d = sketch.dimensions[size_t(id.v)];
    if (d.unit != DimensionUnit::Length || !(value > 0) || !(d.max > d.min)) continue;
    if (d.min > 0) lo = std::min(lo, value / d.min);
    hi = std::min(hi, d.max / value);
  }
  if (!std::isfinite(lo) || !std::isfinite(hi) || std::min(lo, hi) >= room) return 1.0;
  // value / k has lo / k of room below and hi * k above: k = sqrt(lo / hi) makes them equal.
  return std::sqrt(lo / hi);
}

Expected<FitResult> refit_sketch(const ModelSketch& start, const PlacedProfileScore& score, const FitOptions& opt) {
  const auto t_begin = std::chrono::steady_clock::now();
  const std::string where = "refit of sketch '" + start.template_name + "'";
  if (!(start.scale > 0)) return Error{ErrorKind::InvalidValue, where + ": the placement scale must be positive"};
  FitState st;
  std::optional<SketchSolver> solver;
  Sketch tmpl = start.sketch;
  if (opt.widen > 1.0)
    for (const auto& [name, value] : start.parameters) {
      const DimensionId id = tmpl.find_dimension(name);
      if (!id.valid()) continue;
      Dimension& d = tmpl.dimensions[size_t(id.v)];
      if (d.unit != DimensionUnit::Length || !(d.min > 0) || !(value > 0)) continue;
      d.min = std::min(d.min, value / opt.widen);
      d.max = std::max(d.max, value * opt.widen);
    }
  const double k = rescale_for_room(tmpl, start.parameters);
  std::vector<std::pair<std::string, double>> initial = start.parameters;
  if (k != 1.0)
    for (auto& [name, value] : initial) {
      const DimensionId id = tmpl.find_dimension(name);
      if (id.valid() && tmpl.dimensions[size_t(id.v)].unit == DimensionUnit::Length) value /= k;
    }
  if (Status ok = start_fit(st, tmpl, initial, where, solver); !ok) return ok.error();
  Expected<Profile> prof0 = sketch_profile(st.sketch);
  if (!prof0) return prof0.error().context(where);
  const Vec2d size = profile_bounds(*prof0).size() * start.scale * k;
  if (!(size.x > 0 && size.y > 0)) return Error{ErrorKind::Geometry, where + ": the sketch has an empty bounding box"};
  st.s0 = start.scale * k;
  st.t0 = start.translation;
  st.extent = std::max(size.x, size.y);
  st.score = &score;
  // A free-form polygon (polygon_sketch.h) is its outline as traced, with a dimension or two per
  // corner: it keeps its shape and only its placement is refitted (no solve per evaluation).
  FitOptions o = opt;
  if (start.sketch.family == polygon_family()) o.fit_dimensions = false;
  auto r = drive_fit(st, o, where, t_begin);
  if (r) r->sketch.template_name = start.template_name;
  return r;
}

Expected<FitResult> fit_sketch(const Sketch& tmpl, const Grid2u8& target, const RasterFrame& target_frame,
                               const FitOptions& opt) {
  return fit_sketch(tmpl, {}, target, target_frame, opt);
}

}  // namespace prismcad
