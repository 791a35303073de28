#include "core/sketch/constraint_eval.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace prismcad {

namespace {
constexpr double kRadToDeg = 57.295779513082320876798;

Vec2d P(const Sketch& s, EntityRef r) { return s.pos(PointId(r.index)); }
std::pair<Vec2d, Vec2d> L(const Sketch& s, EntityRef r) {
  const auto& l = s.line(LineId(r.index));
  return {s.pos(l.a), s.pos(l.b)};
}
Vec2d center(const Sketch& s, EntityRef r) {
  return r.kind == EntityKind::Arc ? s.pos(s.arc(ArcId(r.index)).center) : s.pos(s.circle(CircleId(r.index)).center);
}
double radius(const Sketch& s, EntityRef r) {
  if (r.kind == EntityKind::Arc) {
    const auto& a = s.arc(ArcId(r.index));
    return norm(s.pos(a.start) - s.pos(a.center));
  }
  return s.circle(CircleId(r.index)).radius;
}
double sin_between(Vec2d u, Vec2d v) { return std::fabs(cross(normalized(u), normalized(v))); }
double signed_line_distance(Vec2d p, Vec2d a, Vec2d b) { return cross(b - a, p - a) / norm(b - a); }

// Tangent direction of an arc at one of its endpoints (perpendicular to the radius).
Vec2d arc_dir_at(const Sketch& s, ArcId id, PointId at) {
  const auto& a = s.arc(id);
  Vec2d r = s.pos(at) - s.pos(a.center);
  return {-r.y, r.x};
}
PointId shared_point(const Sketch& s, EntityRef x, EntityRef y) {
  auto ends = [&](EntityRef r) -> std::pair<PointId, PointId> {
    if (r.kind == EntityKind::Line) return {s.line(LineId(r.index)).a, s.line(LineId(r.index)).b};
    return {s.arc(ArcId(r.index)).start, s.arc(ArcId(r.index)).end};
  };
  auto [a0, a1] = ends(x);
  auto [b0, b1] = ends(y);
  if (a0 == b0 || a0 == b1) return a0;
  if (a1 == b0 || a1 == b1) return a1;
  return PointId();
}
}  // namespace

double arc_radius_residual(const Sketch& s, ArcId id) {
  const auto& a = s.arc(id);
  return std::fabs(norm(s.pos(a.start) - s.pos(a.center)) - norm(s.pos(a.end) - s.pos(a.center)));
}

double constraint_residual(const Sketch& s, const Constraint& c) {
  const auto& r = c.refs;
  const double v = s.constraint_value(c);
  switch (c.kind) {
    case ConstraintKind::Coincident: return norm(P(s, r[0]) - P(s, r[1]));
    case ConstraintKind::Horizontal:
    case ConstraintKind::Vertical: {
      Vec2d a, b;
      if (r.size() == 1) std::tie(a, b) = L(s, r[0]);
      else a = P(s, r[0]), b = P(s, r[1]);
      return c.kind == ConstraintKind::Horizontal ? std::fabs(a.y - b.y) : std::fabs(a.x - b.x);
    }
    case ConstraintKind::Parallel: {
      auto [a, b] = L(s, r[0]);
      auto [p, q] = L(s, r[1]);
      return sin_between(b - a, q - p);
    }
    case ConstraintKind::Perpendicular: {
      auto [a, b] = L(s, r[0]);
      auto [p, q] = L(s, r[1]);
      return std::fabs(dot(normalized(b - a), normalized(q - p)));
    }
    case ConstraintKind::Tangent: {
      PointId at = shared_point(s, r[0], r[1]);
      if (!at.valid()) return 1.0;
      auto dir = [&](EntityRef e) {
        if (e.kind == EntityKind::Line) {
          auto [a, b] = L(s, e);
          return b - a;
        }
        return arc_dir_at(s, ArcId(e.index), at);
      };
      return sin_between(dir(r[0]), dir(r[1]));
    }
    case ConstraintKind::EqualLength: {
      auto [a, b] = L(s, r[0]);
      auto [p, q] = L(s, r[1]);
      return std::fabs(norm(b - a) - norm(q - p));
    }
    case ConstraintKind::EqualRadius: return std::fabs(radius(s, r[0]) - radius(s, r[1]));
    case ConstraintKind::Symmetric: {
      Vec2d p = P(s, r[0]), q = P(s, r[1]);
      auto [a, b] = L(s, r[2]);
      Vec2d u = normalized(b - a);
      // Midpoint on the axis, and p - q perpendicular to it.
      Vec2d m = (p + q) * 0.5;
      return std::max(std::fabs(signed_line_distance(m, a, b)), std::fabs(dot(p - q, u)));
    }
    case ConstraintKind::PointOnLine: {
      auto [a, b] = L(s, r[1]);
      return std::fabs(signed_line_distance(P(s, r[0]), a, b));
    }
    case ConstraintKind::PointOnCircle: return std::fabs(norm(P(s, r[0]) - center(s, r[1])) - radius(s, r[1]));
    case ConstraintKind::Midpoint: {
      auto [a, b] = L(s, r[1]);
      return norm(P(s, r[0]) - (a + b) * 0.5);
    }
    case ConstraintKind::Distance: {
      if (r.size() == 1) {
        auto [a, b] = L(s, r[0]);
        return std::fabs(norm(b - a) - v);
      }
      if (r[1].kind == EntityKind::Point) return std::fabs(norm(P(s, r[0]) - P(s, r[1])) - v);
      auto [a, b] = L(s, r[1]);
      return std::fabs(std::fabs(signed_line_distance(P(s, r[0]), a, b)) - v);
    }
    case ConstraintKind::Diameter: return std::fabs(2.0 * radius(s, r[0]) - v);
    case ConstraintKind::Radius: return std::fabs(radius(s, r[0]) - v);
    case ConstraintKind::Angle: {
      auto [a, b] = L(s, r[0]);
      auto [p, q] = L(s, r[1]);
      Vec2d u = normalized(b - a), w = normalized(q - p);
      double ang = std::acos(std::clamp(dot(u, w), -1.0, 1.0)) * kRadToDeg;
      return std::fabs(ang - v);
    }
  }
  return 0.0;
}

double sketch_size(const Sketch& s) {
  if (s.points.empty()) return 1.0;
  Vec2d lo = s.points[0].p, hi = lo;
  for (const auto& p : s.points) {
    lo = {std::min(lo.x, p.p.x), std::min(lo.y, p.p.y)};
    hi = {std::max(hi.x, p.p.x), std::max(hi.y, p.p.y)};
  }
  for (const auto& c : s.circles) {
    Vec2d ctr = s.pos(c.center);
    lo = {std::min(lo.x, ctr.x - c.radius), std::min(lo.y, ctr.y - c.radius)};
    hi = {std::max(hi.x, ctr.x + c.radius), std::max(hi.y, ctr.y + c.radius)};
  }
  double d = norm(hi - lo);
  return d > 0 ? d : 1.0;
}

double max_relative_residual(const Sketch& s, int* worst) {
  const double size = sketch_size(s);
  double m = 0.0;
  if (worst) *worst = -1;
  for (size_t i = 0; i < s.constraints.size(); ++i) {
    const Constraint& c = s.constraints[i];
    double res = constraint_residual(s, c);
    bool dimensionless = c.kind == ConstraintKind::Parallel || c.kind == ConstraintKind::Perpendicular ||
                         c.kind == ConstraintKind::Tangent;
    if (c.kind == ConstraintKind::Angle) res /= 360.0;
    else if (!dimensionless) res /= size;
    if (res > m) {
      m = res;
      if (worst) *worst = int(i);
    }
  }
  for (size_t i = 0; i < s.arcs.size(); ++i) {
    double res = arc_radius_residual(s, ArcId(int32_t(i))) / size;
    if (res > m) {
      m = res;
      if (worst) *worst = -1;
    }
  }
  return m;
}

}  // namespace prismcad
