#pragma once
// Marching cubes: the iso-surface of a sampled scalar field (a signed distance grid) as a TriMesh,
// computed with VTK's flying edges (vtkFlyingEdges3D, a faster marching cubes variant).
//
// Frame: sample (i, j, k) of a Grid3 sits at its voxel centre, origin + (i + 0.5, j + 0.5, k + 0.5) *
// spacing, so the mesh comes out in the grid's WORLD frame (the units of origin and spacing). A surface
// that reaches the outermost samples is left open there (nothing is extrapolated beyond the centres).
// Orientation: triangles face from values below the iso value to values above it, i.e. outward for a
// signed distance field that is negative inside, so a closed result has a positive signed volume.

#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct MarchingCubesOptions {
  double iso = 0.0;                 ///< iso value, in the grid's value units (0 = the SDF's surface)
  bool drop_degenerate = true;      ///< remove zero-area triangles (samples exactly at the iso value)
};

/// Iso-surface of `grid` at `opts.iso`. Errors: an empty grid, a dimension below 2, non-finite values
/// (NaN, ±inf) that would corrupt the surface. A grid with no crossing gives an empty mesh (not an error).
Expected<TriMesh> marching_cubes(const Grid3f& grid, const MarchingCubesOptions& opts = {});

}  // namespace prismcad
