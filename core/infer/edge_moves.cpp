// Sketch edges onto given lines and arcs onto given circles: see edge_moves.h.
#include "core/infer/edge_moves.h"

#include <algorithm>
#include <cmath>

#include "core/common/format.h"
#include "core/common/linear_solve.h"

#include "core/infer/fit_sketch.h"
#include "core/infer/polygon_sketch.h"
#include "core/model/model_repair.h"
#include "core/sketch/solver.h"

namespace prismcad {

Expected<ModelSketch> move_sketch_edges(const ModelSketch& s, const std::vector<SketchEdgeMove>& moves, double cell, int* moved,
                                        int* evaluations) {
  if (moved) *moved = 0;
  if (moves.empty()) return Error(ErrorKind::InvalidValue, "move_sketch_edges: no edge to move");
  if (s.sketch.family == polygon_family()) {
    std::vector<PolygonEdgeMove> pm;
    for (const SketchEdgeMove& mv : moves)
      if (mv.loop == 0) pm.push_back({mv.curve, mv.coord, mv.target});
    int count = 0;
    auto r = move_polygon_edges(s, pm, &count);
    if (!r) return r.error();
    if (count == 0) return Error(ErrorKind::InvalidValue, "move_sketch_edges: no outline edge of the polygon moves");
    r->fitted_iou = s.fitted_iou;
    if (moved) *moved = count;
    return r;
  }
  const Profile p0 = s.placed_profile();
  std::vector<std::vector<bool>> matched(p0.loops.size());
  for (size_t l = 0; l < p0.loops.size(); ++l) matched[l].assign(p0.loops[l].size(), false);
  for (const SketchEdgeMove& mv : moves) {
    if (mv.loop >= p0.loops.size() || mv.curve >= p0.loops[mv.loop].size() || p0.loops[mv.loop][mv.curve].kind != CurveKind::Line)
      return Error(ErrorKind::InvalidValue, "move_sketch_edges: a move names no straight edge of the profile");
    matched[mv.loop][mv.curve] = true;
  }
  // Squared distances, voxels²: the moved edges to their lines, the rest from where they were.
  struct Cost {
    double edges = 0, rest = 0;  // the largest of each
    double sum = 0;              // all of them, what the refit minimises (smoother than the largest)
    bool ok = false;
  };
  auto cost = [&](const Profile& q) {
    Cost out;
    if (q.loops.size() != p0.loops.size()) return out;
    for (size_t l = 0; l < q.loops.size(); ++l) {
      if (q.loops[l].size() != p0.loops[l].size()) return out;
      for (size_t c = 0; c < q.loops[l].size(); ++c) {
        const Curve2 &a = q.loops[l][c], &b = p0.loops[l][c];
        if (a.kind != b.kind) return out;
        if (matched[l][c]) continue;
        if (a.kind == CurveKind::Line) {
          // A line may slide along itself (its ends follow the moved edges), not move off it.
          const Vec2d d = b.b - b.a;
          const double len = norm(d);
          if (!(len > 0)) continue;
          const Vec2d nrm{-d.y / len, d.x / len};
          const double da = dot(a.a - b.a, nrm), db = dot(a.b - b.a, nrm);
          out.rest = std::max({out.rest, da * da, db * db});
          out.sum += da * da + db * db;
        } else {
          const double dc = dot(a.center - b.center, a.center - b.center), dr = (a.radius - b.radius) * (a.radius - b.radius);
          out.rest = std::max({out.rest, dc, dr});
          out.sum += dc + dr;
        }
      }
    }
    for (const SketchEdgeMove& mv : moves) {
      const Curve2& a = q.loops[mv.loop][mv.curve];
      const double at = mv.coord == 0 ? 0.5 * (a.a.x + a.b.x) : 0.5 * (a.a.y + a.b.y);
      out.edges = std::max(out.edges, (at - mv.target) * (at - mv.target));
      out.sum += (at - mv.target) * (at - mv.target);
    }
    out.ok = true;
    return out;
  };
  const PlacedProfileScore score = [&](const Profile& prof, Vec2d t, double sc) {
    const Cost c = cost(transform_profile(prof, t, sc));
    if (!c.ok) return 0.0;
    return 1.0 / (1.0 + c.sum / (cell * cell));
  };
  // The first simplex spans the largest move asked for, relative to the sketch's smaller side.
  const Vec2d size = profile_bounds(p0).size();
  double reach = 0;
  for (const SketchEdgeMove& mv : moves) reach = std::max(reach, std::abs(mv.at - mv.target));
  FitOptions fo;
  fo.max_evaluations = 250;
  fo.restarts = 1;
  fo.initial_step = std::clamp(reach / std::max(1e-3, std::min(size.x, size.y)), 0.0005, 0.5);
  fo.fit_scale = false;
  fo.xtol_rel = 1e-9;
  fo.ftol_abs = 1e-12;
  fo.stop_iou = 1.0 / (1.0 + 1e-4);  // done once the moves' RMS is a hundredth of a cell
  fo.widen = 1e3;  // the lines say where the edges go: the template's range does not
  auto r = refit_sketch(s, score, fo);
  if (!r) return r.error();
  if (evaluations) *evaluations += r->evaluations;
  const Cost c = cost(r->sketch.placed_profile());
  const double tol = 0.1 * cell;
  if (!c.ok || c.edges > tol * tol || c.rest > tol * tol)
    return Error(ErrorKind::Geometry, "move_sketch_edges: the sketch's constraints do not let the edges onto their lines alone");
  r->sketch.fitted_iou = s.fitted_iou;
  if (moved) *moved = int(moves.size());
  return std::move(r->sketch);
}

namespace {

constexpr size_t kMaxArcDimensions = 64;

}  // namespace

Expected<ModelSketch> move_sketch_arcs(const ModelSketch& s, const std::vector<SketchArcMove>& arcs, double cell, int* moved,
                                       int* evaluations) {
  if (moved) *moved = 0;
  if (arcs.empty()) return Error(ErrorKind::InvalidValue, "move_sketch_arcs: no arc to move");
  if (s.sketch.family == polygon_family())
    return Error(ErrorKind::InvalidValue, "move_sketch_arcs: a polygon's arcs are not moved");
  const Profile p0 = s.placed_profile();
  std::vector<std::vector<bool>> matched(p0.loops.size());
  for (size_t l = 0; l < p0.loops.size(); ++l) matched[l].assign(p0.loops[l].size(), false);
  std::vector<bool> loops(p0.loops.size(), false);
  for (const SketchArcMove& mv : arcs) {
    if (mv.loop >= p0.loops.size() || mv.curve >= p0.loops[mv.loop].size() || p0.loops[mv.loop][mv.curve].kind == CurveKind::Line)
      return Error(ErrorKind::InvalidValue, "move_sketch_arcs: a move names no arc or circle of the profile");
    matched[mv.loop][mv.curve] = true;
    loops[mv.loop] = true;
  }
  const bool every_loop = std::find(loops.begin(), loops.end(), false) == loops.end();
  // One solver, the dimensions' ranges widened (the cylinder says where the arc goes, not the
  // template's range).
  Sketch work = s.sketch;
  for (Dimension& d : work.dimensions)
    if (d.unit == DimensionUnit::Length && d.min > 0) {
      d.min /= 1e3;
      d.max *= 1e3;
    }
  SolveOptions so;
  so.find_failed = false;  // a failed trial is only refused; asking libslvs why costs n solves
  auto solver = SketchSolver::create(work, so);
  if (!solver) return solver.error();
  int solves = 0;
  auto profile_at = [&](const std::vector<double>& values, Vec2d t, Profile& out) {
    for (size_t i = 0; i < values.size(); ++i) work.dimensions[i].value = values[i];
    ++solves;
    if (!solver->solve(work).solved()) return false;
    auto prof = sketch_profile(work);
    if (!prof) return false;
    out = transform_profile(*prof, s.translation + t, s.scale);
    if (out.loops.size() != p0.loops.size()) return false;
    for (size_t l = 0; l < out.loops.size(); ++l) {
      if (out.loops[l].size() != p0.loops[l].size()) return false;
      for (size_t c = 0; c < out.loops[l].size(); ++c)
        if (out.loops[l][c].kind != p0.loops[l][c].kind) return false;
    }
    return true;
  };
  std::vector<double> base;
  for (const Dimension& d : work.dimensions) base.push_back(d.value);
  // Each dimension costs a solve of the whole sketch to test, and a plate whose holes are traced
  // outlines has hundreds: such a sketch is left as it is.
  if (base.size() > kMaxArcDimensions)
    return Error(ErrorKind::InvalidValue, "move_sketch_arcs: the sketch has " + std::to_string(base.size()) + " dimensions, more than " +
                                              std::to_string(kMaxArcDimensions) + " to solve for");
  auto step_of = [](double v) { return 1e-5 * std::max(1.0, std::abs(v)); };
  // The dimensions that shape the loops of the arcs: each raised by a small step moves a curve of one.
  // The translation is varied only when every loop has an arc to move (a hole's own dimensions place it).
  std::vector<size_t> dims;
  for (size_t i = 0; i < base.size(); ++i) {
    if (!(work.dimensions[i].max > work.dimensions[i].min)) continue;
    std::vector<double> v = base;
    v[i] += step_of(v[i]);
    Profile q;
    if (!profile_at(v, {0, 0}, q)) continue;
    bool shapes = false;
    for (size_t l = 0; l < q.loops.size() && !shapes; ++l)
      for (size_t c = 0; c < q.loops[l].size() && loops[l] && !shapes; ++c) {
        const Curve2 &a = q.loops[l][c], &b = p0.loops[l][c];
        shapes = norm(a.start() - b.start()) > 1e-9 || norm(a.end() - b.end()) > 1e-9 || norm(a.center - b.center) > 1e-9 ||
                 std::abs(a.radius - b.radius) > 1e-9;
      }
    if (shapes) dims.push_back(i);
  }
  const size_t k = dims.size() + (every_loop ? 2 : 0);
  if (k == 0) {
    if (evaluations) *evaluations += solves;
    return Error(ErrorKind::InvalidValue, "move_sketch_arcs: no dimension shapes the arcs' loops");
  }
  // Residuals, voxels: the arcs to their circles (centre, radius), and every other curve from where it
  // was (a line off its line; an arc or circle off its place), but for the lines that meet an arc to
  // move, which follow it (a rounded rectangle's sides are tangent to its corners).
  auto residuals = [&](const Profile& q, std::vector<double>& on, std::vector<double>& rest) {
    on.clear();
    rest.clear();
    for (const SketchArcMove& mv : arcs) {
      const Curve2& a = q.loops[mv.loop][mv.curve];
      on.insert(on.end(), {a.center.x - mv.centre.x, a.center.y - mv.centre.y, a.radius - mv.radius});
    }
    for (size_t l = 0; l < q.loops.size(); ++l)
      for (size_t c = 0; c < q.loops[l].size(); ++c) {
        const Curve2 &a = q.loops[l][c], &b = p0.loops[l][c];
        if (matched[l][c]) continue;
        if (a.kind == CurveKind::Line) {
          const size_t n = q.loops[l].size();
          if (matched[l][(c + 1) % n] || matched[l][(c + n - 1) % n]) continue;  // it follows the arc it meets
          const Vec2d d = b.b - b.a;
          const double len = norm(d);
          if (!(len > 0)) continue;
          const Vec2d nrm{-d.y / len, d.x / len};
          rest.insert(rest.end(), {dot(a.a - b.a, nrm), dot(a.b - b.a, nrm)});
        } else {
          rest.insert(rest.end(), {a.center.x - b.center.x, a.center.y - b.center.y, a.radius - b.radius});
        }
      }
  };
  auto worst = [](const std::vector<double>& r) {
    double w = 0;
    for (double v : r) w = std::max(w, std::abs(v));
    return w;
  };
  auto sum_sq = [](const std::vector<double>& a, const std::vector<double>& b) {
    double t = 0;
    for (double v : a) t += v * v;
    for (double v : b) t += v * v;
    return t;
  };
  // Gauss-Newton on the dimensions (and the translation), the Jacobian by forward differences.
  std::vector<double> x(k, 0.0);  // offsets from base (dimensions) and from the translation
  auto values_of = [&](const std::vector<double>& off, Vec2d& t) {
    std::vector<double> v = base;
    for (size_t j = 0; j < dims.size(); ++j) v[dims[j]] += off[j];
    t = every_loop ? Vec2d{off[dims.size()], off[dims.size() + 1]} : Vec2d{0, 0};
    return v;
  };
  auto evaluate = [&](const std::vector<double>& off, std::vector<double>& on, std::vector<double>& rest) {
    Vec2d t;
    const std::vector<double> v = values_of(off, t);
    Profile q;
    if (!profile_at(v, t, q)) return false;
    residuals(q, on, rest);
    return true;
  };
  std::vector<double> on, rest;
  if (!evaluate(x, on, rest)) return Error(ErrorKind::Solver, "move_sketch_arcs: the sketch does not solve as it is");
  double cost = sum_sq(on, rest);
  const double done = 1e-4 * cell;
  for (int it = 0; it < 8 && worst(on) > done; ++it) {
    const size_t m = on.size() + rest.size();
    std::vector<double> r0(on);
    r0.insert(r0.end(), rest.begin(), rest.end());
    std::vector<double> J(m * k, 0.0);
    bool ok = true;
    for (size_t j = 0; j < k && ok; ++j) {
      std::vector<double> xj = x;
      const double hstep = j < dims.size() ? step_of(base[dims[j]] + x[j]) : 1e-5;
      xj[j] += hstep;
      std::vector<double> oj, rj;
      ok = evaluate(xj, oj, rj);
      if (!ok) break;
      oj.insert(oj.end(), rj.begin(), rj.end());
      for (size_t i = 0; i < m; ++i) J[i * k + j] = (oj[i] - r0[i]) / hstep;
    }
    if (!ok) break;
    std::vector<double> A(k * k, 0.0), b(k, 0.0), dx;
    for (size_t i = 0; i < m; ++i)
      for (size_t p = 0; p < k; ++p) {
        const double jp = J[i * k + p];
        if (jp == 0) continue;
        b[p] -= jp * r0[i];
        for (size_t q = 0; q < k; ++q) A[p * k + q] += jp * J[i * k + q];
      }
    for (size_t p = 0; p < k; ++p) A[p * k + p] += 1e-9 * A[p * k + p] + 1e-12;
    if (!solve_linear(A, b, dx)) break;
    bool better = false;
    for (double alpha = 1.0; alpha >= 0.125 && !better; alpha *= 0.5) {
      std::vector<double> xt = x, ot, rt;
      for (size_t p = 0; p < k; ++p) xt[p] += alpha * dx[p];
      if (!evaluate(xt, ot, rt)) continue;
      const double ct = sum_sq(ot, rt);
      if (ct < cost) {
        x = xt;
        on = ot;
        rest = rt;
        cost = ct;
        better = true;
      }
    }
    if (!better) break;
  }
  if (evaluations) *evaluations += solves;
  const double tol = 0.1 * cell;
  if (worst(on) > tol || worst(rest) > tol)
    return Error(ErrorKind::Geometry, "move_sketch_arcs: the sketch's constraints do not let the arcs onto their circles alone");
  // The sketch solved at the result (the last evaluation may have been a rejected trial).
  Vec2d t;
  const std::vector<double> v = values_of(x, t);
  Profile q;
  if (!profile_at(v, t, q)) return Error(ErrorKind::Solver, "move_sketch_arcs: the sketch does not solve at the result");
  auto out = make_model_sketch(work, s.translation + t, s.scale, s.fitted_iou);
  if (!out) return out.error();
  out->template_name = s.template_name;
  if (moved) *moved = int(arcs.size());
  return out;
}

bool axis_edge(const Curve2& cv, double min_len, int& coord, int& sign, double& at) {
  if (cv.kind != CurveKind::Line) return false;
  const Vec2d d = cv.b - cv.a;
  const double len = norm(d);
  if (!(len > min_len)) return false;
  if (std::abs(d.y) <= 1e-9 * len) {
    coord = 1;
    sign = d.x > 0 ? -1 : 1;  // right-hand normal (d.y, -d.x)
  } else if (std::abs(d.x) <= 1e-9 * len) {
    coord = 0;
    sign = d.y > 0 ? 1 : -1;
  } else {
    return false;
  }
  at = coord == 0 ? cv.a.x : cv.a.y;
  return true;
}

std::vector<std::string> extend_cuts_to_faces(ParametricModel& m, double tol, double cell) {
  std::vector<std::string> out;
  struct Face {
    int axis, sign;
    double at;
  };
  std::vector<Face> faces;  // of the body so far
  MaterialExtent extent;    // its extent along each axis
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    ModelExtrusion& x = m.extrusions[i];
    const auto [au, av] = profile_axes(x.axis);
    const int axes[2] = {int(au), int(av)};
    if (x.op == BoolOp::Cut) {
      for (size_t si = 0; si < x.sketches.size(); ++si) {
        const Profile p = x.sketches[si].placed_profile();
        if (p.loops.empty()) continue;
        std::vector<SketchEdgeMove> moves;
        for (size_t c = 0; c < p.loops[0].size(); ++c) {
          int coord, sign;
          double at;
          if (!axis_edge(p.loops[0][c], cell, coord, sign, at)) continue;
          const Face* pick = nullptr;
          for (const Face& f : faces) {
            const double beyond = double(sign) * (f.at - at);
            if (f.axis == axes[coord] && f.sign == sign && beyond >= -1e-9 && beyond <= tol &&
                (!pick || beyond < double(sign) * (pick->at - at)))
              pick = &f;
          }
          if (!pick) continue;
          // The outermost face of the material that way: the cut goes a cell through it, so that the
          // Boolean leaves no skin of rounding error on it (also when the edge lies on it already).
          const bool outermost = sign > 0 ? pick->at >= extent.hi[pick->axis] - 1e-9 : pick->at <= extent.lo[pick->axis] + 1e-9;
          if (!outermost && double(sign) * (pick->at - at) <= 1e-9) continue;
          moves.push_back({0, c, coord, at, pick->at + (outermost ? double(sign) * cell : 0.0)});
        }
        if (moves.empty()) continue;
        int moved = 0;
        auto r = move_sketch_edges(x.sketches[si], moves, cell, &moved);
        if (!r) continue;
        double most = 0;
        for (const SketchEdgeMove& mv : moves) most = std::max(most, std::abs(mv.target - mv.at));
        x.sketches[si] = std::move(*r);
        out.push_back("extrusions[" + std::to_string(i) + "].sketches[" + std::to_string(si) + "] (" + x.sketches[si].template_name +
                      "): " + std::to_string(moved) + " cut edges onto the body's faces (up to " + format_sig(most) + " voxel)");
      }
      continue;
    }
    if (x.op != BoolOp::New && x.op != BoolOp::Join) continue;
    faces.push_back({int(x.axis), -1, x.start});
    faces.push_back({int(x.axis), 1, x.end});
    extent.add_planes(x);
    for (const ModelSketch& s : x.sketches) {
      const Profile p = s.placed_profile();
      extent.add_profile(x, p);
      for (const Loop2& loop : p.loops)
        for (const Curve2& cv : loop) {
          int coord, sign;
          double at;
          if (axis_edge(cv, cell, coord, sign, at)) faces.push_back({axes[coord], sign, at});
        }
    }
  }
  return out;
}

}  // namespace prismcad
