// TriMesh measures and topology checks.

#include <gtest/gtest.h>

#include <cmath>

#include "core/mesh/tri_mesh.h"
#include "tests/mesh/mesh_fixtures.h"

using namespace prismcad;

TEST(TriMesh, BoxMeasures) {
  TriMesh box = test::make_box({1, 2, 3}, {3, 5, 7});
  EXPECT_NEAR(surface_area(box), 2 * (2 * 3 + 2 * 4 + 3 * 4), 1e-12);
  EXPECT_NEAR(signed_volume(box), 24.0, 1e-12);
  Box3d b = mesh_bounds(box);
  EXPECT_EQ(b.lo, Vec3d(1, 2, 3));
  EXPECT_EQ(b.hi, Vec3d(3, 5, 7));
  EdgeReport r = edge_report(box);
  EXPECT_TRUE(r.closed()) << r.summary();
  EXPECT_EQ(r.edges, 18u);
  flip_orientation(box);
  EXPECT_NEAR(signed_volume(box), -24.0, 1e-12);
  EXPECT_TRUE(is_closed(box));
}

TEST(TriMesh, IcosphereIsClosedAndOutward) {
  TriMesh s = test::make_icosphere({0, 0, 0}, 2.0, 3);
  EXPECT_EQ(s.triangles.size(), 20u * 64);
  EXPECT_TRUE(is_closed(s));
  EXPECT_GT(signed_volume(s), 0.98 * 4.0 / 3.0 * M_PI * 8);
  EXPECT_LT(signed_volume(s), 4.0 / 3.0 * M_PI * 8);
}

TEST(TriMesh, BoundaryMisorientedNonManifoldAndDegenerate) {
  TriMesh box = test::make_box({0, 0, 0}, {1, 1, 1});
  TriMesh open = box;
  open.triangles.pop_back();
  EdgeReport r = edge_report(open);
  EXPECT_FALSE(r.closed());
  EXPECT_EQ(r.boundary_edges, 3u);

  TriMesh flipped = box;
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  r = edge_report(flipped);
  EXPECT_FALSE(r.closed());
  EXPECT_EQ(r.misoriented_edges, 3u);
  EXPECT_EQ(r.boundary_edges, 0u);

  TriMesh fin = box;
  fin.vertices.push_back({0.5, 0.5, 2});
  fin.triangles.push_back({0, 1, 8});  // a third triangle on edge (0, 1)
  r = edge_report(fin);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_EQ(r.odd_non_manifold_edges, 1u);  // a fin: a surface ends on that edge
  EXPECT_FALSE(r.watertight());
  EXPECT_TRUE(edge_report(box).watertight());
  EXPECT_FALSE(edge_report(open).watertight());
  EXPECT_TRUE(edge_report(flipped).watertight());  // orientation does not matter to parity

  // Two cubes touching along an edge (welded): four triangles on it, still watertight.
  TriMesh pair = test::make_box({0, 0, 0}, {1, 1, 1});
  append_mesh(pair, test::make_box({1, 1, 0}, {2, 2, 1}));
  weld_vertices(pair);
  r = edge_report(pair);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_EQ(r.odd_non_manifold_edges, 0u);
  EXPECT_FALSE(r.closed());
  EXPECT_TRUE(r.watertight());

  TriMesh deg = box;
  deg.triangles.push_back({0, 0, 1});
  EXPECT_EQ(edge_report(deg).degenerate_triangles, 1u);
}

TEST(TriMesh, DuplicateTrianglesAreTheSameCornersInTheSameCyclicOrder) {
  TriMesh m = test::make_box({0, 0, 0}, {1, 1, 1});
  m.triangles.push_back({m.triangles[3][1], m.triangles[3][2], m.triangles[3][0]});  // 12: rotated repeat of 3
  m.triangles.push_back({m.triangles[5][0], m.triangles[5][2], m.triangles[5][1]});  // 13: reversed 5, kept
  const Vec3d p = m.vertices[size_t(m.triangles[7][0])];
  m.vertices.push_back(p);  // a coincident copy of a corner: repeats are found by position
  m.triangles.push_back({int(m.vertices.size()) - 1, m.triangles[7][1], m.triangles[7][2]});  // 14
  m.triangles.push_back(m.triangles[3]);  // 15: a third copy of 3
  EXPECT_EQ(duplicate_triangles(m), (std::vector<size_t>{12, 14, 15}));
  remove_triangles(m, duplicate_triangles(m));
  ASSERT_EQ(m.triangles.size(), 13u);
  EXPECT_TRUE(duplicate_triangles(m).empty());
  EXPECT_EQ(m.triangles[12], (std::array<int, 3>{m.triangles[5][0], m.triangles[5][2], m.triangles[5][1]}));  // the reverse stays
}

TEST(TriMesh, SplitCreasesSharpensABoxAndKeepsASphereSmooth) {
  const TriMesh box = test::make_box({0, 0, 0}, {1, 2, 3});
  std::vector<int> src;
  const TriMesh b = split_creases(box, 30.0, &src);
  EXPECT_EQ(b.vertices.size(), 24u);  // each corner once per face meeting there
  EXPECT_EQ(b.triangles.size(), box.triangles.size());
  ASSERT_EQ(src.size(), b.vertices.size());
  for (size_t i = 0; i < b.vertices.size(); ++i) {
    EXPECT_EQ(b.vertices[i].x, box.vertices[size_t(src[i])].x);
    EXPECT_EQ(b.vertices[i].z, box.vertices[size_t(src[i])].z);
  }
  EXPECT_NEAR(signed_volume(b), signed_volume(box), 1e-12);
  const TriMesh sphere = test::make_icosphere({0, 0, 0}, 1.0, 3);
  const TriMesh s = split_creases(sphere, 30.0);
  EXPECT_EQ(s.vertices.size(), sphere.vertices.size());  // no crease on a fine sphere
  EXPECT_GT(split_creases(sphere, 1.0).vertices.size(), sphere.vertices.size());
}

TEST(TriMesh, WeldMergesDuplicatesExactAndWithTolerance) {
  TriMesh box = test::make_box({0, 0, 0}, {1, 1, 1});
  // Unshare every corner, as STL stores it.
  TriMesh soup;
  for (const auto& t : box.triangles) {
    int b = int(soup.vertices.size());
    for (int c = 0; c < 3; ++c) soup.vertices.push_back(box.vertices[t[c]]);
    soup.triangles.push_back({b, b + 1, b + 2});
  }
  EXPECT_FALSE(is_closed(soup));
  TriMesh exact = soup;
  EXPECT_EQ(weld_vertices(exact), 36u - 8u);
  EXPECT_TRUE(is_closed(exact));

  TriMesh noisy = soup;
  for (size_t i = 0; i < noisy.vertices.size(); ++i) noisy.vertices[i].x += (i % 3) * 1e-9;
  TriMesh noisy0 = noisy;
  weld_vertices(noisy0);
  EXPECT_FALSE(is_closed(noisy0));
  EXPECT_EQ(weld_vertices(noisy, 1e-6), 36u - 8u);
  EXPECT_TRUE(is_closed(noisy));
  EXPECT_NEAR(signed_volume(noisy), 1.0, 1e-6);

  TriMesh a = box, b = test::make_box({2, 0, 0}, {3, 1, 1});
  append_mesh(a, b);
  EXPECT_EQ(a.triangles.size(), 24u);
  EXPECT_NEAR(signed_volume(a), 2.0, 1e-12);
  EXPECT_TRUE(is_closed(a));
}
