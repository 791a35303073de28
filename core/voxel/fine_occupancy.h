#pragma once
// FineOccupancy: the input's inside at a resolution finer than the network's 64³ grid, in the same
// canonical frame (voxel units, the grid covers [0, 64]³). The network needs 64³; the stages that fit
// the model against the input (planes, profiles, sketches, refinement) need not, and with a fine
// input a plane can sit where the part's face is instead of on the nearest voxel boundary.
//
// Cells: n per axis (a multiple of 64: 128, 256, 512), each 64 / n canonical voxels wide; cell
// (i, j, k) covers [i, i + 1] x [j, j + 1] x [k, k + 1] * cell() and is inside when its centre is.
// Bits are packed along z: bit (k % 64) of word ((i * n + j) * (n / 64) + k / 64) is cell (i, j, k),
// so a z column is n / 64 consecutive words (the layout of the 64³ ModelVoxelizer, n / 64 times).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/bit_count.h"

namespace prismcad {

/// A planar face of the input's exact surface normal to a canonical axis (core/mesh/fine_voxelize.h
/// axis_faces): the triangles of a mesh or STEP tessellation whose normal lies along the axis, grouped
/// by their position on it.
struct AxisFace {
  double at = 0;    ///< position along the axis, canonical voxels (area-weighted over its triangles)
  int sign = 1;     ///< the outward normal's direction along the axis: +1 or -1
  double area = 0;  ///< canonical voxels²
};

/// A cylindrical face of the input's exact surface whose axis is a canonical axis (core/mesh/
/// axis_cylinders.h): the triangles of a mesh or STEP tessellation that run along the axis and whose
/// edges, seen along it, lie on one circle (a hole, a boss, a round corner).
struct AxisCylinder {
  double a = 0, b = 0;  ///< the axis's position: the two other canonical coordinates, in increasing axis order
  double radius = 0;    ///< canonical voxels
  int sign = 1;         ///< +1 convex (the outward normals point away from the axis: material inside), -1 concave
  double lo = 0, hi = 0;  ///< extent along the axis, canonical voxels
  double turn = 0;      ///< the angle its triangles cover about the axis, radians (2 pi: a full cylinder)
  double area = 0;      ///< canonical voxels²
};

struct FineOccupancy {
  int n = 0;                   ///< cells per axis (0: no fine input); a multiple of 64
  std::vector<uint64_t> bits;  ///< n² columns of n / 64 words (see above)
  /// True when the 64³ grid beside it was made from these cells (a thin part, fine_grid.h
  /// thin_part_grid): that grid then says nothing the cells do not, and its SDF is not the part's.
  bool made_grid = false;
  /// The exact surface's faces normal to canonical axis 0, 1, 2, sorted by position (meshes and STEP;
  /// empty for grids): where a cell boundary says only "within this cell", they say where the face is.
  std::array<std::vector<AxisFace>, 3> faces;
  /// The surface's cylindrical faces along canonical axis 0, 1, 2: exact for meshes and STEP (their
  /// tessellation), to a few hundredths of a voxel for a 64³ canonical grid (fine_from_sdf,
  /// sdf_cylinders.h), none for a grid in its own frame: where the cells say a round edge is within a
  /// cell, they give its centre and radius.
  std::array<std::vector<AxisCylinder>, 3> cylinders;
  /// True when `cylinders` were measured on a grid's distances (sdf_cylinders.h), not taken from a
  /// tessellation: a few hundredths of a voxel off, so the fine refinement moves a fitted arc onto one
  /// only where that does not lower the fine IoU.
  bool cylinders_measured = false;

  FineOccupancy() = default;
  explicit FineOccupancy(int cells) : n(cells), bits(size_t(cells) * size_t(cells) * size_t(cells / 64), 0) {}

  bool empty() const { return n == 0; }
  int words_per_column() const { return n / 64; }
  double cell() const { return 64.0 / double(n); }  ///< cell size, canonical voxels
  size_t word(int i, int j, int k) const { return (size_t(i) * size_t(n) + size_t(j)) * size_t(n / 64) + size_t(k / 64); }
  bool at(int i, int j, int k) const { return (bits[word(i, j, k)] >> (k % 64)) & 1u; }
  void set(int i, int j, int k, bool inside = true) {
    const uint64_t b = uint64_t(1) << (k % 64);
    if (inside)
      bits[word(i, j, k)] |= b;
    else
      bits[word(i, j, k)] &= ~b;
  }
  /// Cells inside.
  long count() const { return count_bits(bits.data(), bits.size()); }
};

}  // namespace prismcad
