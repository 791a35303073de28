#pragma once
// CanonicalTransform: the map between the canonical frame the network works in and the input's own
// (world) frame.
//
// Canonical frame: a res³ grid (res = 64) in voxel units, origin (0, 0, 0), spacing 1, covering
// [0, res]³; the part is centred with the longest side of its bounding box spanning res - 2 * margin
// voxels. A point maps as  x_world = offset + scale * x_canonical  (scale = world units per canonical
// voxel), and a distance as  d_world = scale * d_canonical. Signed distances scale the same way.

#include "core/common/vec.h"

namespace prismcad {

struct CanonicalTransform {
  Vec3d offset{0, 0, 0};  ///< world position of the canonical origin
  double scale = 1.0;     ///< world units per canonical voxel (> 0)

  /// Canonical point -> world point.
  Vec3d to_world(const Vec3d& c) const { return offset + c * scale; }
  /// World point -> canonical point.
  Vec3d to_canonical(const Vec3d& w) const { return (w - offset) / scale; }
  /// Canonical length or signed distance -> world.
  double distance_to_world(double d) const { return d * scale; }
  /// World length or signed distance -> canonical.
  double distance_to_canonical(double d) const { return d / scale; }
  /// Directions are unchanged (the map is a uniform scale plus a translation).

  /// The transform that maps world to canonical, written in the same form (x' = offset' + scale' x).
  CanonicalTransform inverse() const { return {offset * (-1.0 / scale), 1.0 / scale}; }
  /// `this` after `inner`: x -> this.to_world(inner.to_world(x)).
  CanonicalTransform compose(const CanonicalTransform& inner) const {
    return {offset + inner.offset * scale, scale * inner.scale};
  }
  /// World box of a canonical box.
  Box3d to_world(const Box3d& c) const {
    Box3d b;
    if (c.empty()) return b;
    b.add(to_world(c.lo));
    b.add(to_world(c.hi));
    return b;
  }
};

}  // namespace prismcad
