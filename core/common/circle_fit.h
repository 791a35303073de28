#pragma once
// Circles through points in the plane: the circle through three points, and the least-squares circle
// of many (the cylinders of a mesh, core/mesh/axis_cylinders.h, and of a signed distance grid,
// core/voxel/sdf_cylinders.h).

#include <vector>

#include "core/common/vec.h"

namespace prismcad {

struct FittedCircle {
  Vec2d centre{0, 0};
  double radius = 0;
  bool ok = false;  ///< false: no circle (collinear or too few points, a singular fit)
};

/// The circle through a, b and c (not ok when they are collinear).
FittedCircle circle_through(Vec2d a, Vec2d b, Vec2d c);

/// Least-squares circle through `pts`: the algebraic fit (x² + y² + D x + E y + F = 0, centred on the
/// points' mean), then `steps` Gauss-Newton steps on the geometric distances. Returns `start` when
/// there are fewer than 3 points or a fit fails.
FittedCircle fit_circle(const std::vector<Vec2d>& pts, FittedCircle start = {}, int steps = 5);

/// The largest distance of a point of `pts` from the circle (0 for no points).
double max_circle_residual(const std::vector<Vec2d>& pts, const FittedCircle& c);

}  // namespace prismcad
