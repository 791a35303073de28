// Marching cubes (vtkFlyingEdges3D): sphere area and volume, world frame, orientation.

#include <gtest/gtest.h>

#include <cmath>

#include "core/mesh/marching_cubes.h"

using namespace prismcad;

namespace {
Grid3f sphere_sdf(int n, const Vec3d& origin, double h, const Vec3d& c, double r) {
  Grid3f g(n, n, n);
  g.set_origin(origin);
  g.set_spacing(h);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) g(i, j, k) = float(norm(g.voxel_center(i, j, k) - c) - r);
  return g;
}
}  // namespace

TEST(MarchingCubes, SphereAreaVolumeOrientation) {
  const double r = 20.0;
  const Vec3d c(32.0, 31.5, 32.25);
  Grid3f g = sphere_sdf(64, {0, 0, 0}, 1.0, c, r);
  Expected<TriMesh> m = marching_cubes(g);
  ASSERT_TRUE(m) << m.error().message;
  const double area = surface_area(*m), vol = signed_volume(*m);
  EXPECT_NEAR(area / (4 * M_PI * r * r), 1.0, 0.01);
  EXPECT_GT(vol, 0) << "triangles must face outward";
  EXPECT_NEAR(vol / (4.0 / 3.0 * M_PI * r * r * r), 1.0, 0.01);
  EXPECT_TRUE(is_closed(*m));
  // World frame: the surface's bounds are the sphere's (not shifted by half a voxel).
  Box3d b = mesh_bounds(*m);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(b.lo[a], c[a] - r, 0.05);
    EXPECT_NEAR(b.hi[a], c[a] + r, 0.05);
  }
  // Every vertex lies on the sphere, within interpolation error.
  for (const Vec3d& p : m->vertices) ASSERT_NEAR(norm(p - c), r, 0.05);
}

TEST(MarchingCubes, AnisotropicFrameAndIso) {
  // Grid3 C order with axis 0 = x must map to VTK's x: an off-centre ellipsoid-free test with
  // distinct spacings and an origin; iso selects a larger sphere.
  const double r = 3.0;
  Grid3f g(40, 30, 20);
  g.set_origin({-5, 10, 100});
  g.set_spacing(Vec3d(0.4, 0.5, 0.8));
  const Vec3d c(-5 + 0.4 * 15, 10 + 0.5 * 18, 100 + 0.8 * 9);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 30; ++j)
      for (int k = 0; k < 20; ++k) g(i, j, k) = float(norm(g.voxel_center(i, j, k) - c) - r);
  MarchingCubesOptions o;
  o.iso = 1.0;
  Expected<TriMesh> m = marching_cubes(g, o);
  ASSERT_TRUE(m) << m.error().message;
  Box3d b = mesh_bounds(*m);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(b.center()[a], c[a], 0.1) << a;
  EXPECT_GT(signed_volume(*m), 0);
  EXPECT_NEAR(signed_volume(*m) / (4.0 / 3.0 * M_PI * 64), 1.0, 0.05);
}

TEST(MarchingCubes, Errors) {
  EXPECT_FALSE(marching_cubes(Grid3f()));
  EXPECT_FALSE(marching_cubes(Grid3f(1, 5, 5)));
  Grid3f g(4, 4, 4, 1.0f);
  g(1, 2, 3) = std::nanf("");
  Expected<TriMesh> m = marching_cubes(g);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("(1, 2, 3)"), std::string::npos);
  Grid3f none(4, 4, 4, 1.0f);
  Expected<TriMesh> e = marching_cubes(none);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->empty());
}
