#pragma once
// Orientations: how a canonical input grid is turned into the recipe frame before it is encoded
// (core/recipe/recipe.cpp). Recipes put extrusion 0 along z and the second direction along x, but an input
// part can lie in any axis-aligned pose, so the network is run on several rotations of the input.
//
// An Orientation is a proper rotation (no mirror) that permutes and flips grid axes: recipe axis r is
// input axis src[r], reversed when flip[r]. On a grid of n voxels along that axis:
//   recipe(i0, i1, i2) = input(idx) with idx[src[r]] = flip[r] ? n - 1 - i_r : i_r,
// and in continuous canonical coordinates (voxel units, the grid covers [0, n]):
//   p_input[src[r]] = flip[r] ? n - p_recipe[r] : p_recipe[r].
// The 12 orientations: which input axis is recipe z (3) x its sign (2) x which of the other two is
// recipe x (2, not flipped); recipe y then follows from right-handedness. The paper's 3 (identity, 90°
// about x, 90° about y) are among them.
//
// The permutation is implemented here on Grid3/Grid2 directly (small, no dependency on core/voxel).

#include <array>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct Orientation {
  std::array<int, 3> src{0, 1, 2};           ///< recipe axis r reads input axis src[r]
  std::array<bool, 3> flip{false, false, false};  ///< reversed along recipe axis r
  /// Human-readable, e.g. "z=+y x=+x" (recipe z is the input's +y axis, recipe x its +x axis).
  std::string name() const;
  bool is_identity() const { return src == std::array<int, 3>{0, 1, 2} && !flip[0] && !flip[1] && !flip[2]; }
  bool operator==(const Orientation& o) const { return src == o.src && flip == o.flip; }
};

/// The 12 orientations, identity first. Order is fixed (index 0..11 is written to files).
const std::vector<Orientation>& all_orientations();
/// The 6 axis permutations (which input axis is recipe z, which is recipe x; z not reversed): the
/// orientations of all_orientations() with flip[2] false, in the same order.
std::vector<Orientation> permutation_orientations();
/// The paper's 3: identity, 90° about x (recipe z = input +y), 90° about y (recipe z = input -x).
std::vector<Orientation> paper_orientations();
/// Index of `o` in all_orientations(), or -1.
int orientation_index(const Orientation& o);
/// Parses the name() form; error names the text.
Expected<Orientation> parse_orientation(const std::string& name);
/// Determinant of the signed permutation (+1 for every orientation above).
int orientation_determinant(const Orientation& o);

/// Input grid -> recipe frame grid. Dims of the result: dims[r] = in.dim(src[r]); origin 0, spacing 1
/// (voxel units, canonical frame).
template <typename T>
Grid3<T> to_recipe_frame(const Grid3<T>& in, const Orientation& o);
/// Recipe frame grid -> input frame (the inverse of to_recipe_frame).
template <typename T>
Grid3<T> from_recipe_frame(const Grid3<T>& rec, const Orientation& o);

/// Maps a point in recipe-frame canonical coordinates to input-frame canonical coordinates (n = grid
/// size along each axis, 64) and back.
Vec3d recipe_point_to_input(const Vec3d& p, const Orientation& o, double n = 64);
Vec3d input_point_to_recipe(const Vec3d& p, const Orientation& o, double n = 64);
/// A direction (no translation): input_dir[src[r]] = (flip[r] ? -1 : 1) * recipe_dir[r].
Vec3d recipe_dir_to_input(const Vec3d& d, const Orientation& o);

extern template Grid3<float> to_recipe_frame(const Grid3<float>&, const Orientation&);
extern template Grid3<uint8_t> to_recipe_frame(const Grid3<uint8_t>&, const Orientation&);
extern template Grid3<float> from_recipe_frame(const Grid3<float>&, const Orientation&);
extern template Grid3<uint8_t> from_recipe_frame(const Grid3<uint8_t>&, const Orientation&);

}  // namespace prismcad
