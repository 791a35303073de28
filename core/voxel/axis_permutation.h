#pragma once
// Axis permutations with optional flips, for grids and points: the orientations in which a part is
// presented to the recipes (a recipe extrudes along its own z, the part may be extruded along any axis).
//
// Convention: OUTPUT AXIS a TAKES INPUT AXIS perm[a], reversed when flip[a]. For a grid,
//   out(o0, o1, o2) = in(idx)  with  idx[perm[a]] = flip[a] ? n_in[perm[a]] - 1 - o_a : o_a,
// so out.dim(a) = in.dim(perm[a]). The output keeps the input's box: its origin and spacing along a are
// the input's along perm[a], and a flip reflects within that extent. A point maps likewise,
//   q[a] = flip[a] ? lo[perm[a]] + hi[perm[a]] - p[perm[a]] : p[perm[a]],
// with [lo, hi] the input grid's bounds (for the canonical grid [0, 64]³, a flip is x -> 64 - x).
// Example: perm {2, 0, 1} makes the input's z the output's x (the input's x becomes the output's y).

#include <array>
#include <vector>

#include "core/common/vec.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct AxisPermutation {
  std::array<int, 3> perm{0, 1, 2};            ///< output axis a takes input axis perm[a]
  std::array<bool, 3> flip{false, false, false};  ///< output axis a runs backwards

  /// perm is a permutation of {0, 1, 2}.
  bool valid() const;
  bool is_identity() const;
  /// +1 for a rotation, -1 for a reflection (odd permutation parity times flips).
  int determinant() const;
  /// The permutation that undoes this one: inverse().apply(apply(g)) == g.
  AxisPermutation inverse() const;
  /// `this` applied after `first`.
  AxisPermutation after(const AxisPermutation& first) const;

  /// Point in the input frame (grid bounds `in_bounds`) -> output frame.
  Vec3d map_point(const Vec3d& p, const Box3d& in_bounds) const;
  /// Direction (a vector, not a point) -> output frame.
  Vec3d map_vector(const Vec3d& v) const;
  /// Bounds of the output grid given the input grid's bounds.
  Box3d map_bounds(const Box3d& in_bounds) const;

  bool operator==(const AxisPermutation& o) const { return perm == o.perm && flip == o.flip; }
};

/// The six pure permutations (no flips), identity first.
std::vector<AxisPermutation> all_axis_permutations();

/// Applies `p` to a grid (any value type); see the convention above.
template <typename T>
Grid3<T> permute_axes(const Grid3<T>& in, const AxisPermutation& p) {
  const std::array<int, 3> nin = in.dims();
  Grid3<T> out(nin[p.perm[0]], nin[p.perm[1]], nin[p.perm[2]]);
  out.set_origin({in.origin()[p.perm[0]], in.origin()[p.perm[1]], in.origin()[p.perm[2]]});
  out.set_spacing(Vec3d{in.spacing()[p.perm[0]], in.spacing()[p.perm[1]], in.spacing()[p.perm[2]]});
  int idx[3];
  for (int o0 = 0; o0 < out.nx(); ++o0)
    for (int o1 = 0; o1 < out.ny(); ++o1)
      for (int o2 = 0; o2 < out.nz(); ++o2) {
        const int o[3] = {o0, o1, o2};
        for (int a = 0; a < 3; ++a) idx[p.perm[a]] = p.flip[a] ? nin[p.perm[a]] - 1 - o[a] : o[a];
        out(o0, o1, o2) = in(idx[0], idx[1], idx[2]);
      }
  return out;
}

}  // namespace prismcad
