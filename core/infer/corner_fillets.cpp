#include "core/infer/corner_fillets.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include "core/sketch/geometry.h"
#include "core/sketch/intersect.h"
#include "core/sketch/solver.h"

namespace prismcad {

namespace {

Vec2d perp(Vec2d d) { return Vec2d{-d.y, d.x}; }

/// A corner of a loop between two curves (straight edges or arcs), in sketch units: `e1` ends at `p`
/// (its other end `q1`), `e2` starts there (its other end `q2`), both as the loop runs.
struct Corner {
  EntityRef e1, e2;
  PointId p, q1, q2;
  Vec2d d1, d2;       ///< unit tangent directions at p, along the loop
  double len1 = 0, len2 = 0;
  bool ccw1 = true, ccw2 = true;  ///< an arc's: the loop runs along it counter-clockwise
  double turn = 0;    ///< radians, > 0
  int side = 1;       ///< +1: the loop turns left here
  bool convex = true; ///< the sketch's region lies inside the turn
  bool lines() const { return e1.kind == EntityKind::Line && e2.kind == EntityKind::Line; }
};

/// The point each curve of loop `li` ends at as the loop runs (curve i's end is shared with curve
/// i + 1), and whether the region lies on the left of the run; nullopt for a circle or a loop whose
/// curves do not chain.
struct LoopRun {
  std::vector<PointId> from, to;
  bool region_left = true;
};

std::optional<LoopRun> loop_run(const Sketch& k, size_t li) {
  const auto& refs = k.loops[li].curves;
  const size_t n = refs.size();
  if (n < 2) return std::nullopt;
  auto ends = [&](const EntityRef& r) -> std::optional<std::pair<PointId, PointId>> {
    if (r.kind == EntityKind::Line) return std::make_pair(k.line(LineId(r.index)).a, k.line(LineId(r.index)).b);
    if (r.kind == EntityKind::Arc) return std::make_pair(k.arc(ArcId(r.index)).start, k.arc(ArcId(r.index)).end);
    return std::nullopt;
  };
  LoopRun run;
  run.from.resize(n);
  run.to.resize(n);
  auto e0 = ends(refs[0]), e1 = ends(refs[1]);
  if (!e0 || !e1) return std::nullopt;
  const bool to_shared = e0->second == e1->first || e0->second == e1->second;
  run.from[0] = to_shared ? e0->first : e0->second;
  run.to[0] = to_shared ? e0->second : e0->first;
  for (size_t i = 1; i < n; ++i) {
    auto e = ends(refs[i]);
    if (!e) return std::nullopt;
    if (e->first == run.to[i - 1]) {
      run.from[i] = e->first;
      run.to[i] = e->second;
    } else if (e->second == run.to[i - 1]) {
      run.from[i] = e->second;
      run.to[i] = e->first;
    } else {
      return std::nullopt;
    }
  }
  if (run.to[n - 1] != run.from[0]) return std::nullopt;
  // The run's signed area: its corners, and each arc's middle point.
  std::vector<Vec2d> pts;
  for (size_t i = 0; i < n; ++i) {
    pts.push_back(k.pos(run.from[i]));
    if (refs[i].kind == EntityKind::Arc) {
      const SketchArc& a = k.arc(ArcId(refs[i].index));
      const Vec2d c = k.pos(a.center), s = k.pos(a.start) - c, t = k.pos(a.end) - c;
      double sweep = std::atan2(cross(s, t), dot(s, t));
      if (sweep <= 0) sweep += 2 * M_PI;
      const double ang = std::atan2(s.y, s.x) + 0.5 * sweep;
      pts.push_back(c + Vec2d{std::cos(ang), std::sin(ang)} * norm(s));
    }
  }
  double area = 0;
  for (size_t i = 0; i < pts.size(); ++i) area += cross(pts[i], pts[(i + 1) % pts.size()]);
  run.region_left = (area > 0) == (li == 0);
  return run;
}

/// The angle (radians, in [0, 2 pi)) from `from` to `to` about `centre`, counter-clockwise or not.
double angle_along(Vec2d centre, Vec2d from, Vec2d to, bool ccw) {
  const Vec2d u = from - centre, w = to - centre;
  double a = std::atan2(cross(u, w), dot(u, w)) * (ccw ? 1.0 : -1.0);
  if (a < 0) a += 2 * M_PI;
  return a;
}

/// The corner after curve `i` of loop `li` (each of it and the next curve a straight edge or an arc),
/// or nullopt.
std::optional<Corner> corner_at(const Sketch& k, size_t li, size_t i, const LoopRun& run) {
  const auto& refs = k.loops[li].curves;
  const size_t n = refs.size(), j = (i + 1) % n;
  auto straight_or_arc = [](const EntityRef& r) { return r.kind == EntityKind::Line || r.kind == EntityKind::Arc; };
  if (!straight_or_arc(refs[i]) || !straight_or_arc(refs[j])) return std::nullopt;
  Corner c;
  c.e1 = refs[i];
  c.e2 = refs[j];
  c.p = run.to[i];
  c.q1 = run.from[i];
  c.q2 = run.to[j];
  // Tangent direction along the loop at p, and the curve's length (an arc's: its angle).
  auto along = [&](const EntityRef& e, PointId from, PointId to, bool ends_at_p, double* len, bool* ccw) {
    if (e.kind == EntityKind::Line) {
      const Vec2d d = k.pos(to) - k.pos(from);
      *len = norm(d);
      return *len > 0 ? d / *len : Vec2d{0, 0};
    }
    const SketchArc& a = k.arc(ArcId(e.index));
    *ccw = from == a.start;
    const Vec2d ctr = k.pos(a.center);
    *len = angle_along(ctr, k.pos(from), k.pos(to), *ccw);
    const Vec2d r = (ends_at_p ? k.pos(to) : k.pos(from)) - ctr;
    const double rn = norm(r);
    if (!(rn > 0)) return Vec2d{0, 0};
    const Vec2d t = perp(r) / rn;
    return *ccw ? t : t * -1.0;
  };
  c.d1 = along(c.e1, c.q1, c.p, true, &c.len1, &c.ccw1);
  c.d2 = along(c.e2, c.p, c.q2, false, &c.len2, &c.ccw2);
  if (!(c.len1 > 0) || !(c.len2 > 0) || !(norm(c.d1) > 0) || !(norm(c.d2) > 0)) return std::nullopt;
  const double cr = cross(c.d1, c.d2);
  c.turn = std::atan2(std::abs(cr), dot(c.d1, c.d2));
  if (c.turn < 0.05) return std::nullopt;  // (nearly) straight on or tangent: nothing to round
  c.side = cr > 0 ? 1 : -1;
  c.convex = (c.side > 0) == run.region_left;
  return c;
}

/// The centre of the circle of radius `r` that touches both curves inside the turn, its two tangent
/// points, and the angle it covers; nullopt when a tangent point falls off its curve.
struct FilletPlace {
  Vec2d centre, a, b;
  double sweep = 0;
};
std::optional<FilletPlace> fillet_place(const Sketch& k, const Corner& c, double r) {
  const Vec2d n1 = perp(c.d1) * double(c.side), n2 = perp(c.d2) * double(c.side);
  const Vec2d q1 = k.pos(c.q1), p = k.pos(c.p);
  const double margin = 1e-3;
  FilletPlace f;
  if (c.lines()) {
    if (std::abs(cross(c.d1, c.d2)) < 1e-9) return std::nullopt;
    f.centre = circle_touching_lines(q1, c.d1, c.side, p, c.d2, c.side, r);
    f.a = f.centre - n1 * r;
    f.b = f.centre - n2 * r;
    const double t1 = dot(f.a - q1, c.d1), t2 = dot(f.b - p, c.d2);
    if (t1 < margin * c.len1 || t1 > c.len1 || t2 < 0 || t2 > (1 - margin) * c.len2) return std::nullopt;
    f.sweep = c.turn;
    return f;
  }
  // An arc beside the corner: the fillet touches its circle, from outside or inside, wherever puts
  // the centre nearer to where two lines along the tangents would put it.
  auto carrier = [&](const EntityRef& e, Vec2d d) {
    if (e.kind == EntityKind::Line) return SideCarrier{false, p, d, {}, 0};
    const SketchArc& a = k.arc(ArcId(e.index));
    return SideCarrier{true, {}, {}, k.pos(a.center), norm(k.pos(a.start) - k.pos(a.center))};
  };
  const SideCarrier k1 = carrier(c.e1, c.d1), k2 = carrier(c.e2, c.d2);
  const Vec2d bis = n1 + n2;
  if (!(norm(bis) > 0)) return std::nullopt;
  const Vec2d near = p + bis / norm(bis) * (r / std::cos(0.5 * c.turn));
  const auto centre = circle_touching(k1, k2, r, near);
  if (!centre) return std::nullopt;
  f.centre = *centre;
  auto touch = [&](const SideCarrier& kk) {
    if (!kk.circle) return kk.a + kk.d * dot(f.centre - kk.a, kk.d);
    const Vec2d u = f.centre - kk.c;
    return kk.c + u / std::max(norm(u), 1e-12) * kk.r;
  };
  f.a = touch(k1);
  f.b = touch(k2);
  // Each tangent point on its curve: along it from its far end (q1 -> p, p -> q2).
  auto on = [&](const EntityRef& e, const SideCarrier& kk, Vec2d from, Vec2d x, double len, bool ccw, double lo, double hi) {
    const double t = e.kind == EntityKind::Line ? dot(x - from, kk.d) : angle_along(kk.c, from, x, ccw);
    return t >= lo * len && t <= hi * len;
  };
  if (!on(c.e1, k1, q1, f.a, c.len1, c.ccw1, margin, 1) || !on(c.e2, k2, p, f.b, c.len2, c.ccw2, 0, 1 - margin)) return std::nullopt;
  f.sweep = angle_along(f.centre, f.a, f.b, c.side > 0);
  if (f.sweep > M_PI) return std::nullopt;  // the far way round: not this corner's fillet
  return f;
}

/// `stem` followed by the first number (from 1, or none at first when not `numbered`) that names no
/// dimension (`dimension`) or no entity of `k`.
std::string unused_name(const Sketch& k, const std::string& stem, bool dimension, bool numbered) {
  for (int i = 1;; ++i) {
    const std::string name = i == 1 && !numbered ? stem : stem + std::to_string(i);
    if (dimension ? !k.find_dimension(name).valid() : k.find_entity(name).index < 0) return name;
  }
}

}  // namespace

std::vector<CornerFillet> corner_fillets_of(const ModelSketch& s, const std::vector<PolygonFace>& faces, double tolerance,
                                            double turn_tolerance) {
  std::vector<CornerFillet> out;
  if (!(s.scale > 0) || faces.empty()) return out;
  const Sketch& k = s.sketch;
  for (size_t li = 0; li < k.loops.size(); ++li) {
    const auto run = loop_run(k, li);
    if (!run) continue;
    const size_t n = k.loops[li].curves.size();
    for (size_t i = 0; i < n; ++i) {
      const auto c = corner_at(k, li, i, *run);
      if (!c) continue;
      const Vec2d p = k.pos(c->p), q1 = k.pos(c->q1);
      const PolygonFace* pick = nullptr;
      double pick_cost = 0;
      for (const PolygonFace& f : faces) {
        if ((f.bend > 0) != c->convex || !(f.radius > 0)) continue;
        const Vec2d centre = (f.centre - s.translation) / s.scale;
        const double r = f.radius / s.scale, tol = std::max(tolerance, 0.1 * f.radius) / s.scale;
        const auto place = fillet_place(k, *c, r);
        if (!place || std::abs(f.turn - place->sweep) > turn_tolerance * place->sweep + 0.05) continue;
        double cost = 0;
        if (c->lines()) {
          // Signed distances from the edges' lines, positive inside the turn.
          const double e1 = c->side * cross(c->d1, centre - q1), e2 = c->side * cross(c->d2, centre - p);
          if (std::abs(e1 - r) > tol || std::abs(e2 - r) > tol) continue;
          cost = std::abs(e1 - r) + std::abs(e2 - r);
        } else {
          // Beside an arc: the face's centre where the fillet touching both curves has it.
          cost = norm(place->centre - centre);
          if (cost > tol) continue;
        }
        if (!pick || cost < pick_cost) {
          pick = &f;
          pick_cost = cost;
        }
      }
      if (pick) out.push_back({li, i, pick->radius});
    }
  }
  return out;
}

Expected<ModelSketch> fillet_corners(const ModelSketch& s, const std::vector<CornerFillet>& fillets, double equal_tolerance, int* made) {
  if (made) *made = 0;
  if (!(s.scale > 0)) return Error(ErrorKind::InvalidValue, "fillet corners: the sketch has no scale");
  ModelSketch out = s;
  Sketch& k = out.sketch;
  int dof0 = 0;
  {
    Sketch probe = s.sketch;
    auto r = solve_sketch(probe);
    if (!r) return r.error().context("fillet corners");
    dof0 = r->dof;
  }
  // Each edge's corners before any fillet: a length that measured the edge goes to the line between them.
  std::vector<std::pair<PointId, PointId>> corners(k.lines.size());
  for (size_t i = 0; i < k.lines.size(); ++i) corners[i] = {k.lines[i].a, k.lines[i].b};
  const size_t old_constraints = k.constraints.size();
  std::map<int, LineId> full;  // edge -> the construction line between its old corners
  auto full_line = [&](LineId l) {
    auto it = full.find(l.v);
    if (it != full.end()) return it->second;
    const auto [a, b] = corners[size_t(l.v)];
    const LineId c = k.add_line(a, b, unused_name(k, k.entity_name(l) + "_full", false, false));
    k.lines[size_t(c.v)].construction = true;
    full[l.v] = c;
    return c;
  };
  std::vector<std::pair<double, ArcId>> radii;  // sketch units, the arc whose Radius dimension drives it
  std::vector<CornerFillet> order = fillets;
  // Later corners first, so inserting an arc leaves the indices of the earlier ones as they were.
  std::sort(order.begin(), order.end(), [](const CornerFillet& a, const CornerFillet& b) {
    return a.loop != b.loop ? a.loop > b.loop : a.curve > b.curve;
  });
  std::vector<LineId> shortened;
  int count = 0;
  for (const CornerFillet& f : order) {
    if (f.loop >= k.loops.size() || f.curve >= k.loops[f.loop].curves.size() || !(f.radius > 0)) continue;
    const auto run = loop_run(k, f.loop);
    if (!run) continue;
    const auto c = corner_at(k, f.loop, f.curve, *run);
    if (!c) continue;
    const double r = f.radius / s.scale;
    const auto place = fillet_place(k, *c, r);
    if (!place) continue;
    const std::string stem = unused_name(k, "fillet", false, true);
    const PointId pa = k.add_point(place->a, stem + "_start");
    const PointId pb = k.add_point(place->b, stem + "_end");
    const PointId pc = k.add_point(place->centre, stem + "_centre");
    // Each curve ends at the fillet now; the corner stays, a construction point on both curves' lines
    // or circles.
    auto end_at = [&](const EntityRef& e, PointId to) {
      if (e.kind == EntityKind::Line) {
        SketchLine& l = k.lines[size_t(e.index)];
        (l.a == c->p ? l.a : l.b) = to;
        k.constraints.push_back({ConstraintKind::PointOnLine, {c->p, e}, {}, 0});
      } else {
        SketchArc& a = k.arcs[size_t(e.index)];
        (a.start == c->p ? a.start : a.end) = to;
        k.constraints.push_back({ConstraintKind::PointOnCircle, {c->p, e}, {}, 0});
      }
    };
    end_at(c->e1, pa);
    end_at(c->e2, pb);
    // Counter-clockwise from start to end: along the loop where it turns left, against it otherwise.
    const ArcId arc = c->side > 0 ? k.add_arc(pc, pa, pb, stem) : k.add_arc(pc, pb, pa, stem);
    auto& curves = k.loops[f.loop].curves;
    curves.insert(curves.begin() + long(f.curve) + 1, EntityRef(arc));
    k.constraints.push_back({ConstraintKind::Tangent, {c->e1, arc}, {}, 0});
    k.constraints.push_back({ConstraintKind::Tangent, {c->e2, arc}, {}, 0});
    auto same = std::find_if(radii.begin(), radii.end(), [&](const auto& g) { return std::abs(g.first - r) <= equal_tolerance * std::max(g.first, r); });
    if (same != radii.end()) {
      k.constraints.push_back({ConstraintKind::EqualRadius, {arc, same->second}, {}, 0});
    } else {
      Dimension d;
      d.name = unused_name(k, "fillet_radius", true, false);
      d.unit = DimensionUnit::Length;
      d.value = r;
      d.min = 0.2 * r;
      d.max = 3.0 * r;
      d.description = "radius of a rounded corner";
      k.dimensions.push_back(d);
      k.constraints.push_back({ConstraintKind::Radius, {arc}, d.name, 0});
      radii.push_back({r, arc});
    }
    for (const EntityRef& e : {c->e1, c->e2})
      if (e.kind == EntityKind::Line) shortened.push_back(LineId(e.index));
    ++count;
  }
  if (count == 0) return Error(ErrorKind::InvalidValue, "fillet corners: no corner could be rounded");
  // What measured a shortened edge's length or middle now measures its old corners' line.
  auto was_shortened = [&](const EntityRef& r) {
    return r.kind == EntityKind::Line && std::any_of(shortened.begin(), shortened.end(), [&](LineId l) { return l.v == r.index; });
  };
  for (size_t ci = 0; ci < old_constraints; ++ci) {
    Constraint& con = k.constraints[ci];
    if (con.kind == ConstraintKind::Distance && con.refs.size() == 1 && was_shortened(con.refs[0])) {
      con.refs[0] = full_line(LineId(con.refs[0].index));
    } else if (con.kind == ConstraintKind::Midpoint && con.refs.size() == 2 && was_shortened(con.refs[1])) {
      con.refs[1] = full_line(LineId(con.refs[1].index));
    } else if (con.kind == ConstraintKind::EqualLength) {
      for (EntityRef& r : con.refs)
        if (was_shortened(r)) r = full_line(LineId(r.index));
    }
  }
  auto solved = solve_sketch(k);
  if (!solved) return solved.error().context("fillet corners");
  if (!solved->solved()) return Error(ErrorKind::Solver, "fillet corners: the sketch no longer solves (" + solved->describe(k) + ")");
  if (solved->dof != dof0)
    return Error(ErrorKind::Solver, "fillet corners: the sketch's degrees of freedom changed (" + std::to_string(dof0) + " -> " +
                                        std::to_string(solved->dof) + ")");
  auto prof = sketch_profile(k);
  if (!prof) return prof.error().context("fillet corners");
  for (const Loop2& loop : prof->loops)
    if (loop_self_intersects(loop, 1e-4 / out.scale)) return Error(ErrorKind::Geometry, "fillet corners: a loop would cross itself");
  out.profile = std::move(*prof);
  out.parameters.clear();
  for (const Dimension& d : k.dimensions) out.parameters.emplace_back(d.name, d.value);
  if (made) *made = count;
  return out;
}

}  // namespace prismcad
