#pragma once
// Exact intersection tests between line segments and circular arcs, and the loop checks built on them:
// a loop must not cross or touch itself, loops of one profile must not cross or touch each other, and
// holes must lie inside the outer loop.
//
// "Exact" means analytic: segment/segment by solving the 2x2 system, segment/arc and arc/arc through the
// circle equations, then clipping to the segment's parameter range and the arc's angular range. A
// tolerance (same units as the geometry) decides contact, so touching counts as intersecting.

#include <string>
#include <vector>

#include "core/sketch/geometry.h"

namespace prismcad {

/// Points where two curves meet, within `tol` (a touching contact gives one point; overlapping
/// collinear segments or coincident arcs give the ends of the overlap).
std::vector<Vec2d> curve_intersections(const Curve2& a, const Curve2& b, double tol);

/// Exact minimum distance between two curves (0 when they intersect).
double curve_distance(const Curve2& a, const Curve2& b);

/// True when two curves of the same loop meet anywhere other than at the junctions they share in
/// the loop. `adjacent_ends`: the shared junction points to ignore.
bool curves_meet_except(const Curve2& a, const Curve2& b, const std::vector<Vec2d>& shared, double tol);

/// True when the loop crosses or touches itself anywhere but at its own junctions.
bool loop_self_intersects(const Loop2& loop, double tol);

/// True when two loops come within `tol` of each other.
bool loops_touch(const Loop2& a, const Loop2& b, double tol);

struct ProfileCheckOptions {
  double intersection_tolerance = 1e-6;  ///< relative to the profile's bounding-box diagonal
  double touch_tolerance = 1e-3;         ///< loops closer than this (relative) count as touching
};

/// Checks a profile: no loop self-intersects, no two loops touch, every hole lies inside the outer loop
/// and no hole lies inside another. Error (Geometry) says which check failed and where.
Status check_profile(const Profile& p, const ProfileCheckOptions& opt = {});

}  // namespace prismcad
