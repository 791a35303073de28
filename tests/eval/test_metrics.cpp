// Metrics of core/eval/metrics.h on shapes with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "core/eval/metrics.h"
#include "core/voxel/occupancy.h"
#include "eval_test_util.h"

namespace prismcad {
namespace {

using test::box_mesh;

TEST(SampleSurface, PointsLieOnTheSurfaceUniformlyByAreaAndRepeat) {
  // A 4 x 1 x 1 box: the four long faces hold 16 of the 18 units of area.
  const TriMesh m = box_mesh({0, 0, 0}, {4, 1, 1});
  const auto p = sample_surface(m, 9000, 7);
  ASSERT_EQ(p.size(), 9000u);
  int on_ends = 0;
  for (const Vec3d& q : p) {
    const double d = std::min({q.x, 4 - q.x, q.y, 1 - q.y, q.z, 1 - q.z});
    EXPECT_NEAR(d, 0.0, 1e-9);
    on_ends += (q.x < 1e-9 || q.x > 4 - 1e-9);
  }
  EXPECT_NEAR(double(on_ends) / 9000.0, 2.0 / 18.0, 0.015);
  const auto again = sample_surface(m, 9000, 7);
  EXPECT_EQ(again[1234].x, p[1234].x);
  const auto other = sample_surface(m, 9000, 8);
  EXPECT_NE(other[1234].x, p[1234].x);
}

TEST(SampleSurface, NoAreaGivesNoPoints) {
  TriMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_TRUE(sample_surface(flat, 10, 1).empty());
}

TEST(Chamfer, IdenticalSurfacesAreZero) {
  const TriMesh m = box_mesh({1, 2, 3}, {5, 4, 9});
  auto c = chamfer_distance(m, m);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_NEAR(c->chamfer, 0.0, 1e-12);
}

TEST(Chamfer, NestedCubesGiveTheGapOverTheDiagonal) {
  // Every point of the inner cube's faces is exactly 0.1 from the outer cube; the outer cube's points
  // are 0.1 from the inner one except near its edges (a little more).
  const TriMesh a = box_mesh({-1, -1, -1}, {1, 1, 1}), b = box_mesh({-1.1, -1.1, -1.1}, {1.1, 1.1, 1.1});
  auto c = chamfer_distance(a, b);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_NEAR(c->a_to_b, 0.1, 1e-9);
  EXPECT_GT(c->b_to_a, 0.1);
  EXPECT_LT(c->b_to_a, 0.115);
  EXPECT_NEAR(c->diagonal, 2.2 * std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(c->chamfer, 0.5 * (c->a_to_b + c->b_to_a) / c->diagonal, 1e-12);
  // Scale invariant: the same shapes 10x larger give the same number.
  TriMesh a10 = a, b10 = b;
  for (auto& v : a10.vertices) v *= 10;
  for (auto& v : b10.vertices) v *= 10;
  auto c10 = chamfer_distance(a10, b10);
  ASSERT_TRUE(c10);
  EXPECT_NEAR(c10->chamfer, c->chamfer, 1e-9);
}

TEST(Chamfer, EmptySurfaceIsAnError) {
  auto c = chamfer_distance(TriMesh{}, box_mesh({0, 0, 0}, {1, 1, 1}));
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("result surface"), std::string::npos);
}

TEST(MeshOccupancy, BoxOnVoxelBoundariesFillsExactlyItsVoxels) {
  const TriMesh m = box_mesh({16, 20, 8}, {48, 40, 56});
  Grid3u8 frame_grid(64, 64, 64);
  auto occ = mesh_occupancy(m, frame_of(frame_grid));
  ASSERT_TRUE(occ) << occ.error().message;
  size_t inside = 0;
  for (size_t i = 0; i < occ->size(); ++i) inside += (*occ)[i] != 0;
  EXPECT_EQ(inside, size_t(32) * 20 * 48);
  // Against the exact box SDF's occupancy: the same voxels.
  auto iou = voxel_iou(*occ, occupancy_from_sdf(test::box_sdf({16, 20, 8}, {48, 40, 56})));
  ASSERT_TRUE(iou);
  EXPECT_DOUBLE_EQ(*iou, 1.0);
  // Shifted by 4 voxels along x: 28 of 36 columns overlap.
  TriMesh shifted = box_mesh({20, 20, 8}, {52, 40, 56});
  auto occ2 = mesh_occupancy(shifted, frame_of(frame_grid));
  ASSERT_TRUE(occ2);
  auto iou2 = voxel_iou(*occ, *occ2);
  ASSERT_TRUE(iou2);
  EXPECT_NEAR(*iou2, 28.0 / 36.0, 1e-12);
}

}  // namespace
}  // namespace prismcad
