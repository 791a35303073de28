#pragma once
// Mat3d: a 3x3 matrix of doubles, row-major, for rotations between frames (core/align). Plain struct,
// no dependencies, like vec.h. A rotation R maps coordinates in one frame to another: q = R * p; its
// rows are the target frame's axes written in the source frame, its inverse is its transpose.

#include <array>
#include <cmath>

#include "core/common/vec.h"

namespace prismcad {

struct Mat3d {
  std::array<double, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< row-major: m[3 * row + col]; default identity

  static Mat3d identity() { return {}; }
  static Mat3d from_rows(const Vec3d& r0, const Vec3d& r1, const Vec3d& r2) {
    Mat3d a;
    a.m = {r0.x, r0.y, r0.z, r1.x, r1.y, r1.z, r2.x, r2.y, r2.z};
    return a;
  }
  static Mat3d from_columns(const Vec3d& c0, const Vec3d& c1, const Vec3d& c2) {
    return from_rows(c0, c1, c2).transposed();
  }
  /// Rotation by `radians` about `axis` (right-handed; the axis need not be unit, must be non-zero).
  static Mat3d rotation(const Vec3d& axis, double radians) {
    const Vec3d u = normalized(axis);
    const double c = std::cos(radians), s = std::sin(radians), t = 1 - c;
    Mat3d a;
    a.m = {t * u.x * u.x + c,       t * u.x * u.y - s * u.z, t * u.x * u.z + s * u.y,
           t * u.x * u.y + s * u.z, t * u.y * u.y + c,       t * u.y * u.z - s * u.x,
           t * u.x * u.z - s * u.y, t * u.y * u.z + s * u.x, t * u.z * u.z + c};
    return a;
  }

  double& operator()(int r, int c) { return m[3 * r + c]; }
  double operator()(int r, int c) const { return m[3 * r + c]; }
  Vec3d row(int r) const { return {m[3 * r], m[3 * r + 1], m[3 * r + 2]}; }
  Vec3d col(int c) const { return {m[c], m[3 + c], m[6 + c]}; }

  Mat3d transposed() const {
    Mat3d a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a(r, c) = (*this)(c, r);
    return a;
  }
  double trace() const { return m[0] + m[4] + m[8]; }
  double determinant() const { return dot(row(0), cross(row(1), row(2))); }

  Vec3d operator*(const Vec3d& v) const { return {dot(row(0), v), dot(row(1), v), dot(row(2), v)}; }
  Mat3d operator*(const Mat3d& b) const {
    Mat3d a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a(r, c) = (*this)(r, 0) * b(0, c) + (*this)(r, 1) * b(1, c) + (*this)(r, 2) * b(2, c);
    return a;
  }
  bool operator==(const Mat3d& b) const { return m == b.m; }
  bool operator!=(const Mat3d& b) const { return m != b.m; }
};

/// Angle of the rotation R from the identity, in radians ([0, pi]); accurate for small angles too
/// (atan2 of the antisymmetric part against the trace rather than acos of the trace).
inline double rotation_angle(const Mat3d& r) {
  const Vec3d v{r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)};
  return std::atan2(0.5 * norm(v), 0.5 * (r.trace() - 1.0));
}

}  // namespace prismcad
