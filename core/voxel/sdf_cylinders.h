#pragma once
// The cylindrical faces along the coordinate axes of a signed distance grid (FineOccupancy::cylinders
// for grid inputs: a rounded voxel model, a level set). A mesh or STEP input gives them exactly from
// its tessellation (core/mesh/axis_cylinders.h); a grid holds its surface only as sampled distances,
// which the redistance (rounding.h) keeps to a few hundredths of a voxel on a cylinder of a few
// voxels' radius. The stages that put arcs on the input's cylinders (fine_refine.h, hole_features.h,
// corner_fillets.h, polygon_sketch.h) use these as they use a mesh's.
//
// Method, per axis:
//  1. Each slice of samples across the axis is contoured at zero (marching squares, crossings
//     interpolated linearly on the sample edges, saddles split by the cell's mean), the contours
//     oriented with the inside on their left.
//  2. A contour point counts where the surface there runs along the axis: the grid's gradient (central
//     differences) is within max_tilt_deg of perpendicular to it. Elsewhere (the round rim of a hole in
//     a rounded grid, a cap) the contour is the slice of a blend, not of a cylinder.
//  3. Runs: from each point, the circle through its seed_points neighbours, grown point by point both
//     ways (one point that does not fit may be stepped over) while every point stays within
//     max_residual of the refitted circle and its normal (the gradient in the slice) within
//     max_normal_deg of the circle's radius, all pointing one way (a large circle can pass within a
//     tenth of a voxel of the points round a corner; its normals cannot). Its end points whose normal
//     lies more than trim_normal_deg off the radius are then dropped (a tangent edge stays within the
//     residual for a while; its normal leaves the radius at once). A run is kept when its radius lies
//     in [min_radius, max_radius], it covers min_turn, and it bends: its sagitta (the largest distance
//     of its points from their chord) is at least min_sagitta (a straight run fits a huge circle).
//     Convex (the centre on the inside: sign +1) or concave (-1) by the way it turns. Of runs that
//     share points the longest is kept.
//  4. Runs of one sign whose centres and radii agree (within agree of the radius, at least
//     agree_voxels) on at least min_slices slices are one cylinder; its circle is fitted to all their
//     points, its extent along the axis spans the slices (half a sample beyond each), its turn is the
//     union of their angles about the fitted centre, its area radius x turn x extent.
//  5. The rounding radius. An opening by r (the paper's rounding) makes every convex edge along an
//     axis a convex arc of radius r; a designer's fillets of radius r or less are then gone from the
//     input and cannot be told from them. The rounding radius is the smallest radius that at least
//     rounding_corners convex corner arcs (turn at most corner_turn) share within 20 %, found along at
//     least two axes: a prismatic design rounds the edges along its extrusions only, the rounding
//     every edge, the cap edges too.
//  6. Dropped: convex cylinders up to rounding_share of the rounding radius that are not full (a pin
//     stays), and every partial cylinder whose runs have under min_run_points points on average. A
//     short run cannot tell an arc from a blunt corner the rounding or the sampling made round: four
//     points round a hexagon's corner rounded by 1.6 fit a circle of radius 3 to within a tenth of a
//     voxel, their normals within 8°. Concave cylinders are never the rounding's (an opening leaves
//     concave edges sharp).
// Cost: linear in the samples plus the contour points; 12.6 ms for a rounded 64³ grid, three axes
// (tests/bench/bench_voxel.cpp).

#include <array>
#include <vector>

#include "core/voxel/fine_occupancy.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct SdfCylinderOptions {
  double max_tilt_deg = 8.0;    ///< a contour point's surface normal within this of perpendicular to the axis
  int seed_points = 4;          ///< points a run starts from
  double max_residual = 0.12;   ///< voxels: every point of a run within this of its circle
  double max_normal_deg = 8.0;  ///< and its surface normal within this of the circle's radius, all one way
  double trim_normal_deg = 4.0; ///< a run's end points whose normal is farther than this off the radius are dropped
  double min_radius = 1.0;      ///< voxels: a grid does not resolve a round of under a voxel
  double max_radius = 40.0;     ///< voxels
  double min_turn = 0.35;       ///< radians a run covers (about 20 degrees)
  double min_sagitta = 0.15;    ///< voxels
  double agree = 0.06;          ///< runs on one cylinder: centres and radii within this share of the radius
  double agree_voxels = 0.25;   ///< and at least this many voxels
  int min_slices = 2;           ///< slices a cylinder is seen on
  int min_run_points = 6;       ///< step 6: a partial cylinder's runs have this many points on average
  bool drop_rounding = true;    ///< steps 5 and 6: the rounding radius, its arcs dropped
  int rounding_corners = 2;
  double corner_turn = 0.6 * 3.14159265358979323846;
  double rounding_share = 1.3;
};

/// The cylinders of `canonical_sdf` (voxel units, spacing 1: sample (i, j, k) at (i, j, k) + 0.5;
/// negative inside) along canonical axes 0, 1, 2 (see above). A grid without a surface gives none.
std::array<std::vector<AxisCylinder>, 3> sdf_cylinders(const Grid3f& canonical_sdf, const SdfCylinderOptions& opt = {});

}  // namespace prismcad
