// Axis permutations: the documented convention, inverses, composition and the mapping of points.
#include <gtest/gtest.h>

#include "core/voxel/axis_permutation.h"

using namespace prismcad;

namespace {
Grid3<int> numbered(int nx, int ny, int nz) {
  Grid3<int> g(nx, ny, nz);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) g(i, j, k) = i * 10000 + j * 100 + k;
  return g;
}
std::vector<AxisPermutation> all48() {
  std::vector<AxisPermutation> out;
  for (const AxisPermutation& p : all_axis_permutations())
    for (int f = 0; f < 8; ++f) {
      AxisPermutation q = p;
      q.flip = {bool(f & 1), bool(f & 2), bool(f & 4)};
      out.push_back(q);
    }
  return out;
}
}  // namespace

TEST(AxisPermutation, OutputAxisTakesInputAxisPerm) {
  Grid3<int> g = numbered(3, 4, 5);
  g.set_spacing({1, 2, 3});
  g.set_origin({10, 20, 30});
  AxisPermutation p;
  p.perm = {2, 0, 1};  // out x = in z, out y = in x, out z = in y
  Grid3<int> o = permute_axes(g, p);
  EXPECT_EQ(o.dims(), (std::array<int, 3>{5, 3, 4}));
  EXPECT_EQ(o.spacing(), Vec3d(3, 1, 2));
  EXPECT_EQ(o.origin(), Vec3d(30, 10, 20));
  EXPECT_EQ(o(4, 1, 2), g(1, 2, 4));
  p.flip = {true, false, false};
  Grid3<int> f = permute_axes(g, p);
  EXPECT_EQ(f(0, 1, 2), g(1, 2, 4));  // out x runs backwards over in z
  EXPECT_EQ(f(4, 1, 2), g(1, 2, 0));
}

TEST(AxisPermutation, InverseUndoesEveryOrientation) {
  Grid3<int> g = numbered(3, 4, 5);
  g.set_spacing({0.5, 1, 2});
  g.set_origin({-1, 2, 7});
  for (const AxisPermutation& p : all48()) {
    ASSERT_TRUE(p.valid());
    Grid3<int> back = permute_axes(permute_axes(g, p), p.inverse());
    EXPECT_EQ(back.values(), g.values());
    EXPECT_EQ(back.dims(), g.dims());
    EXPECT_EQ(back.origin(), g.origin());
    EXPECT_EQ(back.spacing(), g.spacing());
    EXPECT_TRUE(p.after(p.inverse()).is_identity());
  }
}

TEST(AxisPermutation, CompositionMatchesApplyingInTurn) {
  Grid3<int> g = numbered(2, 3, 4);
  const auto all = all48();
  for (size_t a = 0; a < all.size(); a += 5)
    for (size_t b = 0; b < all.size(); b += 7) {
      Grid3<int> two = permute_axes(permute_axes(g, all[a]), all[b]);
      Grid3<int> one = permute_axes(g, all[b].after(all[a]));
      ASSERT_EQ(two.values(), one.values()) << a << " " << b;
      ASSERT_EQ(two.dims(), one.dims());
    }
}

TEST(AxisPermutation, PointsFollowTheVoxels) {
  Grid3<int> g = numbered(3, 4, 5);
  g.set_spacing({0.5, 1, 2});
  g.set_origin({-1, 2, 7});
  for (const AxisPermutation& p : all48()) {
    Grid3<int> o = permute_axes(g, p);
    const Box3d ob = p.map_bounds(g.bounds());
    EXPECT_NEAR(norm(ob.lo - o.bounds().lo), 0, 1e-12);
    EXPECT_NEAR(norm(ob.hi - o.bounds().hi), 0, 1e-12);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 5; ++k) {
          const Vec3d q = p.map_point(g.voxel_center(i, j, k), g.bounds());
          // Find the output voxel holding this value and compare its centre.
          const Vec3d oo = o.origin(), os = o.spacing();
          const int a = int((q.x - oo.x) / os.x), b = int((q.y - oo.y) / os.y), c = int((q.z - oo.z) / os.z);
          ASSERT_TRUE(o.in_bounds(a, b, c));
          ASSERT_EQ(o(a, b, c), g(i, j, k));
          EXPECT_NEAR(norm(o.voxel_center(a, b, c) - q), 0, 1e-9);
        }
    // Directions: the inverse maps them back.
    const Vec3d v{1, 2, 3};
    EXPECT_EQ(p.inverse().map_vector(p.map_vector(v)), v);
  }
}

TEST(AxisPermutation, DeterminantAndValidity) {
  AxisPermutation id;
  EXPECT_EQ(id.determinant(), 1);
  AxisPermutation swap;
  swap.perm = {1, 0, 2};
  EXPECT_EQ(swap.determinant(), -1);
  swap.flip = {false, false, true};
  EXPECT_EQ(swap.determinant(), 1);
  AxisPermutation cyc;
  cyc.perm = {1, 2, 0};
  EXPECT_EQ(cyc.determinant(), 1);
  AxisPermutation bad;
  bad.perm = {0, 0, 2};
  EXPECT_FALSE(bad.valid());
  EXPECT_EQ(all_axis_permutations().size(), 6u);
  EXPECT_TRUE(all_axis_permutations()[0].is_identity());
}
