#pragma once
// TriangleBvh: a bounding volume hierarchy over the triangles of a TriMesh, for the two queries that
// voxelization needs:
//   - closest point: exact Euclidean distance from a point to the nearest triangle (branch and bound,
//     children visited nearest first, an optional upper bound and hint triangle from a neighbouring
//     query to prune early);
//   - generalized winding number (Jacobson et al. 2013) evaluated hierarchically (Barill et al. 2018)
//     with a first-order (dipole) far-field expansion per node: ~1 inside a closed outward mesh, ~0
//     outside, and a graceful in-between value near holes.
// The tree is built once (median split on the longest centroid axis, leaves of at most `leaf_size`
// triangles) and is immutable afterwards, so queries are thread-safe. Coordinates are the mesh's.

#include <cstdint>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace prismcad {

struct TriangleBvhOptions {
  int leaf_size = 4;         ///< maximum triangles per leaf
  double winding_beta = 2.0; ///< far-field use when distance to a node's centre > beta * its radius
};

class TriangleBvh {
 public:
  TriangleBvh() = default;
  explicit TriangleBvh(const TriMesh& mesh, const TriangleBvhOptions& opts = {});

  struct Closest {
    double distance2 = 0;  ///< squared distance to the nearest triangle
    int triangle = -1;     ///< index into the mesh's triangles (-1 when none within the bound)
    Vec3d point;           ///< nearest point on that triangle
  };

  /// Nearest triangle to `q`. Only triangles closer than sqrt(bound2) are considered (pass +inf for
  /// no bound); `hint` (a triangle index or -1) is tested first to tighten the bound.
  Closest closest(const Vec3d& q, double bound2, int hint = -1) const;

  /// Generalized winding number at `q` (hierarchical, dipole far field; exact near the surface).
  double winding_number(const Vec3d& q) const;

  /// Exact generalized winding number by summing every triangle's solid angle (reference, O(n)).
  double winding_number_exact(const Vec3d& q) const;

  size_t triangle_count() const { return tris_.size(); }
  size_t node_count() const { return nodes_.size(); }
  /// Bounds of every leaf (a cover of the mesh by small boxes).
  std::vector<Box3d> leaf_bounds() const;
  bool empty() const { return tris_.empty(); }

 private:
  struct Tri {
    Vec3d a, b, c;
    Vec3d n;  ///< unit normal (zero for a degenerate triangle): plane distance rejects early
    int id;   ///< index in the source mesh
  };
  struct Node {
    Vec3d lo, hi;          ///< bounds
    Vec3d normal_sum;      ///< sum over triangles of area * unit normal (= half the cross products)
    Vec3d centre;          ///< area-weighted centroid
    double radius = 0;     ///< max distance from centre to the node's bounds corners
    int first = 0, count = 0;  ///< leaf: triangle range in tris_
    int left = -1, right = -1; ///< inner: children (left = this + 1)
  };
  /// Traversal copy of a node's bounds and links, one cache line, for the closest-point query.
  struct alignas(64) Box {
    double lo[3], hi[3];
    int left, right, first, count;
  };
  int build(int first, int count, int depth);
  std::vector<Tri> tris_;
  std::vector<Box> boxes_;
  std::vector<int> leaf_of_tri_;  ///< mesh triangle id -> position in tris_
  std::vector<Node> nodes_;
  TriangleBvhOptions opts_;
};

/// Squared distance from `q` to triangle (a, b, c) and the nearest point (Ericson, Real-Time
/// Collision Detection, 5.1.5); handles degenerate triangles.
double point_triangle_distance2(const Vec3d& q, const Vec3d& a, const Vec3d& b, const Vec3d& c, Vec3d* nearest);

/// Signed solid angle of triangle (a, b, c) seen from `q` (Van Oosterom & Strackee), divided by 4π:
/// positive when q is on the side opposite to the triangle's normal (behind an outward face).
double triangle_winding(const Vec3d& q, const Vec3d& a, const Vec3d& b, const Vec3d& c);

}  // namespace prismcad
