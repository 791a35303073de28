// Voxelization: analytic SDFs of a box and an icosphere, frames (bounds, canonical), robustness to
// holes and flipped triangles, exact ray/edge hits, winding numbers.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/mesh/triangle_bvh.h"
#include "core/mesh/voxelize.h"
#include "tests/mesh/mesh_fixtures.h"

using namespace prismcad;

namespace {

double box_sdf(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
  Vec3d c = (lo + hi) * 0.5, h = (hi - lo) * 0.5;
  Vec3d q(std::abs(p.x - c.x) - h.x, std::abs(p.y - c.y) - h.y, std::abs(p.z - c.z) - h.z);
  Vec3d qp(std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0));
  return norm(qp) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
}

size_t count_inside(const Grid3f& g) {
  size_t n = 0;
  for (float v : g.values()) n += v < 0;
  return n;
}

}  // namespace

TEST(Voxelize, BoxMatchesAnalyticSdf) {
  const Vec3d lo(10.3, 12.7, 8.1), hi(50.2, 40.9, 55.6);
  TriMesh box = test::make_box(lo, hi);
  VoxelFrame f;  // 64³, origin 0, spacing 1
  Expected<VoxelizeResult> r = voxelize(box, f);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->warnings.empty());
  EXPECT_EQ(r->winding_voxels, 0u);
  EXPECT_TRUE(r->edges.closed());
  double max_err = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k)
        max_err = std::max(max_err, std::abs(r->sdf(i, j, k) - box_sdf(r->sdf.voxel_center(i, j, k), lo, hi)));
  EXPECT_LT(max_err, 1e-4);
}

TEST(Voxelize, IcosphereMatchesAnalyticSdf) {
  const Vec3d c(31.7, 32.2, 33.1);
  const double rad = 22.0;
  TriMesh s = test::make_icosphere(c, rad, 4);  // 5120 triangles; chord sagitta < 0.02 voxel
  Expected<VoxelizeResult> r = voxelize(s, VoxelFrame{});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
  double max_err = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double exact = norm(r->sdf.voxel_center(i, j, k) - c) - rad;
        max_err = std::max(max_err, std::abs(r->sdf(i, j, k) - exact));
      }
  EXPECT_LT(max_err, 0.1);
  const double vol = double(count_inside(r->sdf));
  EXPECT_NEAR(vol / signed_volume(s), 1.0, 0.01);
}

TEST(Voxelize, BoundsFrameMatchesBareNpyFrame) {
  Box3d b;
  b.add({0, 0, 0});
  b.add({64, 64, 64});
  Expected<VoxelFrame> f = frame_from_bounds(b, 64);
  ASSERT_TRUE(f);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(f->origin[a], 0.0);
    EXPECT_EQ(f->spacing[a], 1.0);
    EXPECT_EQ(f->dims[a], 64);
  }
  Box3d aniso;
  aniso.add({-1, 0, 2});
  aniso.add({3, 8, 4});
  f = frame_from_bounds(aniso, 32);
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->spacing.x, 4.0 / 32);
  EXPECT_DOUBLE_EQ(f->spacing.y, 8.0 / 32);
  EXPECT_DOUBLE_EQ(f->origin.z, 2.0);
  f = frame_from_bounds(aniso, 32, true);
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->spacing.x, 0.25);
  EXPECT_DOUBLE_EQ(f->origin.x, 1.0 - 4.0);  // centred: centre x = 1, half width 16 * 0.25
  Box3d flat;
  flat.add({0, 0, 0});
  flat.add({1, 1, 0});
  EXPECT_FALSE(frame_from_bounds(flat, 64));
  EXPECT_FALSE(frame_from_bounds(Box3d{}, 64));
  EXPECT_FALSE(frame_from_bounds(b, 1));
}

TEST(Voxelize, CanonicalFrameCentresAndScales) {
  const Vec3d lo(100, -20, 5), hi(130, 10, 65);  // longest side 60 along z
  TriMesh box = test::make_box(lo, hi);
  Expected<VoxelizeResult> r = voxelize_canonical(box);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_DOUBLE_EQ(r->transform.scale, 1.0);  // 60 world units over 64 - 2 * 2 voxels
  EXPECT_EQ(r->sdf.origin(), Vec3d(0, 0, 0));
  EXPECT_EQ(r->sdf.spacing(), Vec3d(1, 1, 1));
  // The canonical box is centred: [17, 47] x [17, 47] x [2, 62].
  const Vec3d clo(17, 17, 2), chi(47, 47, 62);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(r->transform.offset[a] + r->transform.scale * clo[a], lo[a], 1e-9);
    EXPECT_NEAR(r->transform.offset[a] + r->transform.scale * chi[a], hi[a], 1e-9);
  }
  for (int i = 0; i < 64; i += 3)
    for (int j = 0; j < 64; j += 5)
      for (int k = 0; k < 64; k += 2)
        ASSERT_NEAR(r->sdf(i, j, k), box_sdf(r->sdf.voxel_center(i, j, k), clo, chi), 1e-4);

  // Scale 2: SDF values are in voxel units.
  TriMesh big = test::make_box(lo * 2.0, hi * 2.0);
  Expected<VoxelizeResult> r2 = voxelize_canonical(big);
  ASSERT_TRUE(r2);
  EXPECT_DOUBLE_EQ(r2->transform.scale, 2.0);
  EXPECT_NEAR(r2->sdf(32, 32, 32), r->sdf(32, 32, 32), 1e-4);
}

TEST(Voxelize, RaysThroughEdgesAndVerticesAreWatertight) {
  // Box faces at voxel-centre coordinates, a diagonal-split box whose edges pass through the centres,
  // and an octahedron whose vertices lie on scanlines: every ray hits edges or vertices exactly.
  const Vec3d lo(10.5, 10.5, 10.5), hi(40.5, 30.5, 20.5);
  TriMesh box = test::make_box(lo, hi);
  Expected<VoxelizeResult> r = voxelize(box, VoxelFrame{});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->odd_scanlines, 0u);
  EXPECT_EQ(r->winding_voxels, 0u);
  // Centres strictly inside: 11..40 x 11..30 x 11..20 with tie voxels on the faces decided consistently.
  size_t n = count_inside(r->sdf);
  EXPECT_GE(n, size_t(29 * 19 * 9));
  EXPECT_LE(n, size_t(31 * 21 * 11));

  TriMesh oct;
  const Vec3d c(32.5, 32.5, 32.5);
  const double R = 12;
  oct.vertices = {c + Vec3d(R, 0, 0), c - Vec3d(R, 0, 0), c + Vec3d(0, R, 0), c - Vec3d(0, R, 0), c + Vec3d(0, 0, R), c - Vec3d(0, 0, R)};
  oct.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  ASSERT_GT(signed_volume(oct), 0);
  r = voxelize(oct, VoxelFrame{});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->odd_scanlines, 0u);
  EXPECT_EQ(r->winding_voxels, 0u);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        Vec3d p = r->sdf.voxel_center(i, j, k) - c;
        double l1 = std::abs(p.x) + std::abs(p.y) + std::abs(p.z);
        if (std::abs(l1 - R) > 1e-9) {
          ASSERT_EQ(r->sdf(i, j, k) < 0, l1 < R) << i << " " << j << " " << k;
        }
      }
}

TEST(Voxelize, RobustToHolesAndFlippedTriangles) {
  const Vec3d c(32.3, 31.8, 32.1);
  TriMesh s = test::make_icosphere(c, 20.0, 3);  // 1280 triangles
  Expected<VoxelizeResult> ref = voxelize(s, VoxelFrame{});
  ASSERT_TRUE(ref);
  const size_t n_ref = count_inside(ref->sdf);

  TriMesh damaged = s;
  // Flip every 7th triangle, and remove three triangles (small holes, ~1.5 voxels across).
  for (size_t t = 0; t < damaged.triangles.size(); t += 7) std::swap(damaged.triangles[t][1], damaged.triangles[t][2]);
  damaged.triangles.erase(damaged.triangles.begin() + 500);
  damaged.triangles.erase(damaged.triangles.begin() + 100);
  damaged.triangles.erase(damaged.triangles.begin() + 3);
  Expected<VoxelizeResult> r = voxelize(damaged, VoxelFrame{});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->edges.closed());
  EXPECT_GT(r->edges.boundary_edges, 0u);
  EXPECT_GT(r->edges.misoriented_edges, 0u);
  EXPECT_GT(r->odd_scanlines, 0u);
  ASSERT_FALSE(r->warnings.empty());
  EXPECT_NE(r->warnings[0].find("not closed"), std::string::npos);
  // Sign differs from the intact sphere in at most a handful of voxels next to the holes.
  size_t diff = 0;
  for (size_t at = 0; at < r->sdf.size(); ++at) diff += (r->sdf[at] < 0) != (ref->sdf[at] < 0);
  EXPECT_LE(diff, 3u);
  EXPECT_NEAR(double(count_inside(r->sdf)) / double(n_ref), 1.0, 0.001);
  // Without the winding fallback, ambiguous voxels go by the available votes; still close.
  VoxelizeOptions o;
  o.winding_fallback = false;
  Expected<VoxelizeResult> r2 = voxelize(damaged, VoxelFrame{}, o);
  ASSERT_TRUE(r2);
  EXPECT_NEAR(double(count_inside(r2->sdf)) / double(n_ref), 1.0, 0.01);
}

TEST(Voxelize, WindingNumberHierarchicalMatchesExact) {
  TriMesh s = test::make_icosphere({0, 0, 0}, 1.0, 3);
  TriangleBvh bvh(s);
  for (const Vec3d& q : {Vec3d(0, 0, 0), Vec3d(0.5, 0.2, -0.1), Vec3d(0.97, 0, 0), Vec3d(1.05, 0, 0), Vec3d(3, 2, 1)}) {
    const double exact = bvh.winding_number_exact(q);
    EXPECT_NEAR(bvh.winding_number(q), exact, 0.05);  // first-order far field, beta = 2
    EXPECT_NEAR(exact, norm(q) < 1 ? 1.0 : 0.0, 1e-6) << q.x;
  }
  TriMesh open = s;
  open.triangles.resize(open.triangles.size() / 2);
  EXPECT_GT(bvh.winding_number({0, 0, 0}), 0.99);
  TriangleBvh half(open);
  EXPECT_NEAR(half.winding_number_exact({0, 0, 0}), 0.5, 0.05);
}

TEST(Voxelize, ClosestPointMatchesBruteForce) {
  TriMesh s = test::make_icosphere({1, 2, 3}, 4.0, 2);
  TriangleBvh bvh(s);
  for (int n = 0; n < 200; ++n) {
    Vec3d q(std::sin(n * 1.3) * 8, std::cos(n * 0.7) * 8, std::sin(n * 2.1 + 1) * 8);
    double best = 1e300;
    for (const auto& t : s.triangles)
      best = std::min(best, point_triangle_distance2(q, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]], nullptr));
    TriangleBvh::Closest c = bvh.closest(q, std::numeric_limits<double>::infinity(), n % 50);
    ASSERT_DOUBLE_EQ(c.distance2, best);
  }
}

TEST(Voxelize, Errors) {
  EXPECT_FALSE(voxelize(TriMesh{}, VoxelFrame{}));
  TriMesh bad = test::make_box({0, 0, 0}, {1, 1, 1});
  bad.triangles[0][0] = 99;
  EXPECT_FALSE(voxelize(bad, VoxelFrame{}));
  TriMesh box = test::make_box({0, 0, 0}, {1, 1, 1});
  VoxelFrame f;
  f.spacing.y = 0;
  EXPECT_FALSE(voxelize(box, f));
  Progress p;
  p.cancel();
  VoxelizeOptions o;
  o.progress = &p;
  Expected<VoxelizeResult> r = voxelize(box, VoxelFrame{}, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::Cancelled);
}

TEST(Voxelize, BandedDistanceMatchesExactEverywhere) {
  // A sphere (many near-equidistant triangles inside) and two boxes (flat faces, edges, a gap).
  TriMesh m = test::make_icosphere({24.3, 30.1, 33.7}, 14.0, 3);
  append_mesh(m, test::make_box({42.2, 8.7, 10.1}, {58.9, 55.3, 20.4}));
  append_mesh(m, test::make_box({5.5, 50.2, 44.0}, {30.3, 60.1, 61.7}));
  VoxelizeOptions exact;
  exact.exact_band_voxels = std::numeric_limits<double>::infinity();
  Expected<VoxelizeResult> a = voxelize(m, VoxelFrame{}, exact);
  Expected<VoxelizeResult> b = voxelize(m, VoxelFrame{});
  ASSERT_TRUE(a && b);
  double max_diff = 0;
  size_t differ = 0;
  for (size_t at = 0; at < a->sdf.size(); ++at) {
    const double ea = std::abs(a->sdf[at]), eb = std::abs(b->sdf[at]);
    ASSERT_EQ(a->sdf[at] < 0, b->sdf[at] < 0);
    ASSERT_GE(eb, ea - 1e-5) << "a transported distance is a distance to a real triangle";
    max_diff = std::max(max_diff, eb - ea);
    differ += eb - ea > 1e-5;
    if (ea <= VoxelizeOptions{}.exact_band_voxels) {
      ASSERT_NEAR(ea, eb, 1e-6) << "inside the exact band";
    }
  }
  EXPECT_LT(max_diff, 0.01);
  std::printf("banded vs exact: max excess %.5f voxels, %zu of %zu voxels differ by > 1e-5\n", max_diff, differ,
              a->sdf.size());
}

TEST(Voxelize, MeshPartlyOrWhollyOutsideTheGrid) {
  // Half of a box sticks out of the grid: the inside voxels are the part within the grid.
  TriMesh box = test::make_box({-20.2, 10.3, 10.1}, {30.4, 50.6, 40.2});
  Expected<VoxelizeResult> r = voxelize(box, VoxelFrame{});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->winding_voxels, 0u);
  EXPECT_EQ(r->inside_voxels, size_t(30 * 41 * 30));  // centres 0.5..29.5, 10.5..50.5, 10.5..39.5
  // Far outside (beyond the exact band everywhere): distances still right, nothing inside.
  TriMesh far = test::make_box({200, 200, 200}, {210, 210, 210});
  r = voxelize(far, VoxelFrame{});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->inside_voxels, 0u);
  EXPECT_NEAR(r->sdf(0, 0, 0), norm(Vec3d(199.5, 199.5, 199.5)), 1e-3);
  EXPECT_NEAR(r->sdf(63, 63, 63), norm(Vec3d(136.5, 136.5, 136.5)), 1e-3);
  ASSERT_FALSE(r->warnings.empty());
}

TEST(Voxelize, ABodyWrittenTwiceIsVoxelizedOnce) {
  // Every triangle twice: parity alone would see an even number of crossings everywhere (nothing
  // inside). Repeats are dropped, with a warning.
  const Vec3d lo(10.3, 12.7, 8.1), hi(50.2, 40.9, 55.6);
  TriMesh once = test::make_box(lo, hi);
  TriMesh twice = once;
  append_mesh(twice, once);
  Expected<VoxelizeResult> a = voxelize(once, VoxelFrame{});
  Expected<VoxelizeResult> b = voxelize(twice, VoxelFrame{});
  ASSERT_TRUE(a && b);
  EXPECT_EQ(b->duplicate_triangles, 12u);
  EXPECT_EQ(b->inside_voxels, a->inside_voxels);
  EXPECT_EQ(b->sdf.values(), a->sdf.values());
  EXPECT_TRUE(b->edges.closed());
  ASSERT_EQ(b->warnings.size(), 1u);
  EXPECT_NE(b->warnings[0].find("12 triangles repeat another"), std::string::npos) << b->warnings[0];
}

TEST(Voxelize, WarningsSayWhatIsWrong) {
  auto has = [](const VoxelizeResult& r, const char* needle) {
    for (const auto& w : r.warnings)
      if (w.find(needle) != std::string::npos) return true;
    return false;
  };
  const TriMesh box = test::make_box({10.3, 12.7, 8.1}, {50.2, 40.9, 55.6});
  // A fin: a third triangle on one edge, a surface that ends there.
  TriMesh fin = box;
  fin.vertices.push_back({30, 26, 60});
  fin.triangles.push_back({0, 1, 8});
  Expected<VoxelizeResult> r = voxelize(fin, VoxelFrame{});
  ASSERT_TRUE(r);
  EXPECT_TRUE(has(*r, "1 non-manifold edges")) << r->warnings[0];
  EXPECT_TRUE(has(*r, "1 of them by an odd number of triangles"));
  EXPECT_TRUE(has(*r, "mesh is not closed: 2 boundary edges"));
  // Flipped triangles alone: parity is unaffected, and the warning says so.
  TriMesh flipped = box;
  std::swap(flipped.triangles[4][1], flipped.triangles[4][2]);
  r = voxelize(flipped, VoxelFrame{});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_NE(r->warnings[0].find("3 edges join triangles of opposite orientation"), std::string::npos) << r->warnings[0];
  EXPECT_NE(r->warnings[0].find("unaffected"), std::string::npos);
  // Flipped triangles and holes in two faces (z = lo and x = lo), so that some voxels lose two of their
  // three votes: the winding-number fallback decides them, and it depends on orientation.
  flipped.triangles.erase(flipped.triangles.begin() + 8);
  flipped.triangles.erase(flipped.triangles.begin());
  r = voxelize(flipped, VoxelFrame{});
  ASSERT_TRUE(r);
  ASSERT_GT(r->winding_voxels, 0u);
  EXPECT_TRUE(has(*r, "depend on orientation and may be wrong"));
  // A degenerate triangle.
  TriMesh deg = box;
  deg.triangles.push_back({0, 0, 1});
  r = voxelize(deg, VoxelFrame{});
  ASSERT_TRUE(r);
  EXPECT_TRUE(has(*r, "1 degenerate triangles"));
}
