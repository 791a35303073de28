#pragma once
// Profile geometry: the evaluated curves of a sketch's closed loops, independent of constraints and of
// the solver. This is what the rasteriser, the intersection tests, the variations asset and the CAD
// stage consume.
//
// A Profile is a list of loops; loops[0] is the outer loop, oriented counter-clockwise, the others are
// holes, oriented clockwise. Each loop is a head-to-tail chain of curves (the end of curve i is the start
// of curve i+1, and the last ends where the first starts), or one full circle.
// Arcs are stored as centre, radius, start angle and signed sweep (radians; positive is
// counter-clockwise) in traversal order.

#include <vector>

#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/sketch/sketch.h"

namespace prismcad {

/// Kind of an evaluated curve. Written to files (variations asset): values are fixed.
enum class CurveKind : int { Line = 1, Arc = 2, Circle = 3 };

struct Curve2 {
  CurveKind kind = CurveKind::Line;
  Vec2d a, b;          ///< line: endpoints in traversal order (unused for arcs and circles)
  Vec2d center;        ///< arc, circle
  double radius = 0;   ///< arc, circle
  double angle0 = 0;   ///< arc: start angle, radians (circle: 0)
  double sweep = 0;    ///< arc: signed sweep, radians (circle: +-2 pi)

  static Curve2 line(Vec2d a, Vec2d b);
  static Curve2 arc(Vec2d center, double radius, double angle0, double sweep);
  static Curve2 circle(Vec2d center, double radius, bool ccw = true);

  Vec2d start() const;
  Vec2d end() const;
  /// Point at t in [0, 1] along the traversal.
  Vec2d at(double t) const;
  /// Unit tangent at t in the traversal direction.
  Vec2d tangent(double t) const;
  double length() const;
  /// The same curve traversed backwards.
  Curve2 reversed() const;
};

using Loop2 = std::vector<Curve2>;

struct Box2d {
  Vec2d lo{1e300, 1e300}, hi{-1e300, -1e300};
  bool empty() const { return lo.x > hi.x || lo.y > hi.y; }
  void add(Vec2d p);
  void add(const Box2d& b);
  Vec2d size() const { return hi - lo; }
  Vec2d center() const { return (lo + hi) * 0.5; }
};

struct Profile {
  std::vector<Loop2> loops;  ///< loops[0] outer (CCW), then holes (CW)
};

/// Evaluates the loops of a sketch (after solving) into a Profile: chains each loop head to tail
/// (choosing each curve's direction from its shared points), orients the outer loop CCW and holes CW.
/// Error (Geometry) names the sketch and loop when a loop does not close or has a degenerate curve.
Expected<Profile> sketch_profile(const Sketch& sketch);

/// True when p lies on the arc's angular range (p need not be on the circle): compares its angle
/// about the centre with [angle0, angle0 + sweep].
bool angle_in_arc(const Curve2& arc, Vec2d p, double eps = 1e-12);

Box2d curve_bounds(const Curve2& c);
Box2d profile_bounds(const Profile& p);
/// Signed area enclosed by a loop (positive for CCW).
double loop_signed_area(const Loop2& loop);
/// Area of the region: outer minus holes (absolute values).
double profile_area(const Profile& p);
/// Even-odd inside test over all loops (outer and holes).
bool point_in_profile(const Profile& p, Vec2d q);
/// Exact distance from q to a curve and to the nearest curve of the profile.
double point_curve_distance(Vec2d q, const Curve2& c);
double profile_distance(const Profile& p, Vec2d q);
/// Polylines of each loop (closed: first point not repeated), arcs flattened so that no chord is
/// further than `chord_tolerance` (same units as the profile) from its arc.
std::vector<std::vector<Vec2d>> flatten_profile(const Profile& p, double chord_tolerance);
std::vector<Vec2d> flatten_curve(const Curve2& c, double chord_tolerance, bool include_end);
/// x' = offset + scale * x applied to every curve (scale > 0).
Profile transform_profile(const Profile& p, Vec2d offset, double scale);
Curve2 transform_curve(const Curve2& c, Vec2d offset, double scale);

}  // namespace prismcad
