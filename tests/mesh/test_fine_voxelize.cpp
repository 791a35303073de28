// The fine input from a mesh (core/mesh/fine_voxelize.h): analytic box and cylinder within a cell,
// frames that scale, shift and rotate, cracks and repeated triangles, argument errors; the mesh's
// cylinders along the axes (core/mesh/axis_cylinders.h).

#include <gtest/gtest.h>

#include <cmath>

#include "core/mesh/axis_cylinders.h"
#include "core/mesh/fine_voxelize.h"
#include "tests/mesh/mesh_fixtures.h"

using namespace prismcad;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Closed cylinder about the z axis through (cx, cy): `segments` sides, radius r (to the corners), z in [z0, z1].
TriMesh make_cylinder(double cx, double cy, double r, double z0, double z1, int segments) {
  TriMesh m;
  for (int s = 0; s < segments; ++s) {
    const double a = 2 * kPi * s / segments;
    m.vertices.push_back({cx + r * std::cos(a), cy + r * std::sin(a), z0});
    m.vertices.push_back({cx + r * std::cos(a), cy + r * std::sin(a), z1});
  }
  const int bottom = int(m.vertices.size()), top = bottom + 1;
  m.vertices.push_back({cx, cy, z0});
  m.vertices.push_back({cx, cy, z1});
  for (int s = 0; s < segments; ++s) {
    const int a0 = 2 * s, a1 = 2 * s + 1, b0 = 2 * ((s + 1) % segments), b1 = b0 + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({bottom, b0, a0});
    m.triangles.push_back({top, a1, b1});
  }
  return m;
}

Vec3d centre(const FineOccupancy& f, int i, int j, int k) {
  const double h = f.cell();
  return {(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h};
}

/// Cells where `fine` disagrees with `inside` (canonical point -> bool) while the centre is farther
/// than `band` (canonical voxels) from the surface given by `distance` (|signed distance|).
template <class Inside, class Distance>
long disagreements(const FineOccupancy& f, Inside inside, Distance distance, double band, long* near = nullptr) {
  long bad = 0, close = 0;
  for (int i = 0; i < f.n; ++i)
    for (int j = 0; j < f.n; ++j)
      for (int k = 0; k < f.n; ++k) {
        const Vec3d c = centre(f, i, j, k);
        if (f.at(i, j, k) == inside(c)) continue;
        if (distance(c) > band) ++bad;
        else ++close;
      }
  if (near) *near = close;
  return bad;
}

double box_distance(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
  const Vec3d c = (lo + hi) * 0.5, h = (hi - lo) * 0.5;
  const Vec3d q(std::abs(p.x - c.x) - h.x, std::abs(p.y - c.y) - h.y, std::abs(p.z - c.z) - h.z);
  const Vec3d qp(std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0));
  return std::abs(norm(qp) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0));
}

}  // namespace

TEST(FineVoxelize, BoxInCanonicalFrameIsExactAtCellCentres) {
  // World = canonical * 2 + (10, -4, 3): the box [8.3, 52.71] x [20.05, 40.9] x [31.6, 32.2] in canonical voxels.
  CanonicalTransform t;
  t.scale = 2.0;
  t.offset = {10, -4, 3};
  const Vec3d lo{8.3, 20.05, 31.6}, hi{52.71, 40.9, 32.2};  // 0.6 voxels thick: a sheet at 64³
  const TriMesh m = test::make_box(t.to_world(lo), t.to_world(hi));
  auto r = fine_occupancy_from_mesh(m, t, 256);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->fine.n, 256);
  EXPECT_EQ(r->odd_columns, 0u);
  EXPECT_TRUE(r->warnings.empty());
  auto inside = [&](const Vec3d& c) { return c.x > lo.x && c.x < hi.x && c.y > lo.y && c.y < hi.y && c.z > lo.z && c.z < hi.z; };
  // No cell centre lies on a face (they are at multiples of 0.25 plus 0.125): parity is exact.
  EXPECT_EQ(disagreements(r->fine, inside, [&](const Vec3d& c) { return box_distance(c, lo, hi); }, 1e-9), 0);
  const double h = r->fine.cell();
  auto cells = [&](int a) { return long(std::floor(hi[a] / h - 0.5) - std::floor(lo[a] / h - 0.5)); };
  EXPECT_EQ(r->fine.count(), cells(0) * cells(1) * cells(2));
  EXPECT_EQ(cells(2), 3);  // 0.6 voxels: centres 31.625, 31.875, 32.125
}

TEST(FineVoxelize, CylinderWithinACell) {
  // A 256-sided cylinder r = 17.3 voxels about (31, 33), z in [10.2, 50.7], in canonical voxels (identity).
  const TriMesh m = make_cylinder(31, 33, 17.3, 10.2, 50.7, 256);
  auto r = fine_occupancy_from_mesh(m, CanonicalTransform{}, 128);
  ASSERT_TRUE(r) << r.error().message;
  const double sag = 17.3 * (1 - std::cos(kPi / 256));  // the polygon lies inside the circle by at most this
  auto inside = [&](const Vec3d& c) { return std::hypot(c.x - 31, c.y - 33) < 17.3 && c.z > 10.2 && c.z < 50.7; };
  auto distance = [&](const Vec3d& c) {
    const double radial = std::abs(std::hypot(c.x - 31, c.y - 33) - 17.3);
    return std::min(radial, std::min(std::abs(c.z - 10.2), std::abs(c.z - 50.7)));
  };
  long near = 0;
  // Within a cell of the surface: the polygon's chord error, and the cells that grazing scanlines mark
  // (thin_walls); without thin_walls, within the chord error alone.
  EXPECT_EQ(disagreements(r->fine, inside, distance, r->fine.cell(), &near), 0);
  FineVoxelizeOptions exact;
  exact.thin_walls = false;
  auto centres = fine_occupancy_from_mesh(m, CanonicalTransform{}, 128, exact);
  ASSERT_TRUE(centres);
  EXPECT_EQ(disagreements(centres->fine, inside, distance, sag + 1e-6), 0);
  const double cell3 = std::pow(r->fine.cell(), 3);
  const double volume = kPi * 17.3 * 17.3 * (50.7 - 10.2);
  EXPECT_NEAR(double(r->fine.count()) * cell3, volume, volume * 0.01);
}

TEST(FineVoxelize, RotatedFrameFollowsTheTransform) {
  // The canonical box [20, 44]^3, its world copy turned by 30 degrees about z: the fine input is the box again.
  CanonicalTransform t;
  t.scale = 0.5;
  t.offset = {1, 2, 3};
  t.rotation = Mat3d::rotation({0, 0, 1}, kPi / 6);
  const Vec3d lo{20.1, 20.1, 20.1}, hi{43.9, 43.9, 43.9};
  TriMesh m = test::make_box(lo, hi);
  for (Vec3d& v : m.vertices) v = t.to_world(v);
  auto r = fine_occupancy_from_mesh(m, t, 128);
  ASSERT_TRUE(r) << r.error().message;
  auto inside = [&](const Vec3d& c) { return c.x > lo.x && c.x < hi.x && c.y > lo.y && c.y < hi.y && c.z > lo.z && c.z < hi.z; };
  EXPECT_EQ(disagreements(r->fine, inside, [&](const Vec3d& c) { return box_distance(c, lo, hi); }, 1e-6), 0);
}

TEST(FineVoxelize, CrackedAndRepeatedTrianglesStillGiveTheInside) {
  const Vec3d lo{10.3, 12.2, 14.1}, hi{50.6, 40.4, 30.9};
  TriMesh cracked = test::make_box(lo, hi);
  cracked.triangles.erase(cracked.triangles.begin());  // a hole in the bottom face (z = lo.z)
  auto r = fine_occupancy_from_mesh(cracked, CanonicalTransform{}, 128);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GT(r->odd_columns, 0u);
  ASSERT_FALSE(r->warnings.empty());
  EXPECT_NE(r->warnings[0].find("odd number of times"), std::string::npos);
  auto inside = [&](const Vec3d& c) { return c.x > lo.x && c.x < hi.x && c.y > lo.y && c.y < hi.y && c.z > lo.z && c.z < hi.z; };
  auto dist = [&](const Vec3d& c) { return box_distance(c, lo, hi); };
  // The x and y scanlines of the cracked columns are even: they decide, exactly.
  EXPECT_EQ(disagreements(r->fine, inside, dist, 1e-9), 0);

  TriMesh doubled = test::make_box(lo, hi);
  const TriMesh copy = doubled;
  const int base = int(doubled.vertices.size());
  doubled.vertices.insert(doubled.vertices.end(), copy.vertices.begin(), copy.vertices.end());
  for (auto t : copy.triangles) doubled.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  auto d = fine_occupancy_from_mesh(doubled, CanonicalTransform{}, 128);
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->duplicate_triangles, 12u);
  EXPECT_EQ(disagreements(d->fine, inside, dist, 1e-9), 0);
}

TEST(FineVoxelize, WallsThinnerThanACellKeepACell) {
  // Sheets 0.01 voxels thick normal to each axis, at 256³ (cells of 0.25): no cell centre is inside
  // them, yet each keeps one layer of cells, where it is.
  for (int axis = 0; axis < 3; ++axis) {
    Vec3d lo{10.3, 12.2, 14.1}, hi{50.6, 40.4, 30.9};
    lo[axis] = 31.51;
    hi[axis] = 31.52;
    auto r = fine_occupancy_from_mesh(test::make_box(lo, hi), CanonicalTransform{}, 256);
    ASSERT_TRUE(r) << r.error().message;
    const FineOccupancy& f = r->fine;
    long cells = 0, wrong_layer = 0;
    for (int i = 0; i < 256; ++i)
      for (int j = 0; j < 256; ++j)
        for (int k = 0; k < 256; ++k)
          if (f.at(i, j, k)) {
            ++cells;
            const int layer[3] = {i, j, k};
            wrong_layer += layer[axis] != 126;  // 31.515 / 0.25
          }
    EXPECT_GT(cells, 0) << "axis " << axis;
    EXPECT_EQ(wrong_layer, 0) << "axis " << axis;
    EXPECT_EQ(long(r->thin_wall_cells), cells);
    FineVoxelizeOptions off;
    off.thin_walls = false;
    EXPECT_EQ(fine_occupancy_from_mesh(test::make_box(lo, hi), CanonicalTransform{}, 256, off)->fine.count(), 0);
  }
}

TEST(FineVoxelize, AxisFacesAreTheBoxFacesWhereTheyAre) {
  // A box between voxel boundaries: per axis one face at lo facing -, one at hi facing +, with the
  // face's area; the same for the box inside out (its signed volume turns the normals) and none for a
  // box turned by 5 degrees about z along x and y (only z keeps its faces).
  const Vec3d lo{10.3, 12.2, 14.1}, hi{50.6, 40.4, 30.9};
  const double area[3] = {(hi.y - lo.y) * (hi.z - lo.z), (hi.x - lo.x) * (hi.z - lo.z), (hi.x - lo.x) * (hi.y - lo.y)};
  TriMesh box = test::make_box(lo, hi);
  TriMesh inverted = box;
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  for (const TriMesh* m : {&box, &inverted}) {
    auto r = fine_occupancy_from_mesh(*m, CanonicalTransform{}, 128);
    ASSERT_TRUE(r) << r.error().message;
    for (int a = 0; a < 3; ++a) {
      const auto& f = r->fine.faces[size_t(a)];
      ASSERT_EQ(f.size(), 2u) << a;
      EXPECT_NEAR(f[0].at, lo[a], 1e-9);
      EXPECT_EQ(f[0].sign, -1);
      EXPECT_NEAR(f[1].at, hi[a], 1e-9);
      EXPECT_EQ(f[1].sign, 1);
      EXPECT_NEAR(f[0].area, area[a], 1e-6 * area[a]);
      EXPECT_NEAR(f[1].area, area[a], 1e-6 * area[a]);
    }
  }
  TriMesh turned = box;
  const double c = std::cos(5 * M_PI / 180), s = std::sin(5 * M_PI / 180);
  for (Vec3d& v : turned.vertices) v = Vec3d{32 + c * (v.x - 32) - s * (v.y - 32), 32 + s * (v.x - 32) + c * (v.y - 32), v.z};
  const auto faces = axis_faces(turned);
  EXPECT_TRUE(faces[0].empty());
  EXPECT_TRUE(faces[1].empty());
  EXPECT_EQ(faces[2].size(), 2u);
  FineVoxelizeOptions off;
  off.faces = false;
  EXPECT_TRUE(fine_occupancy_from_mesh(box, CanonicalTransform{}, 128, off)->fine.faces[2].empty());
}

/// A tube about the z axis through (cx, cy): `segments` sides, outer radius R and inner r (to the
/// corners), z in [z0, z1]; the inner wall is a hole's.
TriMesh make_tube(double cx, double cy, double R, double r, double z0, double z1, int segments) {
  TriMesh m;
  for (int s = 0; s < segments; ++s) {
    const double a = 2 * kPi * s / segments;
    for (double rad : {R, r})
      for (double z : {z0, z1}) m.vertices.push_back({cx + rad * std::cos(a), cy + rad * std::sin(a), z});
  }
  // Vertex 4 s + (0 outer bottom, 1 outer top, 2 inner bottom, 3 inner top).
  for (int s = 0; s < segments; ++s) {
    const int a = 4 * s, b = 4 * ((s + 1) % segments);
    m.triangles.push_back({a, b, b + 1});  // outer wall, facing out
    m.triangles.push_back({a, b + 1, a + 1});
    m.triangles.push_back({a + 2, a + 3, b + 3});  // inner wall, facing the axis
    m.triangles.push_back({a + 2, b + 3, b + 2});
    m.triangles.push_back({a + 1, b + 1, b + 3});  // top, facing +z
    m.triangles.push_back({a + 1, b + 3, a + 3});
    m.triangles.push_back({a, a + 2, b + 2});  // bottom, facing -z
    m.triangles.push_back({a, b + 2, b});
  }
  return m;
}

TEST(AxisCylinders, ATessellatedCylinderIsFoundExactly) {
  const TriMesh cyl = make_cylinder(30.3, 20.7, 5.0, 10.0, 20.0, 48);
  const auto found = axis_cylinders(cyl);
  EXPECT_TRUE(found[0].empty());
  EXPECT_TRUE(found[1].empty());
  ASSERT_EQ(found[2].size(), 1u);
  const AxisCylinder& c = found[2][0];
  EXPECT_NEAR(c.a, 30.3, 1e-9);
  EXPECT_NEAR(c.b, 20.7, 1e-9);
  EXPECT_NEAR(c.radius, 5.0, 1e-9);  // the corners lie on the cylinder
  EXPECT_EQ(c.sign, 1);
  EXPECT_NEAR(c.lo, 10.0, 1e-12);
  EXPECT_NEAR(c.hi, 20.0, 1e-12);
  EXPECT_NEAR(c.turn, 2 * kPi, 1e-9);
  // Inside out, the same (the winding is turned over with the signed volume).
  TriMesh inside_out = cyl;
  for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
  const auto again = axis_cylinders(inside_out);
  ASSERT_EQ(again[2].size(), 1u);
  EXPECT_EQ(again[2][0].sign, 1);
  // Along x: (a, b) are (y, z).
  TriMesh along_x = cyl;
  for (Vec3d& v : along_x.vertices) v = Vec3d{v.z, v.x, v.y};
  const auto turned = axis_cylinders(along_x);
  EXPECT_TRUE(turned[1].empty());
  EXPECT_TRUE(turned[2].empty());
  ASSERT_EQ(turned[0].size(), 1u);
  EXPECT_NEAR(turned[0][0].a, 30.3, 1e-9);
  EXPECT_NEAR(turned[0][0].b, 20.7, 1e-9);
  // A box has none; a hexagonal or octagonal prism turns 60 or 45 degrees a corner: edges, not a
  // cylinder (OCCT's tessellations turn at most about 20).
  for (const auto& axis : axis_cylinders(test::make_box({1, 2, 3}, {9, 8, 7}))) EXPECT_TRUE(axis.empty());
  EXPECT_TRUE(axis_cylinders(make_cylinder(30, 20, 5, 10, 20, 6))[2].empty());
  EXPECT_TRUE(axis_cylinders(make_cylinder(30, 20, 5, 10, 20, 8))[2].empty());
}

TEST(AxisCylinders, ATubeHasABossAndAHole) {
  const auto found = axis_cylinders(make_tube(32, 32, 12, 4.5, 5, 9, 64));
  ASSERT_EQ(found[2].size(), 2u);
  const AxisCylinder& outer = found[2][0].radius > found[2][1].radius ? found[2][0] : found[2][1];
  const AxisCylinder& inner = found[2][0].radius > found[2][1].radius ? found[2][1] : found[2][0];
  EXPECT_NEAR(outer.radius, 12.0, 1e-9);
  EXPECT_EQ(outer.sign, 1);
  EXPECT_NEAR(inner.radius, 4.5, 1e-9);
  EXPECT_EQ(inner.sign, -1);
  EXPECT_NEAR(inner.a, 32.0, 1e-9);
  EXPECT_NEAR(inner.b, 32.0, 1e-9);
  // The fine input carries them.
  auto f = fine_occupancy_from_mesh(make_tube(32, 32, 12, 4.5, 5, 9, 64), CanonicalTransform{}, 128);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->fine.cylinders[2].size(), 2u);
}

TEST(FineVoxelize, Errors) {
  const TriMesh box = test::make_box({1, 1, 1}, {2, 2, 2});
  auto bad_n = fine_occupancy_from_mesh(box, CanonicalTransform{}, 100);
  ASSERT_FALSE(bad_n);
  EXPECT_NE(bad_n.error().message.find("multiple of 64"), std::string::npos);
  auto empty = fine_occupancy_from_mesh(TriMesh{}, CanonicalTransform{}, 128);
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().message.find("no triangles"), std::string::npos);
  TriMesh nan = box;
  nan.vertices[0].x = std::nan("");
  EXPECT_FALSE(fine_occupancy_from_mesh(nan, CanonicalTransform{}, 128));
  TriMesh out_of_range = box;
  out_of_range.triangles[0][1] = 99;
  EXPECT_FALSE(fine_occupancy_from_mesh(out_of_range, CanonicalTransform{}, 128));
}
