#pragma once
// Grid3<T>: a dense 3D grid of samples with a world frame, and Grid2<T>, its 2D counterpart (profile
// images). These are the voxel models everything else works on.
//
// Layout: C order, axis 0 is x: value (i, j, k) is data[(i * ny + j) * nz + k], so a NumPy array or a
// torch tensor of shape [nx, ny, nz] maps onto it without a copy.
// Frame: voxel (i, j, k) covers [origin + (i, j, k) * spacing, origin + (i+1, j+1, k+1) * spacing]; its
// sample sits at the voxel centre, origin + (i + 0.5, j + 0.5, k + 0.5) * spacing. A bare .npy has
// origin 0 and spacing 1 (voxel units).
// Signed distance convention: negative inside, positive outside, zero on the surface, in world units
// (the units of origin and spacing). Occupancy grids (uint8) are non-zero inside.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/vec.h"

namespace prismcad {

template <typename T>
class Grid3 {
 public:
  Grid3() = default;
  Grid3(int nx, int ny, int nz, T fill = T{}) : dims_{nx, ny, nz}, data_(size_t(nx) * ny * nz, fill) {}

  int nx() const { return dims_[0]; }
  int ny() const { return dims_[1]; }
  int nz() const { return dims_[2]; }
  const std::array<int, 3>& dims() const { return dims_; }
  int dim(int axis) const { return dims_[axis]; }
  size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }

  size_t index(int i, int j, int k) const { return (size_t(i) * dims_[1] + j) * dims_[2] + k; }
  T& operator()(int i, int j, int k) { return data_[index(i, j, k)]; }
  const T& operator()(int i, int j, int k) const { return data_[index(i, j, k)]; }
  T& operator[](size_t idx) { return data_[idx]; }
  const T& operator[](size_t idx) const { return data_[idx]; }
  bool in_bounds(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims_[0] && j < dims_[1] && k < dims_[2];
  }

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::vector<T>& values() { return data_; }
  const std::vector<T>& values() const { return data_; }

  /// World position of the min corner of voxel (0, 0, 0).
  const Vec3d& origin() const { return origin_; }
  void set_origin(const Vec3d& o) { origin_ = o; }
  /// Edge lengths of one voxel along x, y, z, in world units.
  const Vec3d& spacing() const { return spacing_; }
  void set_spacing(const Vec3d& s) { spacing_ = s; }
  void set_spacing(double s) { spacing_ = {s, s, s}; }
  bool isotropic() const { return spacing_.x == spacing_.y && spacing_.y == spacing_.z; }

  /// World position of the centre of voxel (i, j, k).
  Vec3d voxel_center(int i, int j, int k) const {
    return {origin_.x + (i + 0.5) * spacing_.x, origin_.y + (j + 0.5) * spacing_.y,
            origin_.z + (k + 0.5) * spacing_.z};
  }
  /// World box covered by the grid.
  Box3d bounds() const {
    Box3d b;
    b.add(origin_);
    b.add({origin_.x + dims_[0] * spacing_.x, origin_.y + dims_[1] * spacing_.y, origin_.z + dims_[2] * spacing_.z});
    return b;
  }
  /// Copies dims, origin and spacing of `o`, with values of type T set to `fill`.
  template <typename U>
  static Grid3 like(const Grid3<U>& o, T fill = T{}) {
    Grid3 g(o.nx(), o.ny(), o.nz(), fill);
    g.set_origin(o.origin());
    g.set_spacing(o.spacing());
    return g;
  }

 private:
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<T> data_;
  Vec3d origin_{0, 0, 0};
  Vec3d spacing_{1, 1, 1};
};

using Grid3f = Grid3<float>;
using Grid3u8 = Grid3<uint8_t>;

/// A 2D grid of samples (a profile image). Row-major, axis 0 is u: value (i, j) is data[i * nv + j].
/// Pixel (i, j) covers [origin + (i, j) * spacing, origin + (i+1, j+1) * spacing].
template <typename T>
class Grid2 {
 public:
  Grid2() = default;
  Grid2(int nu, int nv, T fill = T{}) : dims_{nu, nv}, data_(size_t(nu) * nv, fill) {}

  int nu() const { return dims_[0]; }
  int nv() const { return dims_[1]; }
  const std::array<int, 2>& dims() const { return dims_; }
  size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }
  size_t index(int i, int j) const { return size_t(i) * dims_[1] + j; }
  T& operator()(int i, int j) { return data_[index(i, j)]; }
  const T& operator()(int i, int j) const { return data_[index(i, j)]; }
  T& operator[](size_t idx) { return data_[idx]; }
  const T& operator[](size_t idx) const { return data_[idx]; }
  bool in_bounds(int i, int j) const { return i >= 0 && j >= 0 && i < dims_[0] && j < dims_[1]; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::vector<T>& values() { return data_; }
  const std::vector<T>& values() const { return data_; }

  const Vec2d& origin() const { return origin_; }
  void set_origin(const Vec2d& o) { origin_ = o; }
  double spacing() const { return spacing_; }
  void set_spacing(double s) { spacing_ = s; }
  Vec2d pixel_center(int i, int j) const { return {origin_.x + (i + 0.5) * spacing_, origin_.y + (j + 0.5) * spacing_}; }

 private:
  std::array<int, 2> dims_{0, 0};
  std::vector<T> data_;
  Vec2d origin_{0, 0};
  double spacing_ = 1.0;
};

using Grid2f = Grid2<float>;
using Grid2u8 = Grid2<uint8_t>;

}  // namespace prismcad
