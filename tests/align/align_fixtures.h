#pragma once
// Prismatic test parts for core/align, built from triangles: a box with two through-holes, an L
// bracket, a plate with a bored boss, a 64-gon cylinder, an ellipsoid and a sphere. Each triangle is
// oriented to face out of the solid (checked against the intended normal as it is added).

#include <cmath>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "core/common/mat3.h"
#include "core/mesh/tri_mesh.h"
#include "tests/mesh/mesh_fixtures.h"

namespace prismcad::test {

constexpr double kAlignPi = 3.14159265358979323846;

/// Adds triangles with shared vertices (exact positions merged) and a given outward direction.
class PartBuilder {
 public:
  int vertex(const Vec3d& p) {
    auto key = std::make_tuple(p.x, p.y, p.z);
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    mesh_.vertices.push_back(p);
    return index_[key] = int(mesh_.vertices.size()) - 1;
  }
  /// Triangle a, b, c turned so that its normal points along `outward`; degenerate ones are skipped.
  void tri(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& outward) {
    const Vec3d n = cross(b - a, c - a);
    if (norm(n) <= 1e-12) return;
    if (dot(n, outward) >= 0) mesh_.triangles.push_back({vertex(a), vertex(b), vertex(c)});
    else mesh_.triangles.push_back({vertex(a), vertex(c), vertex(b)});
  }
  void quad(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d, const Vec3d& outward) {
    tri(a, b, c, outward);
    tri(a, c, d, outward);
  }
  /// The rectangle [x0, x1] x [y0, y1] at height z, facing +z (up) or -z, with a circular hole of
  /// radius r at (cx, cy) (r = 0: no hole): triangles between the circle and the rectangle, ray by ray.
  void holed_rect(double x0, double x1, double y0, double y1, double z, bool up, double cx, double cy, double r,
                  int segments = 64) {
    const Vec3d out{0, 0, up ? 1.0 : -1.0};
    if (r <= 0) {
      quad({x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}, out);
      return;
    }
    auto ray_hit = [&](double th) {
      const double dx = std::cos(th), dy = std::sin(th);
      double t = 1e300;
      if (dx > 1e-12) t = std::min(t, (x1 - cx) / dx);
      if (dx < -1e-12) t = std::min(t, (x0 - cx) / dx);
      if (dy > 1e-12) t = std::min(t, (y1 - cy) / dy);
      if (dy < -1e-12) t = std::min(t, (y0 - cy) / dy);
      return Vec3d{cx + t * dx, cy + t * dy, z};
    };
    const Vec3d corners[4] = {{x1, y1, z}, {x0, y1, z}, {x0, y0, z}, {x1, y0, z}};
    const double phase = 0.5 * 2 * kAlignPi / segments;
    for (int k = 0; k < segments; ++k) {
      const double t0 = phase + 2 * kAlignPi * k / segments, t1 = phase + 2 * kAlignPi * ((k + 1) % segments) / segments;
      const Vec3d c0{cx + r * std::cos(t0), cy + r * std::sin(t0), z}, c1{cx + r * std::cos(t1), cy + r * std::sin(t1), z};
      std::vector<Vec3d> chain{ray_hit(t0)};
      for (const Vec3d& cn : corners) {
        double a = std::atan2(cn.y - cy, cn.x - cx);
        while (a < t0) a += 2 * kAlignPi;
        if (a < t0 + 2 * kAlignPi / segments) chain.push_back(cn);
      }
      chain.push_back(ray_hit(t1));
      for (size_t i = 0; i + 1 < chain.size(); ++i) tri(c0, chain[i], chain[i + 1], out);
      tri(c0, chain.back(), c1, out);
    }
  }
  /// Cylinder wall about the vertical line (cx, cy), z in [z0, z1], facing away from the axis
  /// (outward: a boss) or towards it (a hole).
  void cylinder_wall(double cx, double cy, double r, double z0, double z1, bool outward, int segments = 64) {
    const double phase = 0.5 * 2 * kAlignPi / segments;
    for (int k = 0; k < segments; ++k) {
      const double t0 = phase + 2 * kAlignPi * k / segments, t1 = phase + 2 * kAlignPi * ((k + 1) % segments) / segments;
      const double tm = t0 + kAlignPi / segments;
      const Vec3d radial{std::cos(tm), std::sin(tm), 0};
      const Vec3d a{cx + r * std::cos(t0), cy + r * std::sin(t0), z0}, b{cx + r * std::cos(t1), cy + r * std::sin(t1), z0};
      quad(a, b, b + Vec3d{0, 0, z1 - z0}, a + Vec3d{0, 0, z1 - z0}, outward ? radial : -radial);
    }
  }
  /// Ring between radii r0 < r1 at height z, facing up or down (r0 = 0: a disk).
  void ring(double cx, double cy, double r0, double r1, double z, bool up, int segments = 64) {
    const Vec3d out{0, 0, up ? 1.0 : -1.0};
    const double phase = 0.5 * 2 * kAlignPi / segments;
    for (int k = 0; k < segments; ++k) {
      const double t0 = phase + 2 * kAlignPi * k / segments, t1 = phase + 2 * kAlignPi * ((k + 1) % segments) / segments;
      const Vec3d u0{std::cos(t0), std::sin(t0), 0}, u1{std::cos(t1), std::sin(t1), 0}, c{cx, cy, z};
      if (r0 <= 0) tri(c, c + u0 * r1, c + u1 * r1, out);
      else quad(c + u0 * r0, c + u0 * r1, c + u1 * r1, c + u1 * r0, out);
    }
  }
  /// The four vertical sides of the box [x0, x1] x [y0, y1] x [z0, z1].
  void box_sides(double x0, double x1, double y0, double y1, double z0, double z1) {
    quad({x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}, {-1, 0, 0});
    quad({x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}, {1, 0, 0});
    quad({x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, {0, -1, 0});
    quad({x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}, {0, 1, 0});
  }
  TriMesh take() { return std::move(mesh_); }

 private:
  TriMesh mesh_;
  std::map<std::tuple<double, double, double>, int> index_;
};

/// 60 x 40 x 12 box with two vertical through-holes of radius 6.
inline TriMesh box_with_holes() {
  PartBuilder b;
  for (bool up : {true, false}) {
    const double z = up ? 12 : 0;
    b.holed_rect(0, 30, 0, 40, z, up, 15, 20, 6);
    b.holed_rect(30, 60, 0, 40, z, up, 45, 20, 6);
  }
  b.box_sides(0, 60, 0, 40, 0, 12);
  b.cylinder_wall(15, 20, 6, 0, 12, false);
  b.cylinder_wall(45, 20, 6, 0, 12, false);
  return b.take();
}

/// L bracket: the L profile (legs 50 x 8 and 8 x 40, in x-z) extruded 30 along y.
inline TriMesh l_bracket() {
  PartBuilder b;
  const double w = 30;
  const double px[6] = {0, 50, 50, 8, 8, 0}, pz[6] = {0, 0, 8, 8, 40, 40};  // counter-clockwise in x-z
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    const Vec3d out{pz[j] - pz[i], 0, -(px[j] - px[i])};
    b.quad({px[i], 0, pz[i]}, {px[j], 0, pz[j]}, {px[j], w, pz[j]}, {px[i], w, pz[i]}, normalized(out));
  }
  for (double y : {0.0, w}) {  // the caps: a fan from the inner corner (8, 8), which sees the whole L
    const Vec3d out{0, y > 0 ? 1.0 : -1.0, 0};
    for (int i : {4, 5, 0, 1}) {
      const int j = (i + 1) % 6;
      b.tri({8, y, 8}, {px[i], y, pz[i]}, {px[j], y, pz[j]}, out);
    }
  }
  return b.take();
}

/// 60 x 40 x 20 block (x, y, z) whose top slopes down by 2 over its last 20 mm in x (a face 5.7° off
/// the top, on one side only: it pulls a wide refit towards it), with its long top edge there rounded
/// to radius 3 (16 facets).
inline TriMesh drafted_block() {
  PartBuilder b;
  std::vector<double> px{0, 60, 60}, pz{0, 0, 15};
  for (int k = 1; k < 16; ++k) {  // the fillet, from the side (0°) to the sloped face's normal
    const double a = (0.5 * kAlignPi - std::atan2(2.0, 20.0)) * k / 16;
    px.push_back(57 + 3 * std::cos(a));
    pz.push_back(15 + 3 * std::sin(a));
  }
  px.push_back(40);
  pz.push_back(20);
  px.push_back(0);
  pz.push_back(20);
  const size_t n = px.size();  // convex, counter-clockwise in x-z
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    const Vec3d out{pz[j] - pz[i], 0, -(px[j] - px[i])};
    b.quad({px[i], 0, pz[i]}, {px[j], 0, pz[j]}, {px[j], 40, pz[j]}, {px[i], 40, pz[i]}, normalized(out));
  }
  for (double y : {0.0, 40.0})
    for (size_t i = 1; i + 1 < n; ++i)
      b.tri({px[0], y, pz[0]}, {px[i], y, pz[i]}, {px[i + 1], y, pz[i + 1]}, {0, y > 0 ? 1.0 : -1.0, 0});
  return b.take();
}

/// 80 x 60 x 8 plate with a boss (radius 12, top at 24) bored through (radius 6).
inline TriMesh plate_with_boss() {
  PartBuilder b;
  b.holed_rect(0, 80, 0, 60, 8, true, 40, 30, 12);
  b.holed_rect(0, 80, 0, 60, 0, false, 40, 30, 6);
  b.box_sides(0, 80, 0, 60, 0, 8);
  b.cylinder_wall(40, 30, 12, 8, 24, true);
  b.ring(40, 30, 6, 12, 24, true);
  b.cylinder_wall(40, 30, 6, 0, 24, false);
  return b.take();
}

/// Cylinder of radius 10, height 30 along z, as a 64-gon prism.
inline TriMesh cylinder(int segments = 64) {
  PartBuilder b;
  b.cylinder_wall(0, 0, 10, 0, 30, true, segments);
  b.ring(0, 0, 0, 10, 30, true, segments);
  b.ring(0, 0, 0, 10, 0, false, segments);
  return b.take();
}

/// Icosphere scaled to semi-axes (sx, sy, sz).
inline TriMesh ellipsoid(double sx, double sy, double sz, int subdiv = 3) {
  TriMesh m = make_icosphere({0, 0, 0}, 1.0, subdiv);
  for (Vec3d& p : m.vertices) p = {p.x * sx, p.y * sy, p.z * sz};
  return m;
}

/// Each triangle split into four at its edge midpoints, `levels` times; triangles that share an edge
/// share its midpoint, so a closed mesh stays closed.
inline TriMesh subdivide(const TriMesh& m, int levels) {
  TriMesh cur = m;
  for (int l = 0; l < levels; ++l) {
    TriMesh next;
    next.vertices = cur.vertices;
    next.triangles.reserve(cur.triangles.size() * 4);
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      next.vertices.push_back((cur.vertices[a] + cur.vertices[b]) * 0.5);
      return mid[key] = int(next.vertices.size()) - 1;
    };
    for (const auto& t : cur.triangles) {
      const int a = t[0], b = t[1], c = t[2];
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.triangles.push_back({a, ab, ca});
      next.triangles.push_back({ab, b, bc});
      next.triangles.push_back({ca, bc, c});
      next.triangles.push_back({ab, bc, ca});
    }
    cur = std::move(next);
  }
  return cur;
}

/// A uniformly random rotation axis with an angle uniform in [lo, hi] degrees.
inline Mat3d random_rotation(std::mt19937& rng, double lo_degrees, double hi_degrees) {
  std::normal_distribution<double> g(0, 1);
  Vec3d axis;
  do axis = {g(rng), g(rng), g(rng)};
  while (norm(axis) < 1e-6);
  std::uniform_real_distribution<double> ang(lo_degrees, hi_degrees);
  return Mat3d::rotation(axis, ang(rng) * kAlignPi / 180.0);
}

/// The mesh turned by `q` about `pivot`.
inline TriMesh rotated(const TriMesh& m, const Mat3d& q, const Vec3d& pivot) {
  TriMesh out = m;
  for (Vec3d& p : out.vertices) p = pivot + q * (p - pivot);
  return out;
}

}  // namespace prismcad::test
