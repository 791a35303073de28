#pragma once
// The cylindrical faces of a triangle mesh whose axis is a coordinate axis (FineOccupancy::cylinders).
//
// A triangle whose normal is perpendicular to an axis runs along it: seen along the axis it is a
// segment with a normal. A tessellated cylinder along the axis is a chain of such segments whose ends
// meet and whose normals turn one way; its vertices lie on the cylinder, so the circle through three
// consecutive ends is the cylinder's. Segments meeting at an end where the normal turns by a small
// angle (`min_turn_deg` to `max_turn_deg`) form a joint with the circle through their three ends;
// consecutive joints on one circle (centre and radius within `agree` of the radius) are one cylinder,
// whose circle is then fitted to all its segments' ends (least squares) and kept when every end lies
// within `max_residual` of the radius (plus 1e-4 voxel) of it and it covers at least `min_turn`.
// Pieces on one circle (a face split by another feature) are merged, their angles added. Exact for a
// STEP tessellation and for a mesh whose vertices lie on its cylinders.

#include <array>
#include <vector>

#include "core/mesh/tri_mesh.h"
#include "core/voxel/fine_occupancy.h"

namespace prismcad {

struct AxisCylinderOptions {
  double max_tilt_deg = 1.0;   ///< a triangle's normal within this of perpendicular to the axis
  double min_turn_deg = 0.5;   ///< at a joint the normal turns at least this much (less: a plane)
  double max_turn_deg = 40.0;  ///< and at most this much (more: an edge; an octagon turns 45 degrees a corner)
  double agree = 0.02;         ///< joints on one circle: centres and radii within this share of the radius
  double max_residual = 0.01;  ///< every end within this share of the radius of the fitted circle
  double min_turn = 0.35;      ///< radians: a cylinder covers at least this angle (about 20 degrees)
};

/// The cylinders of `canonical_mesh` (canonical voxels) along each axis (see above). The sign is the
/// triangles' winding, turned over for the whole mesh when its signed volume is negative.
std::array<std::vector<AxisCylinder>, 3> axis_cylinders(const TriMesh& canonical_mesh, const AxisCylinderOptions& opt = {});

}  // namespace prismcad
