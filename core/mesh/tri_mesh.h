#pragma once
// TriMesh: an indexed triangle mesh, the common currency of mesh io, marching cubes, STEP
// tessellation, voxelization and rendering.
//
// Vertices are world positions (double precision, the units of the file or of the grid they came
// from). Triangles index `vertices` (0-based) counter-clockwise seen from outside, so the right-hand
// normal (v1 - v0) x (v2 - v0) points out of the solid and a closed, outward-oriented mesh has a
// positive signed volume.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/common/vec.h"

namespace prismcad {

struct TriMesh {
  std::vector<Vec3d> vertices;
  std::vector<std::array<int, 3>> triangles;

  size_t vertex_count() const { return vertices.size(); }
  size_t triangle_count() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
};

/// Axis-aligned bounds of the vertices that triangles use (all vertices if `used_only` is false).
Box3d mesh_bounds(const TriMesh& mesh, bool used_only = true);

/// Sum of the triangle areas (world units²).
double surface_area(const TriMesh& mesh);

/// Signed volume enclosed by the mesh (divergence theorem, world units³): positive for a closed mesh
/// whose triangles face outward, negative if they all face inward. Meaningless for an open mesh.
double signed_volume(const TriMesh& mesh);

/// Edge topology of a mesh, by vertex index (weld duplicate vertices first for STL-like input).
struct EdgeReport {
  size_t edges = 0;               ///< distinct undirected edges
  size_t boundary_edges = 0;      ///< used by exactly one triangle
  size_t non_manifold_edges = 0;  ///< used by three or more triangles
  size_t misoriented_edges = 0;   ///< used by two triangles that traverse it in the same direction
  size_t degenerate_triangles = 0;///< triangles with a repeated vertex index
  /// Non-manifold edges used by an odd number of triangles (3, 5, ...): a surface ends there. Edges
  /// used by 4, 6, ... triangles (solids touching along an edge) still bound a well-defined inside.
  size_t odd_non_manifold_edges = 0;
  /// Closed: every edge is shared by exactly two triangles with opposite orientation.
  bool closed() const {
    return edges > 0 && boundary_edges == 0 && non_manifold_edges == 0 && misoriented_edges == 0 &&
           degenerate_triangles == 0;
  }
  /// Watertight: every edge is used by an even number of triangles (closed up to non-manifold edges
  /// and orientation), so every ray crosses the surface an even number of times and the inside is
  /// well defined by parity.
  bool watertight() const { return edges > 0 && boundary_edges == 0 && odd_non_manifold_edges == 0; }
  std::string summary() const;  ///< e.g. "12 boundary edges, 0 non-manifold edges, ..."
};
EdgeReport edge_report(const TriMesh& mesh);
inline bool is_closed(const TriMesh& mesh) { return edge_report(mesh).closed(); }

/// Merges vertices closer than `tolerance` (world units; 0 merges exact duplicates only), remaps the
/// triangles, drops vertices no triangle uses and triangles that collapse to a repeated index.
/// Returns the number of vertices removed. STL files store each triangle's corners separately, so
/// weld after reading them before checking closedness.
size_t weld_vertices(TriMesh& mesh, double tolerance = 0.0);

/// For display: duplicates each vertex shared by triangles whose normals differ by more than
/// `crease_degrees`, so that vertex normals (area-weighted over the triangles of one copy) stay flat
/// on planar faces and sharp along a solid's edges, while curved faces stay smooth. `source`, when
/// given, receives the original index of every vertex of the result (per-vertex data follows it).
TriMesh split_creases(const TriMesh& mesh, double crease_degrees = 30.0, std::vector<int>* source = nullptr);

/// Triangles that repeat an earlier one: the same three corner positions in the same cyclic order
/// (a surface or a body written twice). Ascending indices of the later copies. A triangle and its
/// reverse are not repeats (two solids sharing a face).
std::vector<size_t> duplicate_triangles(const TriMesh& mesh);

/// Removes the triangles at `sorted_indices` (ascending), keeping the order of the others.
void remove_triangles(TriMesh& mesh, const std::vector<size_t>& sorted_indices);

/// Reverses the orientation of every triangle.
void flip_orientation(TriMesh& mesh);

/// Appends `b` to `a` (indices shifted).
void append_mesh(TriMesh& a, const TriMesh& b);

}  // namespace prismcad
