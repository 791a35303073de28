#pragma once
// Fixtures of the evaluation tests: an axis-aligned box as a closed mesh and as an exact SDF grid, and
// a synthetic sample directory written in the `prismcad synth` layout.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/common/atomic_file.h"
#include "core/mesh/tri_mesh.h"
#include "core/voxel/grid.h"
#include "core/voxel/npy_io.h"
#include "core/voxel/occupancy.h"

namespace prismcad::test {

/// Closed, outward-facing box [lo, hi].
inline TriMesh box_mesh(const Vec3d& lo, const Vec3d& hi) {
  TriMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.triangles.push_back({t[0], t[1], t[2]});
  return m;
}

/// Exact signed distance of the box [lo, hi] sampled on a 64³ voxel-unit grid.
inline Grid3f box_sdf(const Vec3d& lo, const Vec3d& hi, int n = 64) {
  Grid3f g(n, n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3d p = g.voxel_center(i, j, k), c = (lo + hi) * 0.5, h = (hi - lo) * 0.5;
        const Vec3d q{std::abs(p.x - c.x) - h.x, std::abs(p.y - c.y) - h.y, std::abs(p.z - c.z) - h.z};
        const Vec3d qp{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
        g(i, j, k) = float(norm(qp) + std::min(std::max({q.x, q.y, q.z}), 0.0));
      }
  return g;
}

/// A sample directory (input.npy = box SDF, target.npy, recipe.json of a one-extrusion recipe A).
inline void write_box_sample(const std::string& dir, double radius = 0) {
  std::filesystem::create_directories(dir);
  const Grid3f sdf = box_sdf({16, 20, 12}, {48, 44, 40});
  (void)write_npy(dir + "/input.npy", sdf);
  (void)write_npy(dir + "/target.npy", occupancy_from_sdf(sdf));
  (void)write_file_atomic(dir + "/recipe.json",
                          "{\"format\": \"prismcad-sample\", \"version\": 1, \"recipe\": \"A\", \"rounding_radius\": " +
                              std::to_string(radius) +
                              ", \"extrusions\": [{\"axis\": \"z\", \"op\": \"new\", \"start\": 12, \"end\": 40}]}");
}

}  // namespace prismcad::test
