#pragma once
// Helpers shared by the sketch tests: the bundled template library, and geometric measurements that
// are computed from solved geometry independently of the solver and of constraint_eval.

#include <cmath>
#include <string>

#include "core/sketch/sketch.h"
#include "core/sketch/template_library.h"

namespace prismcad::test {

inline std::string templates_dir() { return std::string(PRISMCAD_ASSETS_DIR) + "/templates"; }

inline Vec2d pt(const Sketch& s, EntityRef r) { return s.pos(PointId(r.index)); }
inline double arc_radius(const Sketch& s, EntityRef r) {
  if (r.kind == EntityKind::Circle) return s.circle(CircleId(r.index)).radius;
  const auto& a = s.arc(ArcId(r.index));
  return norm(s.pos(a.start) - s.pos(a.center));
}

/// The value a dimensional constraint's geometry has now: a length, a perpendicular distance, a
/// diameter, a radius or an angle in degrees.
inline double measure(const Sketch& s, const Constraint& c) {
  const auto& r = c.refs;
  switch (c.kind) {
    case ConstraintKind::Distance: {
      if (r.size() == 1) {
        const auto& l = s.line(LineId(r[0].index));
        return norm(s.pos(l.b) - s.pos(l.a));
      }
      if (r[1].kind == EntityKind::Point) return norm(pt(s, r[0]) - pt(s, r[1]));
      const auto& l = s.line(LineId(r[1].index));
      Vec2d a = s.pos(l.a), b = s.pos(l.b), p = pt(s, r[0]);
      return std::fabs(cross(b - a, p - a)) / norm(b - a);
    }
    case ConstraintKind::Diameter: return 2 * arc_radius(s, r[0]);
    case ConstraintKind::Radius: return arc_radius(s, r[0]);
    case ConstraintKind::Angle: {
      const auto& l0 = s.line(LineId(r[0].index));
      const auto& l1 = s.line(LineId(r[1].index));
      Vec2d u = normalized(s.pos(l0.b) - s.pos(l0.a)), w = normalized(s.pos(l1.b) - s.pos(l1.a));
      return std::acos(std::max(-1.0, std::min(1.0, dot(u, w)))) * 180.0 / M_PI;
    }
    default: return 0.0;
  }
}

}  // namespace prismcad::test
