#pragma once
// Column-major 4x4 float matrices for the renderer (OpenGL's layout), and the few transforms a viewer
// needs: perspective, look-at, multiply.

#include <array>
#include <cmath>

#include "core/common/vec.h"

namespace prismcad::render {

struct Mat4 {
  std::array<float, 16> m{};  ///< column-major: m[col * 4 + row]
  static Mat4 identity() { Mat4 r; r.m[0] = r.m[5] = r.m[10] = r.m[15] = 1.f; return r; }
  float& operator()(int row, int col) { return m[col * 4 + row]; }
  float operator()(int row, int col) const { return m[col * 4 + row]; }
  const float* data() const { return m.data(); }
};

inline Mat4 operator*(const Mat4& a, const Mat4& b) {
  Mat4 r;
  for (int c = 0; c < 4; ++c)
    for (int rr = 0; rr < 4; ++rr) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a(rr, k) * b(k, c);
      r(rr, c) = s;
    }
  return r;
}

/// Right-handed perspective projection; fovy in radians.
inline Mat4 perspective(double fovy, double aspect, double znear, double zfar) {
  Mat4 r;
  double f = 1.0 / std::tan(fovy / 2);
  r(0, 0) = float(f / aspect);
  r(1, 1) = float(f);
  r(2, 2) = float((zfar + znear) / (znear - zfar));
  r(2, 3) = float(2 * zfar * znear / (znear - zfar));
  r(3, 2) = -1.f;
  return r;
}

inline Mat4 look_at(const Vec3d& eye, const Vec3d& center, const Vec3d& up) {
  Vec3d f = normalized(center - eye);
  Vec3d s = normalized(cross(f, up));
  Vec3d u = cross(s, f);
  Mat4 r = Mat4::identity();
  r(0, 0) = float(s.x); r(0, 1) = float(s.y); r(0, 2) = float(s.z);
  r(1, 0) = float(u.x); r(1, 1) = float(u.y); r(1, 2) = float(u.z);
  r(2, 0) = float(-f.x); r(2, 1) = float(-f.y); r(2, 2) = float(-f.z);
  r(0, 3) = float(-dot(s, eye));
  r(1, 3) = float(-dot(u, eye));
  r(2, 3) = float(dot(f, eye));
  return r;
}

}  // namespace prismcad::render
