#include "core/sketch/intersect.h"

#include <algorithm>
#include <cmath>

namespace prismcad {

namespace {
bool is_round(const Curve2& c) { return c.kind != CurveKind::Line; }

// Closest point on a circle's arc range to q, or nothing.
void add_if_on(std::vector<Vec2d>& out, const Curve2& c, Vec2d p, double tol) {
  if (point_curve_distance(p, c) <= tol) out.push_back(p);
}

std::vector<Vec2d> line_line(const Curve2& s, const Curve2& t, double tol) {
  std::vector<Vec2d> out;
  Vec2d r = s.b - s.a, q = t.b - t.a;
  double den = cross(r, q);
  double lr = norm(r), lq = norm(q);
  if (std::fabs(den) > 1e-12 * lr * lq) {
    double u = cross(t.a - s.a, q) / den;
    Vec2d p = s.a + r * u;
    if (point_curve_distance(p, s) <= tol && point_curve_distance(p, t) <= tol) out.push_back(p);
  }
  // Parallel or near-parallel: endpoints within tol of the other segment are contacts.
  if (out.empty()) {
    add_if_on(out, t, s.a, tol);
    add_if_on(out, t, s.b, tol);
    add_if_on(out, s, t.a, tol);
    add_if_on(out, s, t.b, tol);
  }
  return out;
}

std::vector<Vec2d> line_round(const Curve2& s, const Curve2& c, double tol) {
  std::vector<Vec2d> out;
  Vec2d d = s.b - s.a;
  double l = norm(d);
  Vec2d u = d / l;
  double tc = dot(c.center - s.a, u);
  Vec2d foot = s.a + u * tc;
  double h = norm(c.center - foot);
  if (h > c.radius + tol) return out;
  double w = h >= c.radius ? 0.0 : std::sqrt(c.radius * c.radius - h * h);
  for (double sgn : {-1.0, 1.0}) {
    Vec2d p = foot + u * (sgn * w);
    if (point_curve_distance(p, s) <= tol && point_curve_distance(p, c) <= tol) out.push_back(p);
    if (w == 0.0) break;
  }
  // Endpoint contacts (an arc end on the segment, or a segment end on the arc).
  for (Vec2d p : {s.a, s.b}) add_if_on(out, c, p, tol);
  if (c.kind == CurveKind::Arc)
    for (Vec2d p : {c.start(), c.end()}) add_if_on(out, s, p, tol);
  return out;
}

std::vector<Vec2d> round_round(const Curve2& a, const Curve2& b, double tol) {
  std::vector<Vec2d> out;
  Vec2d d = b.center - a.center;
  double dist = norm(d);
  if (dist < tol && std::fabs(a.radius - b.radius) <= tol) {
    // Same circle: contacts are the endpoints of one lying on the other.
    if (a.kind == CurveKind::Circle || b.kind == CurveKind::Circle) {
      const Curve2& arc = a.kind == CurveKind::Circle ? b : a;
      if (arc.kind == CurveKind::Circle) return {a.start()};
      return {arc.start(), arc.end()};
    }
    for (Vec2d p : {a.start(), a.end()}) add_if_on(out, b, p, tol);
    for (Vec2d p : {b.start(), b.end()}) add_if_on(out, a, p, tol);
    // Overlap strictly inside both ranges (e.g. one arc contains the other's mid point).
    add_if_on(out, b, a.at(0.5), tol);
    add_if_on(out, a, b.at(0.5), tol);
    return out;
  }
  if (dist > a.radius + b.radius + tol || dist < std::fabs(a.radius - b.radius) - tol || dist == 0.0) return out;
  Vec2d u = d / dist;
  double x = (dist * dist + a.radius * a.radius - b.radius * b.radius) / (2 * dist);
  double y2 = a.radius * a.radius - x * x;
  double y = y2 > 0 ? std::sqrt(y2) : 0.0;
  Vec2d base = a.center + u * x;
  Vec2d perp{-u.y, u.x};
  for (double sgn : {-1.0, 1.0}) {
    Vec2d p = base + perp * (sgn * y);
    if (point_curve_distance(p, a) <= tol && point_curve_distance(p, b) <= tol) out.push_back(p);
    if (y == 0.0) break;
  }
  if (a.kind == CurveKind::Arc)
    for (Vec2d p : {a.start(), a.end()}) add_if_on(out, b, p, tol);
  if (b.kind == CurveKind::Arc)
    for (Vec2d p : {b.start(), b.end()}) add_if_on(out, a, p, tol);
  return out;
}
}  // namespace

std::vector<Vec2d> curve_intersections(const Curve2& a, const Curve2& b, double tol) {
  if (!is_round(a) && !is_round(b)) return line_line(a, b, tol);
  if (!is_round(a)) return line_round(a, b, tol);
  if (!is_round(b)) return line_round(b, a, tol);
  return round_round(a, b, tol);
}

double curve_distance(const Curve2& a, const Curve2& b) {
  // A crossing point computed in floating point lies within rounding error of both curves, not on
  // them: test with a tolerance relative to the curves' size, or real crossings are missed.
  Box2d box = curve_bounds(a);
  box.add(curve_bounds(b));
  double scale = std::max({1.0, std::fabs(box.lo.x), std::fabs(box.lo.y), std::fabs(box.hi.x), std::fabs(box.hi.y)});
  if (!curve_intersections(a, b, 1e-9 * scale).empty()) return 0.0;
  // Without intersection the minimum is reached at an endpoint of one curve, or (for round curves) at
  // a point on the line through a circle's centre perpendicular to the segment / through both centres.
  double d = 1e300;
  auto ends = [](const Curve2& c) {
    std::vector<Vec2d> e;
    if (c.kind == CurveKind::Line) e = {c.a, c.b};
    else if (c.kind == CurveKind::Arc) e = {c.start(), c.end()};
    return e;
  };
  for (Vec2d p : ends(a)) d = std::min(d, point_curve_distance(p, b));
  for (Vec2d p : ends(b)) d = std::min(d, point_curve_distance(p, a));
  auto candidates_round_vs = [&](const Curve2& c, const Curve2& other) {
    // Points of c nearest to `other`'s supporting geometry.
    std::vector<Vec2d> pts;
    Vec2d dir;
    if (other.kind == CurveKind::Line) {
      Vec2d lu = normalized(other.b - other.a);
      Vec2d foot = other.a + lu * dot(c.center - other.a, lu);
      dir = foot - c.center;
    } else {
      dir = other.center - c.center;
    }
    double n = norm(dir);
    if (n > 0) {
      dir = dir / n;
      pts.push_back(c.center + dir * c.radius);
      pts.push_back(c.center - dir * c.radius);
    }
    for (Vec2d p : pts)
      if (angle_in_arc(c, p)) d = std::min(d, point_curve_distance(p, other));
  };
  if (is_round(a) && is_round(b) && norm(a.center - b.center) == 0.0) {
    // Concentric: the gap is the radius difference wherever the angular ranges overlap.
    bool overlap = a.kind == CurveKind::Circle || b.kind == CurveKind::Circle || angle_in_arc(a, b.start()) ||
                   angle_in_arc(a, b.end()) || angle_in_arc(b, a.start()) || angle_in_arc(b, a.end());
    if (overlap) d = std::min(d, std::fabs(a.radius - b.radius));
    return d;
  }
  if (is_round(a)) candidates_round_vs(a, b);
  if (is_round(b)) candidates_round_vs(b, a);
  return d;
}

bool curves_meet_except(const Curve2& a, const Curve2& b, const std::vector<Vec2d>& shared, double tol) {
  for (Vec2d p : curve_intersections(a, b, tol)) {
    bool at_shared = false;
    for (Vec2d s : shared)
      if (norm(p - s) <= 10 * tol) at_shared = true;
    if (!at_shared) return true;
  }
  // A fold back (collinear segments or arcs of one circle overlapping from the junction) shows up
  // above: the far end of the shorter curve lies on the longer one.
  return false;
}

bool loop_self_intersects(const Loop2& loop, double tol) {
  const size_t n = loop.size();
  if (n == 1) return false;  // a circle, or a single closed curve
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      std::vector<Vec2d> shared;
      if (j == i + 1) shared.push_back(loop[i].end());
      if (i == 0 && j == n - 1) shared.push_back(loop[j].end());
      if (shared.empty()) {
        if (!curve_intersections(loop[i], loop[j], tol).empty()) return true;
      } else if (curves_meet_except(loop[i], loop[j], shared, tol)) {
        return true;
      }
    }
  }
  return false;
}

bool loops_touch(const Loop2& a, const Loop2& b, double tol) {
  for (const auto& ca : a)
    for (const auto& cb : b)
      if (curve_distance(ca, cb) <= tol) return true;
  return false;
}

Status check_profile(const Profile& p, const ProfileCheckOptions& opt) {
  if (p.loops.empty()) return Error(ErrorKind::Geometry, "profile has no loops");
  Box2d box = profile_bounds(p);
  double diag = norm(box.size());
  if (!(diag > 0)) return Error(ErrorKind::Geometry, "profile is degenerate (empty bounding box)");
  const double itol = opt.intersection_tolerance * diag, ttol = opt.touch_tolerance * diag;
  for (size_t i = 0; i < p.loops.size(); ++i)
    if (loop_self_intersects(p.loops[i], itol))
      return Error(ErrorKind::Geometry, "loop " + std::to_string(i) + " intersects itself");
  for (size_t i = 0; i < p.loops.size(); ++i)
    for (size_t j = i + 1; j < p.loops.size(); ++j)
      if (loops_touch(p.loops[i], p.loops[j], ttol))
        return Error(ErrorKind::Geometry, "loops " + std::to_string(i) + " and " + std::to_string(j) + " touch");
  Profile outer;
  outer.loops.push_back(p.loops[0]);
  for (size_t i = 1; i < p.loops.size(); ++i) {
    Vec2d q = p.loops[i][0].start();
    if (!point_in_profile(outer, q))
      return Error(ErrorKind::Geometry, "hole " + std::to_string(i) + " lies outside the outer loop");
    for (size_t j = 1; j < p.loops.size(); ++j) {
      if (j == i) continue;
      Profile other;
      other.loops.push_back(p.loops[j]);
      if (point_in_profile(other, q))
        return Error(ErrorKind::Geometry, "hole " + std::to_string(i) + " lies inside hole " + std::to_string(j));
    }
  }
  return {};
}

}  // namespace prismcad
