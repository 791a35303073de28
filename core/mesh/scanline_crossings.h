#pragma once
// The watertight ray/triangle crossings that voxelize.cpp and fine_voxelize.cpp share: for every
// scanline along one axis through the sample centres of a frame, where it crosses the mesh. Each
// ray/triangle test evaluates the 2D edge functions with the edge's endpoints in a canonical order
// and breaks exact zeros by a fixed symbolic perturbation of the ray, so a ray through a shared edge
// or vertex of a closed mesh counts exactly one crossing (see voxelize.h).

#include <vector>

#include "core/mesh/tri_mesh.h"
#include "core/mesh/voxelize.h"

namespace prismcad::detail {

/// Per column (iu, iv) of the scanlines along `axis` (u = axis + 1, v = axis + 2, modulo 3; column
/// index iu * dims[v] + iv), the coordinates along `axis` (frame units) where the line through the
/// sample centres crosses a triangle, unsorted.
void scanline_crossings(const TriMesh& mesh, const VoxelFrame& frame, int axis, std::vector<std::vector<double>>& cols);

}  // namespace prismcad::detail
