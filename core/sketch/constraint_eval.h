#pragma once
// Residuals of sketch constraints, measured on the sketch's current geometry, independently of the
// solver: zero when a constraint holds. Used to check a solve, to name the constraints that fail, and by
// the tests ("every constraint holds numerically").
//
// Units: lengths for positional constraints (sketch units), degrees for Angle, and the sine of the
// angle between directions for Parallel / Perpendicular / Tangent (dimensionless).

#include <vector>

#include "core/sketch/sketch.h"

namespace prismcad {

/// Residual of one constraint (>= 0).
double constraint_residual(const Sketch& s, const Constraint& c);

/// Residual of every arc's implicit |end - centre| = |start - centre| (sketch units).
double arc_radius_residual(const Sketch& s, ArcId a);

/// Largest residual over all constraints and arcs, each relative to the sketch size for lengths.
/// `worst` receives the index of the worst constraint (-1 for an arc or when none).
double max_relative_residual(const Sketch& s, int* worst = nullptr);

/// Length scale of a sketch: the diagonal of its points' bounding box (1 when degenerate).
double sketch_size(const Sketch& s);

}  // namespace prismcad
