#pragma once
// Small fixed-size vectors for geometry in core (points, directions, bounds). Plain structs, no
// dependencies; heavy libraries (OCCT, VTK, torch) convert at their adapters.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace prismcad {

struct Vec3d {
  double x = 0, y = 0, z = 0;
  Vec3d() = default;
  constexpr Vec3d(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  double& operator[](int i) { return i == 0 ? x : i == 1 ? y : z; }
  double operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
  Vec3d operator+(const Vec3d& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3d operator-(const Vec3d& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3d operator*(double s) const { return {x * s, y * s, z * s}; }
  Vec3d operator/(double s) const { return {x / s, y / s, z / s}; }
  Vec3d operator-() const { return {-x, -y, -z}; }
  Vec3d& operator+=(const Vec3d& o) { x += o.x; y += o.y; z += o.z; return *this; }
  Vec3d& operator-=(const Vec3d& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  Vec3d& operator*=(double s) { x *= s; y *= s; z *= s; return *this; }
  bool operator==(const Vec3d& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const Vec3d& o) const { return !(*this == o); }
};
inline Vec3d operator*(double s, const Vec3d& v) { return v * s; }
inline double dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3d& v) { return std::sqrt(dot(v, v)); }
inline Vec3d normalized(const Vec3d& v) { double n = norm(v); return n > 0 ? v / n : v; }
inline Vec3d cwise_min(const Vec3d& a, const Vec3d& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3d cwise_max(const Vec3d& a, const Vec3d& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }

struct Vec2d {
  double x = 0, y = 0;
  Vec2d() = default;
  constexpr Vec2d(double x_, double y_) : x(x_), y(y_) {}
  double& operator[](int i) { return i == 0 ? x : y; }
  double operator[](int i) const { return i == 0 ? x : y; }
  Vec2d operator+(const Vec2d& o) const { return {x + o.x, y + o.y}; }
  Vec2d operator-(const Vec2d& o) const { return {x - o.x, y - o.y}; }
  Vec2d operator*(double s) const { return {x * s, y * s}; }
  Vec2d operator/(double s) const { return {x / s, y / s}; }
  Vec2d operator-() const { return {-x, -y}; }
  Vec2d& operator+=(const Vec2d& o) { x += o.x; y += o.y; return *this; }
  Vec2d& operator-=(const Vec2d& o) { x -= o.x; y -= o.y; return *this; }
  bool operator==(const Vec2d& o) const { return x == o.x && y == o.y; }
  bool operator!=(const Vec2d& o) const { return !(*this == o); }
};
inline Vec2d operator*(double s, const Vec2d& v) { return v * s; }
inline double dot(const Vec2d& a, const Vec2d& b) { return a.x * b.x + a.y * b.y; }
inline double cross(const Vec2d& a, const Vec2d& b) { return a.x * b.y - a.y * b.x; }
inline double norm(const Vec2d& v) { return std::sqrt(dot(v, v)); }
inline Vec2d normalized(const Vec2d& v) { double n = norm(v); return n > 0 ? v / n : v; }

/// Axis-aligned box; empty() until something is added.
struct Box3d {
  Vec3d lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Vec3d hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity()};
  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void add(const Vec3d& p) { lo = cwise_min(lo, p); hi = cwise_max(hi, p); }
  Vec3d size() const { return hi - lo; }
  Vec3d center() const { return (lo + hi) * 0.5; }
};

}  // namespace prismcad
