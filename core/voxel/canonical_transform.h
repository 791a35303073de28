#pragma once
// CanonicalTransform: the map between the canonical frame the network works in and the input's own
// (world) frame.
//
// Canonical frame: a res³ grid (res = 64) in voxel units, origin (0, 0, 0), spacing 1, covering
// [0, res]³; the part is centred with the longest side of its bounding box spanning res - 2 * margin
// voxels. A point maps as  x_world = offset + rotation * (scale * x_canonical)  (scale = world units
// per canonical voxel), and a distance as  d_world = scale * d_canonical. Signed distances scale the
// same way.
//
// rotation is the identity unless the input was aligned into its principal frame before voxelizing
// (core/align, core/input/load_input.h): then it turns the aligned frame back into the input's pose.
// It is a proper rotation (orthonormal, determinant +1); the map is a similarity either way.

#include <cmath>

#include "core/common/mat3.h"
#include "core/common/vec.h"

namespace prismcad {

struct CanonicalTransform {
  Vec3d offset{0, 0, 0};  ///< world position of the canonical origin
  double scale = 1.0;     ///< world units per canonical voxel (> 0)
  Mat3d rotation;         ///< canonical directions -> world directions (identity unless aligned)

  /// True when the rotation is exactly the identity (the map is a uniform scale plus a translation).
  bool axis_aligned() const { return rotation == Mat3d::identity(); }

  /// Canonical point -> world point.
  Vec3d to_world(const Vec3d& c) const { return offset + rotation * (c * scale); }
  /// World point -> canonical point.
  Vec3d to_canonical(const Vec3d& w) const { return rotation.transposed() * (w - offset) / scale; }
  /// Canonical direction -> world direction (unit stays unit).
  Vec3d direction_to_world(const Vec3d& d) const { return rotation * d; }
  /// Canonical length or signed distance -> world.
  double distance_to_world(double d) const { return d * scale; }
  /// World length or signed distance -> canonical.
  double distance_to_canonical(double d) const { return d / scale; }

  /// The transform that maps world to canonical, written in the same form (x' = offset' + R' (scale' x)).
  CanonicalTransform inverse() const {
    const Mat3d rt = rotation.transposed();
    return {rt * offset * (-1.0 / scale), 1.0 / scale, rt};
  }
  /// `this` after `inner`: x -> this.to_world(inner.to_world(x)).
  CanonicalTransform compose(const CanonicalTransform& inner) const {
    return {offset + rotation * (inner.offset * scale), scale * inner.scale, rotation * inner.rotation};
  }
  /// World box of a canonical box (the bounds of its 8 corners when rotated).
  Box3d to_world(const Box3d& c) const {
    Box3d b;
    if (c.empty()) return b;
    for (int k = 0; k < 8; ++k)
      b.add(to_world(Vec3d{(k & 1) ? c.hi.x : c.lo.x, (k & 2) ? c.hi.y : c.lo.y, (k & 4) ? c.hi.z : c.lo.z}));
    return b;
  }
};

}  // namespace prismcad
