// Loop chaining, areas and outer-loop selection for imported sketch profiles. See import_loops.h.

#include "core/data/import_loops.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace prismcad {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string fmt_pt(const Vec2d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g)", p.x, p.y);
  return buf;
}

std::string curve_label(const ProfileCurve& c) {
  const char* k = c.kind == SequenceCurveKind::Line ? "line" : c.kind == SequenceCurveKind::Arc ? "arc" : "circle";
  return std::string(k) + (c.curve_id.empty() ? std::string() : " '" + c.curve_id + "'");
}

void flip(ProfileCurve& c) {
  if (c.kind == SequenceCurveKind::Circle) c.clockwise = !c.clockwise;
  else std::swap(c.start, c.end);
}

// Centre of the circle through three points; false when they are (nearly) collinear.
bool circumcentre(const Vec2d& a, const Vec2d& b, const Vec2d& c, Vec2d& out) {
  const Vec2d ab = b - a, ac = c - a;
  const double d = 2.0 * cross(ab, ac);
  const double scale = std::max(dot(ab, ab), dot(ac, ac));
  if (!(std::abs(d) > 1e-14 * scale)) return false;
  const double ab2 = dot(ab, ab), ac2 = dot(ac, ac);
  out = a + Vec2d{(ac.y * ab2 - ab.y * ac2) / d, (ab.x * ac2 - ac.x * ab2) / d};
  return true;
}

// Distance from p to segment ab.
double segment_distance(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  const double l2 = dot(ab, ab);
  double t = l2 > 0 ? dot(p - a, ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return norm(p - (a + ab * t));
}

// Winding number of a closed polygon around p.
int winding(const std::vector<Vec2d>& poly, const Vec2d& p) {
  int w = 0;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2d& a = poly[i];
    const Vec2d& b = poly[(i + 1) % n];
    if (a.y <= p.y) {
      if (b.y > p.y && cross(b - a, p - a) > 0) ++w;
    } else if (b.y <= p.y && cross(b - a, p - a) < 0) {
      --w;
    }
  }
  return w;
}

}  // namespace

double arc_sweep(const ProfileCurve& arc) {
  const bool ccw = cross(arc.mid - arc.start, arc.end - arc.start) > 0;
  const Vec2d s = arc.start - arc.center, e = arc.end - arc.center;
  double a = std::atan2(e.y, e.x) - std::atan2(s.y, s.x);
  while (a < 0) a += 2 * kPi;
  while (a >= 2 * kPi) a -= 2 * kPi;
  if (ccw) return a > 0 ? a : 2 * kPi;
  return a > 0 ? a - 2 * kPi : -2 * kPi;
}

double loop_signed_area(const SequenceLoop& loop) {
  double twice = 0;
  for (const ProfileCurve& c : loop.curves) {
    switch (c.kind) {
      case SequenceCurveKind::Line: twice += cross(c.start, c.end); break;
      case SequenceCurveKind::Arc:
        twice += cross(c.center, c.end - c.start) + c.radius * c.radius * arc_sweep(c);
        break;
      case SequenceCurveKind::Circle:
        twice += (c.clockwise ? -2.0 : 2.0) * kPi * c.radius * c.radius;
        break;
    }
  }
  return 0.5 * twice;
}

void reverse_loop(SequenceLoop& loop) {
  std::reverse(loop.curves.begin(), loop.curves.end());
  for (ProfileCurve& c : loop.curves) flip(c);
  loop.signed_area = -loop.signed_area;
}

Expected<SequenceLoop> chain_loop(std::vector<ProfileCurve> curves, double tolerance, const std::string& what) {
  auto fail = [&](const std::string& m) { return Error(ErrorKind::Format, what + ": " + m); };
  std::vector<ProfileCurve> in;
  for (ProfileCurve& c : curves) {
    if (c.kind == SequenceCurveKind::Circle) {
      if (!(c.radius > tolerance) || !std::isfinite(c.radius))
        return fail(curve_label(c) + " has radius " + std::to_string(c.radius) + " (must be positive)");
    } else if (norm(c.end - c.start) <= tolerance) {
      if (c.kind == SequenceCurveKind::Line) continue;  // a zero-length line: nothing to build
      return fail(curve_label(c) + " starts and ends at the same point " + fmt_pt(c.start));
    }
    in.push_back(std::move(c));
  }
  if (in.empty()) return fail("the loop has no curves");
  SequenceLoop loop;
  bool has_circle = false;
  for (const ProfileCurve& c : in) has_circle = has_circle || c.kind == SequenceCurveKind::Circle;
  if (has_circle) {
    if (in.size() != 1) return fail("a circle shares its loop with " + std::to_string(in.size() - 1) + " other curves");
    loop.curves = std::move(in);
    loop.signed_area = loop_signed_area(loop);
    return loop;
  }

  std::vector<bool> used(in.size(), false);
  loop.curves.push_back(in[0]);
  used[0] = true;
  for (size_t step = 1; step < in.size(); ++step) {
    const Vec2d tail = loop.curves.back().end;
    size_t best = in.size();
    bool best_flip = false;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < in.size(); ++j) {
      if (used[j]) continue;
      const double ds = norm(in[j].start - tail), de = norm(in[j].end - tail);
      if (ds < best_d) { best_d = ds; best = j; best_flip = false; }
      if (de < best_d) { best_d = de; best = j; best_flip = true; }
    }
    if (best == in.size() || best_d > tolerance)
      return fail("the chain of curves breaks at " + fmt_pt(tail) + " after " + curve_label(loop.curves.back()) +
                  " (nearest unused end point " + std::to_string(best_d) + " away, tolerance " + std::to_string(tolerance) + ")");
    ProfileCurve next = in[best];
    if (best_flip) flip(next);
    used[best] = true;
    loop.curves.push_back(std::move(next));
  }
  const double gap = norm(loop.curves.back().end - loop.curves.front().start);
  if (gap > tolerance)
    return fail("the loop does not close: its last end point " + fmt_pt(loop.curves.back().end) + " is " +
                std::to_string(gap) + " from its start " + fmt_pt(loop.curves.front().start));
  // Snap each junction to one point, then refit each arc's circle through its three points.
  const size_t n = loop.curves.size();
  for (size_t i = 0; i < n; ++i) {
    ProfileCurve& a = loop.curves[i];
    ProfileCurve& b = loop.curves[(i + 1) % n];
    const Vec2d p = (a.end + b.start) * 0.5;
    a.end = p;
    b.start = p;
  }
  for (ProfileCurve& c : loop.curves) {
    if (c.kind != SequenceCurveKind::Arc) continue;
    Vec2d centre;
    if (!circumcentre(c.start, c.mid, c.end, centre))
      return fail(curve_label(c) + ": its start, middle and end points are collinear");
    c.center = centre;
    c.radius = norm(c.start - centre);
  }
  loop.signed_area = loop_signed_area(loop);
  if (!(std::abs(loop.signed_area) > tolerance * tolerance))
    return fail("the loop of " + std::to_string(n) + " curves encloses no area");
  return loop;
}

std::vector<Vec2d> loop_polygon(const SequenceLoop& loop, int segments_per_turn) {
  std::vector<Vec2d> out;
  const int per_turn = std::max(8, segments_per_turn);
  for (const ProfileCurve& c : loop.curves) {
    if (c.kind == SequenceCurveKind::Line) {
      out.push_back(c.start);
      continue;
    }
    double a0 = 0, sweep = 2 * kPi;
    if (c.kind == SequenceCurveKind::Arc) {
      const Vec2d s = c.start - c.center;
      a0 = std::atan2(s.y, s.x);
      sweep = arc_sweep(c);
    } else if (c.clockwise) {
      sweep = -sweep;
    }
    const int n = std::max(2, int(std::ceil(std::abs(sweep) / (2 * kPi) * per_turn)));
    for (int i = 0; i < n; ++i) {
      const double t = a0 + sweep * double(i) / n;
      out.push_back(c.center + Vec2d{std::cos(t), std::sin(t)} * c.radius);
    }
  }
  return out;
}

Status arrange_profile(SequenceProfile& profile, double tolerance) {
  const std::string what = "profile '" + profile.profile_id + "' of sketch '" + profile.sketch_id + "'";
  if (profile.loops.empty()) return Error(ErrorKind::Format, what + ": has no loops");
  size_t outer = 0;
  for (size_t i = 1; i < profile.loops.size(); ++i)
    if (std::abs(profile.loops[i].signed_area) > std::abs(profile.loops[outer].signed_area)) outer = i;
  std::swap(profile.loops[0], profile.loops[outer]);
  if (profile.loops[0].signed_area < 0) reverse_loop(profile.loops[0]);
  for (size_t i = 1; i < profile.loops.size(); ++i)
    if (profile.loops[i].signed_area > 0) reverse_loop(profile.loops[i]);
  if (profile.loops.size() == 1) return {};

  const std::vector<Vec2d> poly = loop_polygon(profile.loops[0]);
  Box3d box;
  for (const Vec2d& p : poly) box.add({p.x, p.y, 0});
  // Chord error of the sampled arcs is about 0.0012 r: allow for it.
  const double tol = std::max(tolerance, 0.002 * norm(box.size()));
  for (size_t i = 1; i < profile.loops.size(); ++i) {
    for (const Vec2d& p : loop_polygon(profile.loops[i])) {
      if (winding(poly, p) != 0) continue;
      double d = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < poly.size(); ++k) d = std::min(d, segment_distance(p, poly[k], poly[(k + 1) % poly.size()]));
      if (d > tol)
        return Error(ErrorKind::Format, what + ": loop " + std::to_string(i) + " (area " +
                                            std::to_string(std::abs(profile.loops[i].signed_area)) +
                                            ") is not inside the outer loop: its point " + fmt_pt(p) + " lies outside");
    }
  }
  return {};
}

}  // namespace prismcad
