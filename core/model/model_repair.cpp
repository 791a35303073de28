// Loop repair and cross-loop consistency of a ParametricModel. See model_repair.h.

#include "core/model/model_repair.h"

#include <cmath>
#include <cstdio>

#include "core/sketch/intersect.h"

namespace prismcad {

std::string RepairReport::describe() const {
  if (actions.empty() && clean) return "no change";
  std::string s;
  for (const RepairAction& a : actions) s += a.what + "\n";
  if (!clean) s += "remaining: " + remaining + "\n";
  return s;
}

namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.4g", v);
  return b;
}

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

}  // namespace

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
      rep.actions.push_back({where + " loop " + std::to_string(l) + ": degenerate hole dropped (area " + fmt(a) +
                                 " voxel²)",
                             std::sqrt(a)});
      loops.erase(loops.begin() + long(l));
    }
  }
  // Holes outside the outer loop, then touching holes.
  for (size_t l = 1; l < loops.size();) {
    if (!loops_near(loops[0], loops[l], tol) && !inside_outer(loops[0], loops[l])) {
      rep.actions.push_back({where + " loop " + std::to_string(l) + ": hole outside the outer loop dropped", 0.0});
      loops.erase(loops.begin() + long(l));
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
      rep.actions.push_back({where + " loop " + std::to_string(l) + ": touching hole shrunk to " + fmt(f) +
                                 " of its size about its centre (" + std::to_string(t) +
                                 " tries; not expressible by the template's constraints)",
                             half * (1.0 - f)});
      loops[l] = shrunk;
      ++l;
    } else if (opt.drop_uncleared_holes) {
      rep.actions.push_back({where + " loop " + std::to_string(l) + ": hole still touching loop " +
                                 std::to_string(other) + " after " + std::to_string(t) + " tries, dropped",
                             half});
      loops.erase(loops.begin() + long(l));
    } else {
      rep.clean = false;
      rep.remaining = where + " loop " + std::to_string(l) + " still touches loop " + std::to_string(other);
      ++l;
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
      rep.actions.push_back({"plane " + name(i, side) + ": snap to " + fmt(v) + " (" + why + ") skipped, it would empty extrusion " +
                                 std::to_string(i),
                             0.0});
      return;
    }
    rep.actions.push_back({"plane " + name(i, side) + ": " + fmt(w) + " -> " + fmt(v) + " (" + why + ")", std::fabs(v - w)});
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
      if (found) try_set(i, side, v, "within " + fmt(opt.plane_tolerance) + " of " + from);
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
                                       fmt(norm(shift)) + ")",
                                   norm(shift)});
          } else {
            loop[0] = transform_curve(loop[0], shift / s.scale, 1.0);
            rep.actions.push_back({where + " loop " + std::to_string(l) +
                                       ": hole circle made concentric with an earlier circle (moved by " + fmt(norm(shift)) +
                                       "; not expressible by the template's constraints)",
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

}  // namespace prismcad
