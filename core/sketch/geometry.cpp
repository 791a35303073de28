#include "core/sketch/geometry.h"

#include <algorithm>
#include <cmath>

namespace prismcad {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
Vec2d polar(Vec2d c, double r, double a) { return {c.x + r * std::cos(a), c.y + r * std::sin(a)}; }
double wrap_positive(double a) {  // into [0, 2 pi)
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}
}  // namespace

Curve2 Curve2::line(Vec2d a, Vec2d b) {
  Curve2 c;
  c.kind = CurveKind::Line;
  c.a = a;
  c.b = b;
  return c;
}
Curve2 Curve2::arc(Vec2d center, double radius, double angle0, double sweep) {
  Curve2 c;
  c.kind = CurveKind::Arc;
  c.center = center;
  c.radius = radius;
  c.angle0 = angle0;
  c.sweep = sweep;
  return c;
}
Curve2 Curve2::circle(Vec2d center, double radius, bool ccw) {
  Curve2 c = arc(center, radius, 0.0, ccw ? kTwoPi : -kTwoPi);
  c.kind = CurveKind::Circle;
  return c;
}
Vec2d Curve2::start() const { return kind == CurveKind::Line ? a : polar(center, radius, angle0); }
Vec2d Curve2::end() const { return kind == CurveKind::Line ? b : polar(center, radius, angle0 + sweep); }
Vec2d Curve2::at(double t) const {
  if (kind == CurveKind::Line) return a + (b - a) * t;
  return polar(center, radius, angle0 + sweep * t);
}
Vec2d Curve2::tangent(double t) const {
  if (kind == CurveKind::Line) return normalized(b - a);
  double ang = angle0 + sweep * t;
  double s = sweep >= 0 ? 1.0 : -1.0;
  return {-std::sin(ang) * s, std::cos(ang) * s};
}
double Curve2::length() const { return kind == CurveKind::Line ? norm(b - a) : std::fabs(sweep) * radius; }
Curve2 Curve2::reversed() const {
  Curve2 c = *this;
  if (kind == CurveKind::Line) {
    std::swap(c.a, c.b);
  } else {
    c.angle0 = angle0 + sweep;
    c.sweep = -sweep;
  }
  return c;
}

void Box2d::add(Vec2d p) {
  lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
  hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
}
void Box2d::add(const Box2d& b) {
  if (b.empty()) return;
  add(b.lo);
  add(b.hi);
}

bool angle_in_arc(const Curve2& c, Vec2d p, double eps) {
  if (c.kind == CurveKind::Circle) return true;
  double ang = std::atan2(p.y - c.center.y, p.x - c.center.x);
  double rel = c.sweep >= 0 ? wrap_positive(ang - c.angle0) : wrap_positive(c.angle0 - ang);
  double sw = std::fabs(c.sweep);
  return rel <= sw + eps || rel >= kTwoPi - eps;
}

Box2d curve_bounds(const Curve2& c) {
  Box2d b;
  if (c.kind == CurveKind::Line) {
    b.add(c.a);
    b.add(c.b);
    return b;
  }
  b.add(c.start());
  b.add(c.end());
  for (int q = 0; q < 4; ++q) {
    Vec2d p = polar(c.center, c.radius, q * kPi / 2);
    if (angle_in_arc(c, p)) b.add(p);
  }
  return b;
}

Box2d profile_bounds(const Profile& p) {
  Box2d b;
  for (const auto& loop : p.loops)
    for (const auto& c : loop) b.add(curve_bounds(c));
  return b;
}

double loop_signed_area(const Loop2& loop) {
  // Green's theorem: 1/2 * integral of (x dy - y dx); exact for lines and arcs.
  double a2 = 0.0;
  for (const auto& c : loop) {
    if (c.kind == CurveKind::Line) {
      a2 += cross(c.a, c.b);
    } else {
      const double r = c.radius, t0 = c.angle0, t1 = c.angle0 + c.sweep;
      a2 += r * r * c.sweep + r * (c.center.x * (std::sin(t1) - std::sin(t0)) - c.center.y * (std::cos(t1) - std::cos(t0)));
    }
  }
  return 0.5 * a2;
}

double profile_area(const Profile& p) {
  double a = 0.0;
  for (size_t i = 0; i < p.loops.size(); ++i) {
    double s = std::fabs(loop_signed_area(p.loops[i]));
    a += i == 0 ? s : -s;
  }
  return a;
}

namespace {
// Number of crossings of the ray from q towards +x with curve c (half-open rule on y).
int ray_crossings(const Curve2& c, Vec2d q) {
  if (c.kind == CurveKind::Line) {
    const Vec2d& a = c.a;
    const Vec2d& b = c.b;
    if ((a.y > q.y) == (b.y > q.y)) return 0;
    double x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
    return x > q.x ? 1 : 0;
  }
  // Circle/arc: intersections of the horizontal line y = q.y with the circle, x > q.x, then half-open
  // rule by treating the arc as a chain of monotone pieces: count a crossing at point p when the curve
  // passes through y = q.y there, with the endpoint rule (y > q.y) differing on either side.
  double dy = q.y - c.center.y;
  if (std::fabs(dy) >= c.radius) return 0;
  double dx = std::sqrt(c.radius * c.radius - dy * dy);
  int n = 0;
  for (double sx : {-dx, dx}) {
    Vec2d p{c.center.x + sx, q.y};
    if (p.x <= q.x || !angle_in_arc(c, p, 0.0)) continue;
    // Exclude crossings exactly at an arc endpoint: they are decided by the half-open rule, counted once
    // as the curve moves from y <= q.y to y > q.y or back, which a point strictly inside handles.
    if (c.kind == CurveKind::Arc) {
      Vec2d s = c.start(), e = c.end();
      bool at_s = std::fabs(s.y - q.y) < 1e-15 && std::fabs(s.x - p.x) < 1e-9;
      bool at_e = std::fabs(e.y - q.y) < 1e-15 && std::fabs(e.x - p.x) < 1e-9;
      if (at_s || at_e) continue;
    }
    ++n;
  }
  return n;
}
}  // namespace

bool point_in_profile(const Profile& p, Vec2d q) {
  int n = 0;
  for (const auto& loop : p.loops)
    for (const auto& c : loop) n += ray_crossings(c, q);
  return (n & 1) != 0;
}

double point_curve_distance(Vec2d q, const Curve2& c) {
  if (c.kind == CurveKind::Line) {
    Vec2d d = c.b - c.a;
    double l2 = dot(d, d);
    double t = l2 > 0 ? std::clamp(dot(q - c.a, d) / l2, 0.0, 1.0) : 0.0;
    return norm(q - (c.a + d * t));
  }
  double rq = norm(q - c.center);
  if (c.kind == CurveKind::Circle || (rq > 0 && angle_in_arc(c, q))) return std::fabs(rq - c.radius);
  return std::min(norm(q - c.start()), norm(q - c.end()));
}

double profile_distance(const Profile& p, Vec2d q) {
  double d = 1e300;
  for (const auto& loop : p.loops)
    for (const auto& c : loop) d = std::min(d, point_curve_distance(q, c));
  return d;
}

std::vector<Vec2d> flatten_curve(const Curve2& c, double tol, bool include_end) {
  std::vector<Vec2d> pts;
  if (c.kind == CurveKind::Line) {
    pts.push_back(c.a);
    if (include_end) pts.push_back(c.b);
    return pts;
  }
  // Sagitta r(1 - cos(h/2)) <= tol gives the largest step h.
  double t = std::clamp(tol / std::max(c.radius, 1e-300), 1e-12, 1.0);
  double h = 2.0 * std::acos(1.0 - t);
  int n = std::max(1, int(std::ceil(std::fabs(c.sweep) / h)));
  if (c.kind == CurveKind::Circle) n = std::max(n, 8);
  for (int i = 0; i < n; ++i) pts.push_back(c.at(double(i) / n));
  if (include_end) pts.push_back(c.end());
  return pts;
}

std::vector<std::vector<Vec2d>> flatten_profile(const Profile& p, double tol) {
  std::vector<std::vector<Vec2d>> out;
  for (const auto& loop : p.loops) {
    std::vector<Vec2d> poly;
    for (const auto& c : loop) {
      auto pts = flatten_curve(c, tol, false);
      poly.insert(poly.end(), pts.begin(), pts.end());
    }
    out.push_back(std::move(poly));
  }
  return out;
}

Curve2 transform_curve(const Curve2& c, Vec2d offset, double scale) {
  Curve2 t = c;
  t.a = offset + c.a * scale;
  t.b = offset + c.b * scale;
  t.center = offset + c.center * scale;
  t.radius = c.radius * scale;
  return t;
}

Profile transform_profile(const Profile& p, Vec2d offset, double scale) {
  Profile out;
  for (const auto& loop : p.loops) {
    Loop2 l;
    for (const auto& c : loop) l.push_back(transform_curve(c, offset, scale));
    out.loops.push_back(std::move(l));
  }
  return out;
}

namespace {
struct Oriented {
  Curve2 curve;
  PointId from, to;  // invalid for circles
};

Oriented evaluate(const Sketch& s, EntityRef r) {
  Oriented o;
  if (r.kind == EntityKind::Line) {
    const auto& l = s.line(LineId(r.index));
    o.curve = Curve2::line(s.pos(l.a), s.pos(l.b));
    o.from = l.a;
    o.to = l.b;
  } else if (r.kind == EntityKind::Arc) {
    const auto& a = s.arc(ArcId(r.index));
    Vec2d c = s.pos(a.center), ps = s.pos(a.start), pe = s.pos(a.end);
    double a0 = std::atan2(ps.y - c.y, ps.x - c.x);
    double a1 = std::atan2(pe.y - c.y, pe.x - c.x);
    double sweep = wrap_positive(a1 - a0);
    if (sweep < 1e-12) sweep = kTwoPi;
    o.curve = Curve2::arc(c, norm(ps - c), a0, sweep);
    o.from = a.start;
    o.to = a.end;
  } else {
    const auto& ci = s.circle(CircleId(r.index));
    o.curve = Curve2::circle(s.pos(ci.center), ci.radius);
  }
  return o;
}
}  // namespace

Expected<Profile> sketch_profile(const Sketch& s) {
  if (auto st = s.validate(); !st) return st.error();
  Profile prof;
  for (size_t li = 0; li < s.loops.size(); ++li) {
    const auto& refs = s.loops[li].curves;
    auto fail = [&](const std::string& m) {
      return Error(ErrorKind::Geometry, "sketch '" + s.name + "' loop " + std::to_string(li) + ": " + m);
    };
    Loop2 loop;
    if (refs.size() == 1 && refs[0].kind == EntityKind::Circle) {
      Oriented o = evaluate(s, refs[0]);
      if (!(o.curve.radius > 0)) return fail("circle with non-positive radius");
      loop.push_back(o.curve);
    } else {
      std::vector<Oriented> cs;
      for (const auto& r : refs) cs.push_back(evaluate(s, r));
      // Direction of the first curve: its end must be shared with the next curve.
      const size_t n = cs.size();
      PointId cur;
      if (n == 1) return fail("a single open curve cannot close");
      {
        const Oriented& f = cs[0];
        const Oriented& g = cs[1];
        bool to_shared = f.to == g.from || f.to == g.to;
        bool from_shared = f.from == g.from || f.from == g.to;
        if (!to_shared && !from_shared) return fail("curves 0 and 1 share no point");
        // With two curves sharing both ends (a crescent), keep the first curve's own direction.
        bool flip = !to_shared;
        loop.push_back(flip ? f.curve.reversed() : f.curve);
        cur = flip ? f.from : f.to;
      }
      PointId first_from = loop.size() && cs[0].to == cur ? cs[0].from : cs[0].to;
      for (size_t i = 1; i < n; ++i) {
        const Oriented& o = cs[i];
        if (o.from == cur) {
          loop.push_back(o.curve);
          cur = o.to;
        } else if (o.to == cur) {
          loop.push_back(o.curve.reversed());
          cur = o.from;
        } else {
          return fail("curve " + std::to_string(i) + " does not continue from the previous one");
        }
      }
      if (cur != first_from) return fail("the loop does not close");
      for (const auto& c : loop)
        if (!(c.length() > 0)) return fail("degenerate curve");
    }
    double area = loop_signed_area(loop);
    bool want_ccw = li == 0;
    if ((area > 0) != want_ccw) {
      Loop2 rev;
      for (auto it = loop.rbegin(); it != loop.rend(); ++it) rev.push_back(it->reversed());
      loop = std::move(rev);
    }
    prof.loops.push_back(std::move(loop));
  }
  return prof;
}

}  // namespace prismcad
