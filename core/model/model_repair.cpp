// Loop repair and cross-loop consistency of a ParametricModel. See model_repair.h.

#include "core/model/model_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/common/format.h"
#include "core/common/linear_solve.h"
#include "core/sketch/intersect.h"
#include "core/sketch/solver.h"

namespace prismcad {

std::string RepairReport::describe() const {
  if (actions.empty() && clean) return "no change";
  std::string s;
  for (const RepairAction& a : actions) s += a.what + "\n";
  if (!clean) s += "remaining: " + remaining + "\n";
  return s;
}

namespace {

Box2d loop_bounds(const Loop2& l) {
  Box2d b;
  for (const Curve2& c : l) b.add(curve_bounds(c));
  return b;
}

Loop2 transform_loop(const Loop2& l, Vec2d offset, double scale) {
  Loop2 out;
  for (const Curve2& c : l) out.push_back(transform_curve(c, offset, scale));
  return out;
}

bool inside_outer(const Loop2& outer, const Loop2& hole) {
  Profile p;
  p.loops.push_back(outer);
  return point_in_profile(p, hole.front().at(0.5));
}

void absorb(RepairReport& into, const RepairReport& r) {
  into.actions.insert(into.actions.end(), r.actions.begin(), r.actions.end());
  into.tries += r.tries;
  if (!r.clean) {
    into.clean = false;
    into.remaining += (into.remaining.empty() ? "" : "; ") + r.remaining;
  }
}


// --- Repairs expressed in the constrained sketch -------------------------------------------------
//
// The solid is built from ModelSketch::profile, the FreeCAD script and the editors work from
// ModelSketch::sketch. A repair that changes one loop of the profile is first tried in the sketch: the
// length values that move that loop alone (its driving dimensions and fixed lengths, found by nudging
// each and solving) are solved for, Gauss-Newton on the loop's points, so that the solved loop is the
// repaired one; the profile is then the sketch's own. When that fails (the loop shares a value with
// another loop, or its shape cannot follow) the profile alone changes, and the action says so.

// A length value of a sketch: a driving dimension (dim >= 0) or a fixed-value constraint (cons >= 0).
struct LengthValue {
  int dim = -1, cons = -1;
  std::string name;
  double get(const Sketch& k) const { return dim >= 0 ? k.dimensions[size_t(dim)].value : k.constraints[size_t(cons)].value; }
  void set(Sketch& k, double v) const {
    if (dim >= 0) k.dimensions[size_t(dim)].value = v;
    else k.constraints[size_t(cons)].value = v;
  }
};

bool fixed_length_kind(ConstraintKind k) {
  return k == ConstraintKind::Distance || k == ConstraintKind::Diameter || k == ConstraintKind::Radius;
}

std::vector<Vec2d> samples(const Loop2& l) {
  std::vector<Vec2d> out;
  for (const Curve2& c : l) {
    out.push_back(c.start());
    for (double t : {0.25, 0.5, 0.75}) out.push_back(c.at(t));
  }
  return out;
}

// Solves `k` (warm, from its current geometry) and evaluates its loops; false when either fails.
bool solve_loops(SketchSolver& solver, Sketch& k, Profile& out) {
  const SolveReport r = solver.solve(k);
  if (!r.solved()) return false;
  Expected<Profile> p = sketch_profile(k);
  if (!p) return false;
  out = std::move(*p);
  return true;
}

}  // namespace

namespace {

// express_loop_in_sketch for a set of loops `ls` (distinct, each < the loop count), changed together
// to `targets`: the values that move some of them and no other loop are solved for.
Expected<std::string> express_loops(ModelSketch& s, const std::vector<size_t>& ls, const std::vector<Loop2>& targets,
                                    double scale_guess) {
  auto no = [&](const std::string& why) { return Error(ErrorKind::Geometry, why); };
  auto in_set = [&](size_t o) { return std::find(ls.begin(), ls.end(), o) != ls.end(); };
  for (size_t l : ls)
    if (l >= s.profile.loops.size()) return no("no such loop");
  if (s.sketch.loops.size() != s.profile.loops.size()) return no("the sketch does not describe the profile's other loops");
  {
    const std::vector<int> src = profile_loop_sources(s);
    for (size_t o = 0; o < src.size(); ++o)
      if (!in_set(o) && src[o] != int(o)) return no("the sketch does not describe the profile's other loops");
  }
  Sketch k = s.sketch;
  SolveOptions so;
  so.find_failed = false;
  Expected<SketchSolver> solver = SketchSolver::create(k, so);
  if (!solver) return no(solver.error().message);
  Profile base;
  if (!solve_loops(*solver, k, base) || base.loops.size() != s.profile.loops.size()) return no("the sketch does not solve");
  const Vec2d bsize = profile_bounds(base).size();
  const double size = std::max({bsize.x, bsize.y, 1e-9});
  const double tol = 1e-9 * size;
  auto others_still = [&](const Profile& p) {
    for (size_t o = 0; o < p.loops.size(); ++o)
      if (!in_set(o) && !(loop_point_distance(p.loops[o], base.loops[o]) <= tol)) return false;
    return true;
  };
  auto moves_set = [&](const Profile& p) {
    for (size_t l : ls)
      if (loop_point_distance(p.loops[l], base.loops[l]) > 1e-6 * size) return true;
    return false;
  };
  // The length values that move loops of the set and no other loop.
  std::vector<LengthValue> params;
  std::vector<LengthValue> all;
  for (size_t d = 0; d < k.dimensions.size(); ++d)
    if (k.dimensions[d].unit == DimensionUnit::Length) all.push_back({int(d), -1, k.dimensions[d].name});
  for (size_t c = 0; c < k.constraints.size(); ++c)
    if (k.constraints[c].dimension.empty() && fixed_length_kind(k.constraints[c].kind))
      all.push_back({-1, int(c), "constraint " + std::to_string(c)});
  for (const LengthValue& v : all) {
    const double v0 = v.get(k);
    if (!(v0 > 0)) continue;
    Sketch t = k;
    v.set(t, v0 * (1.0 + 1e-3));
    Profile p;
    if (!solve_loops(*solver, t, p) || p.loops.size() != base.loops.size()) continue;
    if (moves_set(p) && others_still(p)) params.push_back(v);
  }
  if (params.empty()) return no(ls.size() == 1 ? "no dimension of the sketch moves that loop alone"
                                                : "no dimension of the sketch moves those loops alone");
  std::vector<Vec2d> want;
  for (const Loop2& t : targets)
    for (Vec2d p : samples(t)) want.push_back(p);
  const size_t n = params.size(), m = 2 * want.size();
  std::vector<double> x(n);
  for (size_t j = 0; j < n; ++j) x[j] = params[j].get(k) * scale_guess;
  auto residual = [&](const std::vector<double>& xs, Sketch& t, std::vector<double>& r) {
    t = k;
    for (size_t j = 0; j < n; ++j) {
      if (!(xs[j] > 0)) return false;
      params[j].set(t, xs[j]);
    }
    Profile p;
    if (!solve_loops(*solver, t, p) || p.loops.size() != base.loops.size()) return false;
    std::vector<Vec2d> got;
    for (size_t i = 0; i < ls.size(); ++i) {
      if (p.loops[ls[i]].size() != targets[i].size()) return false;
      for (Vec2d q : samples(p.loops[ls[i]])) got.push_back(q);
    }
    r.resize(m);
    for (size_t i = 0; i < want.size(); ++i) {
      r[2 * i] = got[i].x - want[i].x;
      r[2 * i + 1] = got[i].y - want[i].y;
    }
    return true;
  };
  auto worst = [](const std::vector<double>& r) {
    double w = 0;
    for (double v : r) w = std::max(w, std::fabs(v));
    return w;
  };
  Sketch cur;
  std::vector<double> r;
  if (!residual(x, cur, r)) return no("the sketch does not solve with its dimensions scaled");
  for (int it = 0; it < 12 && worst(r) > tol; ++it) {
    std::vector<double> jac(m * n);
    for (size_t j = 0; j < n; ++j) {
      std::vector<double> xh = x, rh;
      const double h = 1e-6 * std::max(std::fabs(x[j]), 1e-3 * size);
      xh[j] += h;
      Sketch t;
      if (!residual(xh, t, rh)) return no("the sketch does not solve near the repaired loop");
      for (size_t i = 0; i < m; ++i) jac[i * n + j] = (rh[i] - r[i]) / h;
    }
    std::vector<double> a(n * n, 0.0), b(n, 0.0), dx;
    for (size_t i = 0; i < m; ++i)
      for (size_t j = 0; j < n; ++j) {
        b[j] -= jac[i * n + j] * r[i];
        for (size_t q = 0; q < n; ++q) a[j * n + q] += jac[i * n + j] * jac[i * n + q];
      }
    for (size_t j = 0; j < n; ++j) a[j * n + j] += 1e-12 * (a[j * n + j] + 1e-30);
    if (!solve_linear(a, b, dx)) return no("the loop's dimensions are not independent");
    std::vector<double> xn = x;
    for (size_t j = 0; j < n; ++j) xn[j] += dx[j];
    Sketch t;
    std::vector<double> rn;
    if (!residual(xn, t, rn) || !(worst(rn) < worst(r))) return no("the solved loop does not reach the repaired one");
    x = xn;
    r = rn;
    cur = std::move(t);
  }
  if (worst(r) > tol) return no("the solved loop does not reach the repaired one");
  Expected<Profile> fin = sketch_profile(cur);
  if (!fin || !others_still(*fin)) return no("the solved sketch moves another loop");
  for (size_t i = 0; i < ls.size(); ++i)
    if (!(loop_point_distance(fin->loops[ls[i]], targets[i]) <= 1e-7 * size)) return no("the solved loop does not reach the repaired one");
  std::string how;
  for (size_t j = 0; j < n; ++j) {
    const double v0 = params[j].get(k), v1 = params[j].get(cur);
    if (params[j].dim >= 0) {
      Dimension& d = cur.dimensions[size_t(params[j].dim)];
      d.min = std::min(d.min, v1);
      d.max = std::max(d.max, v1);
    }
    if (std::fabs(v1 - v0) > 1e-7 * size) how += (how.empty() ? "" : ", ") + params[j].name + " " + format_sig(v0) + " -> " + format_sig(v1);
  }
  s.sketch = std::move(cur);
  for (auto& [name, value] : s.parameters) {
    const DimensionId d = s.sketch.find_dimension(name);
    if (d.valid()) value = s.sketch.dimensions[size_t(d.v)].value;
  }
  s.profile = std::move(*fin);
  return how.empty() ? std::string("no dimension changed") : how;
}

}  // namespace

Expected<std::string> express_loop_in_sketch(ModelSketch& s, size_t l, const Loop2& target, double scale_guess) {
  return express_loops(s, {l}, {target}, scale_guess);
}

bool drop_loop(ModelSketch& s, size_t l) {
  if (l == 0 || l >= s.profile.loops.size()) return false;
  const bool in_sync = sketch_describes_profile(s);
  s.profile.loops.erase(s.profile.loops.begin() + long(l));
  if (!in_sync) return false;
  // The loop's curves stay in the sketch as construction geometry: the constraints that hold them keep
  // their meaning, and neither the solid nor the script gets the hole.
  for (const EntityRef& c : s.sketch.loops[l].curves) {
    if (c.kind == EntityKind::Line) s.sketch.lines[size_t(c.index)].construction = true;
    if (c.kind == EntityKind::Arc) s.sketch.arcs[size_t(c.index)].construction = true;
    if (c.kind == EntityKind::Circle) s.sketch.circles[size_t(c.index)].construction = true;
  }
  s.sketch.loops.erase(s.sketch.loops.begin() + long(l));
  return true;
}

namespace {
// The end of a shrink's action text when the sketch does not carry it.
std::string not_expressible(const std::string& why) {
  return "; not expressible by the template's constraints (" + why + "): the FreeCAD script carries the shrunk loop as built)";
}

// How a dropped loop reaches the sketch (", ..." to append to an action's text).
std::string dropped_note(bool in_sketch) {
  return in_sketch ? "; its curves are construction geometry in the sketch"
                   : "; the sketch does not describe the profile, the FreeCAD script carries the profile's loops";
}

}  // namespace

double loop_point_distance(const Loop2& a, const Loop2& b) {
  if (a.size() != b.size()) return INFINITY;
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].kind != b[i].kind) return INFINITY;
    d = std::max(d, norm(a[i].start() - b[i].start()));
    for (double t : {0.25, 0.5, 0.75}) d = std::max(d, norm(a[i].at(t) - b[i].at(t)));
  }
  return d;
}

std::vector<int> profile_loop_sources(const ModelSketch& s, double rel_tol) {
  std::vector<int> src(s.profile.loops.size(), -1);
  Expected<Profile> sk = sketch_profile(s.sketch);
  if (!sk) return src;
  const Vec2d size = profile_bounds(s.profile).size();
  const double tol = rel_tol * std::max({size.x, size.y, 1e-9});
  std::vector<bool> used(sk->loops.size(), false);
  for (size_t i = 0; i < s.profile.loops.size(); ++i) {
    // The same index first (the usual case), then any unused loop.
    if (i < sk->loops.size() && loop_point_distance(s.profile.loops[i], sk->loops[i]) <= tol) {
      src[i] = int(i);
      used[i] = true;
      continue;
    }
    for (size_t j = 0; j < sk->loops.size(); ++j)
      if (!used[j] && loop_point_distance(s.profile.loops[i], sk->loops[j]) <= tol) {
        src[i] = int(j);
        used[j] = true;
        break;
      }
  }
  return src;
}

bool sketch_describes_profile(const ModelSketch& s, double rel_tol) {
  if (s.sketch.loops.size() != s.profile.loops.size()) return false;
  const std::vector<int> src = profile_loop_sources(s, rel_tol);
  for (size_t i = 0; i < src.size(); ++i)
    if (src[i] != int(i)) return false;
  return true;
}

// curve_intersections with a positive tolerance is used directly: loops_touch() goes through
// curve_distance(), whose exact (tolerance 0) crossing test can miss a crossing by rounding (a circle
// crossing a segment at an irrational point) and then reports a positive distance.
bool loops_near(const Loop2& a, const Loop2& b, double tol) {
  for (const Curve2& ca : a)
    for (const Curve2& cb : b)
      if (!curve_intersections(ca, cb, tol).empty()) return true;
  return false;
}

std::string profile_contact(const Profile& p, double tol) {
  for (size_t i = 0; i < p.loops.size(); ++i)
    if (loop_self_intersects(p.loops[i], tol)) return "loop " + std::to_string(i) + " crosses or touches itself";
  for (size_t i = 0; i < p.loops.size(); ++i)
    for (size_t j = i + 1; j < p.loops.size(); ++j)
      if (loops_near(p.loops[i], p.loops[j], tol))
        return "loops " + std::to_string(i) + " and " + std::to_string(j) + " touch or cross";
  for (size_t j = 1; j < p.loops.size(); ++j)
    if (!p.loops[j].empty() && !inside_outer(p.loops[0], p.loops[j]))
      return "hole loop " + std::to_string(j) + " lies outside the outer loop";
  return {};
}

bool comes_to_touch(const Profile& before, const Profile& after, double tol) {
  return profile_contact(before, tol).empty() && !profile_contact(after, tol).empty();
}

RepairReport repair_sketch_loops(ModelSketch& s, const std::string& where, const LoopRepairOptions& opt) {
  RepairReport rep;
  std::vector<Loop2>& loops = s.profile.loops;
  const double area_scale = s.scale * s.scale;  // sketch units² -> voxel²
  const double tol = opt.clearance / s.scale;   // sketch units
  if (loops.empty() || std::fabs(loop_signed_area(loops[0])) * area_scale < opt.min_loop_area) {
    rep.clean = false;
    rep.remaining = where + ": the outer loop is missing or degenerate";
    return rep;
  }
  // Degenerate holes.
  for (size_t l = loops.size(); l-- > 1;) {
    const double a = std::fabs(loop_signed_area(loops[l])) * area_scale;
    if (a < opt.min_loop_area) {
      const bool in_sketch = drop_loop(s, l);
      rep.actions.push_back({where + " loop " + std::to_string(l) + ": degenerate hole dropped (area " + format_sig(a) +
                                 " voxel²" + dropped_note(in_sketch) + ")",
                             std::sqrt(a)});
    }
  }
  // Holes outside the outer loop, then touching holes.
  struct Pending {
    size_t loop, action;
    std::string head, why;
  };
  std::vector<Pending> pending;  // shrinks the sketch did not take one by one
  for (size_t l = 1; l < loops.size();) {
    if (!loops_near(loops[0], loops[l], tol) && !inside_outer(loops[0], loops[l])) {
      const bool in_sketch = drop_loop(s, l);
      rep.actions.push_back({where + " loop " + std::to_string(l) + ": hole outside the outer loop dropped" +
                                 " (" + dropped_note(in_sketch).substr(2) + ")",
                             0.0});
      continue;
    }
    auto touching = [&](const Loop2& h) -> int {
      for (size_t o = 0; o < loops.size(); ++o)
        if (o != l && loops_near(loops[o], h, tol)) return int(o);
      return -1;
    };
    int other = touching(loops[l]);
    if (other < 0) {
      ++l;
      continue;
    }
    const Box2d b = loop_bounds(loops[l]);
    const Vec2d c = b.center();
    const double half = 0.5 * std::max(b.size().x, b.size().y) * s.scale;  // voxel units
    double f = 1.0;
    Loop2 shrunk = loops[l];
    int t = 0;
    while (other >= 0 && t < opt.max_tries) {
      ++t;
      f *= 1.0 - opt.shrink_step;
      shrunk = transform_loop(loops[l], c * (1.0 - f), f);
      other = touching(shrunk);
    }
    rep.tries += t;
    if (other < 0) {
      // In the sketch when its dimensions can carry it (the solved loop then is the profile's); else
      // the profile alone for now, and the holes shrunk so are tried together at the end (one
      // dimension may drive several of them).
      Expected<std::string> how = express_loop_in_sketch(s, l, shrunk, f);
      const std::string head = where + " loop " + std::to_string(l) + ": touching hole shrunk to " + format_sig(f) +
                               " of its size about its centre (" + std::to_string(t) + " tries";
      if (how) {
        rep.actions.push_back({head + "; in the sketch: " + *how + ")", half * (1.0 - f)});
      } else {
        loops[l] = shrunk;
        pending.push_back({l, rep.actions.size(), head, how.error().message});
        rep.actions.push_back({head + not_expressible(how.error().message), half * (1.0 - f)});
      }
      ++l;
    } else if (opt.drop_uncleared_holes) {
      const bool in_sketch = drop_loop(s, l);
      rep.actions.push_back({where + " loop " + std::to_string(l) + ": hole still touching loop " +
                                 std::to_string(other) + " after " + std::to_string(t) + " tries, dropped" +
                                 " (" + dropped_note(in_sketch).substr(2) + ")",
                             half});
    } else {
      rep.clean = false;
      rep.remaining = where + " loop " + std::to_string(l) + " still touches loop " + std::to_string(other);
      ++l;
    }
  }
  if (pending.size() > 1) {
    std::vector<size_t> ls;
    std::vector<Loop2> targets;
    for (const Pending& p : pending) {
      ls.push_back(p.loop);
      targets.push_back(loops[p.loop]);
    }
    Expected<std::string> how = express_loops(s, ls, targets, 1.0);
    if (how) {
      std::string together;
      for (const Pending& p : pending) together += (together.empty() ? "" : ", ") + std::to_string(p.loop);
      for (const Pending& p : pending)
        rep.actions[p.action].what = p.head + "; in the sketch, with loops " + together + ": " + *how + ")";
    }
  }
  return rep;
}

RepairReport repair_model_loops(ParametricModel& m, const LoopRepairOptions& opt) {
  RepairReport rep;
  for (size_t i = 0; i < m.extrusions.size(); ++i)
    for (size_t k = 0; k < m.extrusions[i].sketches.size(); ++k)
      absorb(rep, repair_sketch_loops(m.extrusions[i].sketches[k],
                                      "extrusions[" + std::to_string(i) + "].sketches[" + std::to_string(k) + "]", opt));
  return rep;
}

RepairReport snap_planes(ParametricModel& m, const SnapOptions& opt) {
  RepairReport rep;
  if (m.recipe < 0 || m.recipe >= recipe_count() || m.extrusions.size() != size_t(recipe_at(m.recipe).num_extrusions()))
    return rep;
  const Recipe& r = recipe_at(m.recipe);
  auto plane = [&](size_t i, int side) -> double& { return side == 0 ? m.extrusions[i].start : m.extrusions[i].end; };
  auto name = [](size_t i, int side) { return std::string(side == 0 ? "S" : "E") + std::to_string(i); };
  auto try_set = [&](size_t i, int side, double v, const std::string& why) {
    double& w = plane(i, side);
    if (w == v) return;
    const double other = side == 0 ? m.extrusions[i].end : m.extrusions[i].start;
    if (side == 0 ? !(v < other) : !(other < v)) {
      rep.actions.push_back({"plane " + name(i, side) + ": snap to " + format_sig(v) + " (" + why + ") skipped, it would empty extrusion " +
                                 std::to_string(i),
                             0.0});
      return;
    }
    rep.actions.push_back({"plane " + name(i, side) + ": " + format_sig(w) + " -> " + format_sig(v) + " (" + why + ")", std::fabs(v - w)});
    w = v;
  };
  // Recipe-shared planes: the first use wins.
  for (int a = 0; a < r.num_arrays(); ++a) {
    bool have = false;
    double v = 0;
    std::string first;
    for (size_t i = 0; i < r.extrusions.size(); ++i)
      for (int side = 0; side < 2; ++side) {
        const PlaneRef& ref = side == 0 ? r.extrusions[i].start : r.extrusions[i].end;
        if (ref.array != a) continue;
        if (!have) {
          have = true;
          v = plane(i, side);
          first = name(i, side);
        } else {
          try_set(i, side, v, "shared with " + first + " by the recipe");
        }
      }
  }
  // Nearly coincident planes along the same axis.
  for (size_t i = 1; i < m.extrusions.size(); ++i)
    for (int side = 0; side < 2; ++side) {
      const double w = plane(i, side);
      double best = opt.plane_tolerance;
      bool found = false;
      double v = 0;
      std::string from;
      for (size_t j = 0; j < i; ++j) {
        if (m.extrusions[j].axis != m.extrusions[i].axis) continue;
        for (int sj = 0; sj < 2; ++sj) {
          const double d = std::fabs(plane(j, sj) - w);
          if (d > 0 && d <= best) {
            best = d;
            v = plane(j, sj);
            from = name(j, sj);
            found = true;
          }
        }
      }
      if (found) try_set(i, side, v, "within " + format_sig(opt.plane_tolerance) + " of " + from);
    }
  return rep;
}

void MaterialExtent::add_planes(const ModelExtrusion& e) {
  if (e.op != BoolOp::New && e.op != BoolOp::Join) return;
  lo[int(e.axis)] = std::min(lo[int(e.axis)], e.start);
  hi[int(e.axis)] = std::max(hi[int(e.axis)], e.end);
}

void MaterialExtent::add_profile(const ModelExtrusion& e, const Profile& placed) {
  if ((e.op != BoolOp::New && e.op != BoolOp::Join) || placed.loops.empty()) return;
  const auto [au, av] = profile_axes(e.axis);
  const Box2d b = profile_bounds(placed);
  lo[int(au)] = std::min(lo[int(au)], b.lo.x), hi[int(au)] = std::max(hi[int(au)], b.hi.x);
  lo[int(av)] = std::min(lo[int(av)], b.lo.y), hi[int(av)] = std::max(hi[int(av)], b.hi.y);
}

RepairReport snap_planes_to_faces(ParametricModel& m, const SnapOptions& opt) {
  RepairReport rep;
  if (m.recipe < 0 || m.recipe >= recipe_count() || m.extrusions.size() != size_t(recipe_at(m.recipe).num_extrusions()))
    return rep;
  const Recipe& r = recipe_at(m.recipe);
  // The side faces of extrusion j: each straight edge of its placed profile that runs along one profile
  // axis is a face at a constant value of the other (voxel units of the recipe frame); `extent`, the
  // material added so far.
  struct Face {
    Axis axis;
    double w;
    size_t extrusion;
  };
  std::vector<Face> faces;
  MaterialExtent extent;
  auto add_faces = [&](size_t j) {
    const ModelExtrusion& e = m.extrusions[j];
    const auto [au, av] = profile_axes(e.axis);
    extent.add_planes(e);
    for (const ModelSketch& s : e.sketches) {
      const Profile p = s.placed_profile();
      extent.add_profile(e, p);
      for (const Loop2& loop : p.loops)
        for (const Curve2& c : loop) {
          if (c.kind != CurveKind::Line) continue;
          const Vec2d d = c.b - c.a;
          const double len = norm(d);
          if (!(len >= opt.face_min_length)) continue;
          if (std::fabs(d.x) <= 1e-9 * len) faces.push_back({au, c.a.x, j});  // constant u
          if (std::fabs(d.y) <= 1e-9 * len) faces.push_back({av, c.a.y, j});  // constant v
        }
    }
  };
  auto shared = [&](size_t i, int side) {
    const PlaneRef& ref = side == 0 ? r.extrusions[i].start : r.extrusions[i].end;
    for (size_t k = 0; k < r.extrusions.size(); ++k)
      for (int sk = 0; sk < 2; ++sk)
        if ((k != i || sk != side) && (sk == 0 ? r.extrusions[k].start : r.extrusions[k].end).array == ref.array) return true;
    return false;
  };
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    ModelExtrusion& e = m.extrusions[i];
    for (int side = 0; side < 2 && i > 0; ++side) {
      double& w = side == 0 ? e.start : e.end;
      const Face* best = nullptr;
      double bd = opt.plane_tolerance;
      for (const Face& f : faces) {
        const double d = std::fabs(f.w - w);
        if (f.axis == e.axis && d <= bd && (!best || d < bd)) bd = d, best = &f;
      }
      if (!best) continue;
      const std::string name = std::string(side == 0 ? "S" : "E") + std::to_string(i);
      std::string why = "within " + format_sig(opt.plane_tolerance) + " of a side face of extrusion " + std::to_string(best->extrusion);
      // A cut that meets the outermost face of the material goes through it (cut_through beyond).
      double v = best->w;
      const int a = int(e.axis);
      if (e.op == BoolOp::Cut && opt.cut_through > 0 && (side == 0 ? best->w <= extent.lo[a] : best->w >= extent.hi[a])) {
        v += side == 0 ? -opt.cut_through : opt.cut_through;
        why += ", the part's outermost: through it";
      }
      if (v == w) continue;
      if (shared(i, side)) {
        rep.actions.push_back({"plane " + name + ": snap to " + format_sig(v) + " (" + why + ") skipped, the recipe shares it", 0.0});
        continue;
      }
      if (side == 0 ? !(v < e.end) : !(e.start < v)) continue;
      rep.actions.push_back({"plane " + name + ": " + format_sig(w) + " -> " + format_sig(v) + " (" + why + ")", std::fabs(v - w)});
      w = v;
    }
    add_faces(i);
  }
  return rep;
}

RepairReport drop_sliver_cuts(ParametricModel& m, double min_width) {
  RepairReport rep;
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    ModelExtrusion& e = m.extrusions[i];
    if (e.op != BoolOp::Cut) continue;
    for (size_t k = e.sketches.size(); k-- > 0 && e.sketches.size() > 1;) {
      const Profile p = e.sketches[k].placed_profile();
      if (p.loops.empty() || (p.loops[0].size() == 1 && p.loops[0][0].kind == CurveKind::Circle)) continue;
      double perimeter = 0;
      for (const Curve2& c : p.loops[0]) perimeter += c.length();
      const double width = perimeter > 0 ? 2.0 * profile_area(p) / perimeter : 0.0;
      if (width >= min_width) continue;
      rep.actions.push_back({"extrusions[" + std::to_string(i) + "].sketches[" + std::to_string(k) + "] (" + e.sketches[k].template_name +
                                 "): a cut " + format_sig(width) + " voxel wide, under " + format_sig(min_width) + ", dropped",
                             width});
      e.sketches.erase(e.sketches.begin() + long(k));
    }
  }
  return rep;
}

RepairReport snap_concentric_circles(ParametricModel& m, const SnapOptions& opt) {
  RepairReport rep;
  struct Ref {
    Axis axis;
    Vec2d center;  // placed, voxel units
  };
  std::vector<Ref> seen;
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    ModelExtrusion& e = m.extrusions[i];
    for (size_t k = 0; k < e.sketches.size(); ++k) {
      ModelSketch& s = e.sketches[k];
      const std::string where = "extrusions[" + std::to_string(i) + "].sketches[" + std::to_string(k) + "]";
      for (size_t l = 0; l < s.profile.loops.size(); ++l) {
        Loop2& loop = s.profile.loops[l];
        if (loop.size() != 1 || loop[0].kind != CurveKind::Circle) continue;
        const Vec2d c = s.translation + loop[0].center * s.scale;
        const Ref* near = nullptr;
        double best = opt.center_tolerance;
        for (const Ref& r : seen) {
          const double d = norm(r.center - c);
          if (r.axis == e.axis && d > 0 && d <= best) {
            best = d;
            near = &r;
          }
        }
        if (near) {
          const Vec2d shift = near->center - c;  // voxel units
          if (l == 0) {
            s.translation += shift;
            rep.actions.push_back({where + ": outer circle made concentric with an earlier circle (placement moved by " +
                                       format_sig(norm(shift)) + ")",
                                   norm(shift)});
          } else {
            const Loop2 moved{transform_curve(loop[0], shift / s.scale, 1.0)};
            Expected<std::string> how = express_loop_in_sketch(s, l, moved, 1.0);
            std::string note;
            if (how) {
              note = "; in the sketch: " + *how;
            } else {
              note = "; not expressible by the template's constraints (" + how.error().message +
                     "): the FreeCAD script carries the moved circle as built";
              s.profile.loops[l] = moved;
            }
            rep.actions.push_back({where + " loop " + std::to_string(l) +
                                       ": hole circle made concentric with an earlier circle (moved by " + format_sig(norm(shift)) + note + ")",
                                   norm(shift)});
          }
          seen.push_back({e.axis, near->center});
        } else {
          seen.push_back({e.axis, c});
        }
      }
    }
  }
  return rep;
}

namespace {

/// A hole circle of a sketch driven by a dimension of its own.
struct DrivenHole {
  int circle = -1;      ///< index into sketch.circles
  size_t constraint = 0;  ///< its Diameter / Radius constraint
  std::string dimension;
  double diameter = 0;  ///< sketch units
};

std::vector<DrivenHole> driven_holes(const Sketch& sk) {
  std::vector<DrivenHole> out;
  for (size_t l = 1; l < sk.loops.size(); ++l) {
    const auto& curves = sk.loops[l].curves;
    if (curves.size() != 1 || curves[0].kind != EntityKind::Circle) continue;
    for (size_t k = 0; k < sk.constraints.size(); ++k) {
      const Constraint& c = sk.constraints[k];
      if ((c.kind != ConstraintKind::Diameter && c.kind != ConstraintKind::Radius) || c.refs.empty() || c.refs[0] != curves[0] ||
          c.dimension.empty())
        continue;
      int uses = 0;
      for (const Constraint& o : sk.constraints) uses += o.dimension == c.dimension;
      if (uses != 1) break;
      out.push_back({curves[0].index, k, c.dimension, 2.0 * sk.circles[size_t(curves[0].index)].radius});
      break;
    }
  }
  return out;
}

}  // namespace

RepairReport equal_circle_holes(ParametricModel& m, const SnapOptions& opt) {
  RepairReport rep;
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    for (size_t k = 0; k < m.extrusions[i].sketches.size(); ++k) {
      ModelSketch& s = m.extrusions[i].sketches[k];
      if (!sketch_describes_profile(s)) continue;
      const std::vector<DrivenHole> holes = driven_holes(s.sketch);
      if (holes.size() < 2) continue;
      std::vector<bool> used(holes.size(), false);
      for (size_t a = 0; a < holes.size(); ++a) {
        if (used[a]) continue;
        std::vector<size_t> group{a};
        for (size_t b = a + 1; b < holes.size(); ++b)
          if (!used[b] && std::fabs(holes[b].diameter - holes[a].diameter) <= opt.equal_tolerance * std::max(holes[a].diameter, holes[b].diameter))
            group.push_back(b);
        if (group.size() < 2) continue;
        ModelSketch trial = s;
        Sketch& sk = trial.sketch;
        double mean = 0;
        for (size_t g : group) mean += holes[g].diameter / double(group.size());
        const DrivenHole& first = holes[a];
        const bool radius = sk.constraints[first.constraint].kind == ConstraintKind::Radius;
        std::string names;
        for (size_t gi = 1; gi < group.size(); ++gi) {
          const DrivenHole& h = holes[group[gi]];
          Constraint& c = sk.constraints[h.constraint];
          c.kind = ConstraintKind::EqualRadius;
          c.refs = {EntityRef(EntityKind::Circle, first.circle), EntityRef(EntityKind::Circle, h.circle)};
          c.dimension.clear();
          c.value = 0;
          sk.dimensions.erase(std::remove_if(sk.dimensions.begin(), sk.dimensions.end(),
                                             [&](const Dimension& d) { return d.name == h.dimension; }),
                              sk.dimensions.end());
          names += (names.empty() ? "" : ", ") + h.dimension;
        }
        const DimensionId id = sk.find_dimension(first.dimension);
        if (!id.valid()) continue;
        Dimension& d = sk.dimensions[size_t(id.v)];
        d.value = radius ? 0.5 * mean : mean;
        d.min = std::min(d.min, d.value);
        d.max = std::max(d.max, d.value);
        SolveOptions so;
        so.find_failed = false;
        auto solved = solve_sketch(sk, so);
        if (!solved || !(solved->solved() || (solved->status == SolveStatus::Redundant && solved->max_residual <= so.residual_tolerance)))
          continue;
        auto prof = sketch_profile(sk);
        if (!prof) continue;
        trial.profile = std::move(*prof);
        trial.parameters.clear();
        for (const Dimension& dd : sk.dimensions) trial.parameters.emplace_back(dd.name, dd.value);
        double moved = 0;
        for (size_t g : group) moved = std::max(moved, 0.5 * std::fabs(holes[g].diameter - mean) * s.scale);
        s = std::move(trial);
        for (size_t g : group) used[g] = true;
        rep.actions.push_back({"extrusions[" + std::to_string(i) + "].sketches[" + std::to_string(k) + "]: " + std::to_string(group.size()) +
                                   " holes of nearly one size made equal (" + first.dimension + " " + format_sig(mean) + " drives " + names +
                                   "; radii moved by up to " + format_sig(moved) + ")",
                               moved});
      }
    }
  }
  return rep;
}

}  // namespace prismcad
