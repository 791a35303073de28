#pragma once
// The fine input from a triangle mesh (a mesh file or a tessellated STEP / DeepCAD solid): the inside
// of the mesh on an n³ FineOccupancy (core/voxel/fine_occupancy.h) in the 64³ canonical frame, where
// `canonical_to_world` maps canonical voxels to the mesh's coordinates (core/voxel/canonical_transform.h;
// it may rotate, as for an aligned input). Occupancy only: no distance pass.
//
// Inside by the rules of core/mesh/voxelize.h, at the fine cells' centres: triangles repeating another
// are dropped first; the scanline along z through each column of cell centres is crossed with the
// watertight ray/triangle test (scanline_crossings.h), and the cells between the first and second
// crossing, third and fourth, ... are inside. A column whose scanline crosses the surface an odd number
// of times has passed through a crack: its cells are decided by the scanlines along x and y through
// them (both must be even and agree), and what is left by the generalized winding number (> 0.5).
// Walls thinner than a cell (FineVoxelizeOptions::thin_walls, on by default): a scanline segment inside
// the mesh (between two crossings, along any of the three axes) that holds no cell centre marks the
// cell holding its midpoint, so a wall thinner than a cell keeps one cell instead of vanishing (a sheet
// 0.003 voxels thick still has cells); that is the only place where a cell may be inside without its
// centre being, within a cell of the surface. Cost: three scanline passes (one without thin_walls, for
// a watertight mesh; the other two only for the cells of cracked columns then).

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/fine_occupancy.h"

namespace prismcad {

struct FineVoxelizeOptions {
  bool faces = true;             ///< also collect the surface's axis faces and cylinders (FineOccupancy::faces, cylinders)
  bool winding_fallback = true;  ///< decide cells no scanline decides by winding number (else: outside)
  double winding_beta = 2.0;     ///< far-field accuracy of the hierarchical winding number
  bool thin_walls = true;        ///< a wall thinner than a cell keeps one cell (see above)
};

struct FineVoxelizeResult {
  FineOccupancy fine;
  size_t duplicate_triangles = 0;  ///< triangles repeating another (same corners and orientation), ignored
  size_t odd_columns = 0;          ///< z columns that crossed the surface an odd number of times (cracks)
  size_t winding_cells = 0;        ///< cells whose inside came from the winding number
  size_t thin_wall_cells = 0;      ///< cells inside for a wall thinner than a cell (thin_walls)
  std::vector<std::string> warnings;  ///< one per problem found (cracks, repeats, nothing inside)
};

/// The mesh's inside on n³ cells of the canonical frame (see above). Errors (InvalidValue): n not a
/// multiple of 64 in [64, 1024], no triangles, an index out of range, a non-finite coordinate.
Expected<FineVoxelizeResult> fine_occupancy_from_mesh(const TriMesh& mesh, const CanonicalTransform& canonical_to_world, int n,
                                                      const FineVoxelizeOptions& options = {});

/// The planar faces of `canonical_mesh` (canonical voxels) normal to each axis: triangles whose unit
/// normal is within `max_tilt_deg` of the axis, sorted by their centroid's position along it and
/// grouped where consecutive ones of one normal direction lie within `merge` voxels; each group's
/// position is the area-weighted mean of its triangles'. The outward side is the triangles' winding,
/// turned over for the whole mesh when its signed volume is negative (an inside-out mesh). Degenerate
/// triangles are skipped.
std::array<std::vector<AxisFace>, 3> axis_faces(const TriMesh& canonical_mesh, double max_tilt_deg = 1.0, double merge = 0.02);

}  // namespace prismcad
