// Builds the bundled sample models of assets/samples/ from exact signed distance functions of boxes and
// cylinders combined with Booleans, re-initialised to a true distance and rounded like the paper's
// augmentation. Run by hand (target prismcad-make-samples) when a sample changes:
//   build/bin/prismcad-make-samples assets/samples
// Every sample is a bare 64³ .npy in voxel units (voxel (i, j, k) covers [i, i+1]³, axis 0 is x).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "core/voxel/grid.h"
#include "core/voxel/npy_io.h"
#include "core/voxel/rounding.h"

using namespace prismcad;

namespace {

using Sdf = std::function<double(const Vec3d&)>;

/// Exact distance to an axis-aligned box [lo, hi].
Sdf box(Vec3d lo, Vec3d hi) {
  return [=](const Vec3d& p) {
    Vec3d c = (lo + hi) * 0.5, h = (hi - lo) * 0.5;
    Vec3d q{std::abs(p.x - c.x) - h.x, std::abs(p.y - c.y) - h.y, std::abs(p.z - c.z) - h.z};
    Vec3d qp{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
    return norm(qp) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
  };
}

/// Exact distance to a cylinder of radius r about the axis `axis` through (c[u], c[v]), from lo to hi.
Sdf cylinder(int axis, Vec3d c, double r, double lo, double hi) {
  return [=](const Vec3d& p) {
    int u = (axis + 1) % 3, v = (axis + 2) % 3;
    double radial = std::hypot(p[u] - c[u], p[v] - c[v]) - r;
    double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    double axial = std::abs(p[axis] - mid) - half;
    double ox = std::max(radial, 0.0), oy = std::max(axial, 0.0);
    return std::hypot(ox, oy) + std::min(std::max(radial, axial), 0.0);
  };
}

Sdf join(Sdf a, Sdf b) { return [=](const Vec3d& p) { return std::min(a(p), b(p)); }; }
Sdf cut(Sdf a, Sdf b) { return [=](const Vec3d& p) { return std::max(a(p), -b(p)); }; }

Grid3f sample(const Sdf& f, int n = 64) {
  Grid3f g(n, n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) g(i, j, k) = float(f(g.voxel_center(i, j, k)));
  return redistance(g);  // Booleans of exact distances are exact only outside: re-initialise.
}

bool write(const std::string& dir, const std::string& name, const Grid3f& g) {
  std::string path = dir + "/" + name;
  auto st = write_npy(path, g);
  if (!st) {
    std::fprintf(stderr, "prismcad-make-samples: %s\n", st.error().message.c_str());
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = argc > 1 ? argv[1] : "assets/samples";
  // bracket: a base plate with two through holes and a bored boss on its top face (recipe B with
  // holes), rounded by 1.6 voxels as a scanned or smoothed part would be. Every wall is thicker than
  // twice the radius plus a voxel, so the rounding keeps the shape (an opening removes thinner
  // walls, and on a grid a wall needs about one voxel more than 2 r to keep a sample inside).
  Sdf plate = cut(cut(box({6, 14, 8}, {58, 50, 20}), cylinder(2, {15, 32, 0}, 3.5, 0, 64)),
                  cylinder(2, {49, 32, 0}, 3.5, 0, 64));
  Sdf bracket = cut(join(plate, cylinder(2, {32, 32, 0}, 10, 20, 42)), cylinder(2, {32, 32, 0}, 3.5, 0, 64));
  if (!write(dir, "bracket.npy", round_sdf(sample(bracket), 1.6))) return 2;
  // angle: an L-shaped angle bracket (orthogonal join, recipe F) with a hole in each leg, unrounded.
  Sdf base = cut(box({8, 10, 8}, {56, 54, 16}), cylinder(2, {36, 32, 0}, 6, 0, 64));
  Sdf wall = cut(box({8, 10, 8}, {16, 54, 52}), cylinder(0, {0, 32, 34}, 6, 0, 64));
  if (!write(dir, "angle.npy", sample(join(base, wall)))) return 2;
  return 0;
}
