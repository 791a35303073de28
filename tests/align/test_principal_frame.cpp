// principal_frame: prismatic parts turned by seeded random rotations come back aligned; unrotated
// input gives exactly the identity; noise, missing triangles and marching-cubes resampling; the
// cylinder, ellipsoid and sphere rules; errors; aligning meshes and back.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/align/principal_frame.h"
#include "core/mesh/marching_cubes.h"
#include "tests/align/align_fixtures.h"

using namespace prismcad;
using namespace prismcad::test;

namespace {

constexpr double kDegree = kAlignPi / 180.0;

double angle_deg(const Mat3d& r) { return rotation_angle(r) / kDegree; }

/// The 24 proper rotations that permute and sign the axes (built here, independently of the library).
std::vector<Mat3d> cube_symmetries() {
  std::vector<Mat3d> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int s = 0; s < 8; ++s) {
      Mat3d m;
      m.m.fill(0.0);
      for (int i = 0; i < 3; ++i) m(i, p[i]) = (s >> i & 1) ? -1.0 : 1.0;
      if (m.determinant() > 0) out.push_back(m);
    }
  return out;
}

/// Angle (degrees) between the recovered frame and the true one, up to the 24-fold symmetry of a
/// frame: the input is the part turned by q, so rotation * q should be a signed permutation.
double frame_error_deg(const Mat3d& rotation, const Mat3d& q) {
  const Mat3d e = rotation * q;
  double best = 1e9;
  for (const Mat3d& p : cube_symmetries()) best = std::min(best, angle_deg(p * e));
  return best;
}

/// Gaussian jitter of every vertex (sigma as a fraction of the longest side) and a share of the
/// triangles removed at random.
TriMesh noisy(const TriMesh& m, double sigma_fraction, double drop_fraction, unsigned seed) {
  TriMesh out = m;
  const Vec3d size = mesh_bounds(m).size();
  const double sigma = sigma_fraction * std::max({size.x, size.y, size.z});
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  for (Vec3d& p : out.vertices) p += Vec3d{g(rng), g(rng), g(rng)};
  std::vector<size_t> idx(out.triangles.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::shuffle(idx.begin(), idx.end(), rng);
  idx.resize(size_t(std::lround(drop_fraction * double(idx.size()))));
  std::sort(idx.begin(), idx.end());
  remove_triangles(out, idx);
  return out;
}

struct Part {
  const char* name;
  std::function<TriMesh()> make;
};

const std::vector<Part>& parts() {
  static const std::vector<Part> p = {
      {"box_with_holes", box_with_holes}, {"l_bracket", l_bracket}, {"plate_with_boss", plate_with_boss},
      {"drafted_block", drafted_block}};
  return p;
}

}  // namespace

TEST(AlignFixtures, PartsAreClosedAndOutward) {
  for (const Part& part : parts()) {
    TriMesh m = part.make();
    EXPECT_GT(signed_volume(m), 0) << part.name;
  }
  // The fixtures' volumes, so a wrongly built part cannot pass unnoticed.
  EXPECT_NEAR(signed_volume(l_bracket()), (50 * 8 + 8 * 32) * 30.0, 1e-6);
  EXPECT_TRUE(is_closed(l_bracket()));
  EXPECT_TRUE(is_closed(drafted_block()));
  EXPECT_TRUE(is_closed(cylinder()));
  const double hole = 0.5 * 64 * 36 * std::sin(2 * kAlignPi / 64);  // 64-gon of radius 6
  EXPECT_NEAR(signed_volume(box_with_holes()), 60 * 40 * 12 - 2 * 12 * hole, 1e-6);
}

TEST(PrincipalFrame, AxisAlignedPartsGiveExactlyTheIdentity) {
  for (const Part& part : parts()) {
    const TriMesh m = part.make();
    auto f = principal_frame(m);
    ASSERT_TRUE(f) << part.name << ": " << f.error().message;
    EXPECT_EQ(f->rotation, Mat3d::identity()) << part.name;
    EXPECT_EQ(f->angle_degrees, 0.0) << part.name;
    EXPECT_EQ(f->method, FrameMethod::Normals) << part.name;
    EXPECT_EQ(f->found_axes, 3) << part.name;
    EXPECT_GT(f->agreeing_share, 0.7) << part.name;
    // Identity leaves the mesh bit for bit.
    const TriMesh a = align_mesh(m, *f);
    EXPECT_EQ(a.vertices, m.vertices) << part.name;
  }
  // A box has all its area on the axes.
  auto f = principal_frame(make_box({0, 0, 0}, {3, 2, 1}));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->rotation, Mat3d::identity());
  EXPECT_NEAR(f->agreeing_share, 1.0, 1e-12);
  EXPECT_NEAR(f->axis_share[0], 2 * 2.0 / 22.0, 1e-12);  // faces of 2 x 1 facing x, out of area 22
  EXPECT_NEAR(f->axis_share[2], 2 * 6.0 / 22.0, 1e-12);
}

TEST(PrincipalFrame, RandomRotationsAreUndone) {
  std::mt19937 rng(20261223);
  double worst = 0;
  for (const Part& part : parts()) {
    const TriMesh m = part.make();
    for (int trial = 0; trial < 12; ++trial) {
      const Mat3d q = random_rotation(rng, 20, 45);
      const TriMesh in = rotated(m, q, {7, -3, 11});
      auto f = principal_frame(in);
      ASSERT_TRUE(f) << f.error().message;
      EXPECT_EQ(f->method, FrameMethod::Normals) << part.name;
      EXPECT_NEAR(f->rotation.determinant(), 1.0, 1e-12);
      const double err = frame_error_deg(f->rotation, q);
      worst = std::max(worst, err);
      EXPECT_LT(err, 0.5) << part.name << " trial " << trial << " turned by " << angle_deg(q) << "°";
      // Below 45° the closest-to-identity order undoes the turn itself (keeps "up").
      if (angle_deg(q) < 44) {
        EXPECT_LT(angle_deg(f->rotation * q), 0.5) << part.name << " trial " << trial;
        EXPECT_NEAR(f->angle_degrees, angle_deg(q), 0.5) << part.name << " trial " << trial;
      }
      // Deterministic: the same input gives the same frame, bit for bit.
      auto g = principal_frame(in);
      ASSERT_TRUE(g);
      EXPECT_EQ(g->rotation, f->rotation);
    }
  }
  std::printf("clean: worst angular error %.2e degrees over %zu parts x 12 rotations\n", worst, parts().size());
  RecordProperty("clean_worst_error_deg", std::to_string(worst));
}

TEST(PrincipalFrame, TightRefitOnlyForCleanInput) {
  // Without the tight refit the sloped face, 5.7° off the top on one side, pulls the frame off the
  // identity; the tight refit leaves it out.
  PrincipalFrameOptions wide_only;
  wide_only.tight_share = 1.0;  // never tight enough
  auto f = principal_frame(drafted_block(), wide_only);
  ASSERT_TRUE(f);
  EXPECT_GT(f->angle_degrees, 0.1);  // 0.75° when measured
  auto g = principal_frame(drafted_block());
  ASSERT_TRUE(g);
  EXPECT_EQ(g->rotation, Mat3d::identity());
}

TEST(PrincipalFrame, SmallTurnGivesTheSmallRotation) {
  const TriMesh m = plate_with_boss();
  const Mat3d q = Mat3d::rotation({1, 2, 3}, 3.0 * kDegree);
  auto f = principal_frame(rotated(m, q, {0, 0, 0}));
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->angle_degrees, 3.0, 1e-6);
  EXPECT_LT(angle_deg(f->rotation * q), 1e-6);
}

TEST(PrincipalFrame, QuarterTurnIsASymmetryOfTheFrame) {
  // An exact quarter turn about z maps the axes onto themselves: nothing to undo.
  const TriMesh m = box_with_holes();
  TriMesh in = m;
  for (Vec3d& p : in.vertices) p = {-p.y, p.x, p.z};
  auto f = principal_frame(in);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->rotation, Mat3d::identity());
}

TEST(PrincipalFrame, NoisyAndIncompleteInput) {
  std::mt19937 rng(777);
  double worst = 0;
  std::string per_part;
  for (const Part& part : parts()) {
    double part_worst = 0;
    // Every triangle split into 4 (shared midpoints), so jitter also tilts the small facets.
    const TriMesh fine = subdivide(part.make(), 1);
    for (int trial = 0; trial < 8; ++trial) {
      const Mat3d q = random_rotation(rng, 20, 45);
      const TriMesh in = noisy(rotated(fine, q, {0, 0, 0}), 0.005, 0.02, 1000u + unsigned(trial));
      ASSERT_LT(in.triangle_count(), fine.triangle_count());
      auto f = principal_frame(in);
      ASSERT_TRUE(f) << f.error().message;
      const double err = frame_error_deg(f->rotation, q);
      worst = std::max(worst, err);
      part_worst = std::max(part_worst, err);
      EXPECT_LT(err, 2.0) << part.name << " trial " << trial;
    }
    per_part += std::string(" ") + part.name + " " + std::to_string(part_worst);
  }
  std::printf("noisy (sigma 0.5%%, 2%% removed): worst angular error %.3f degrees;%s\n", worst, per_part.c_str());
  RecordProperty("noisy_worst_error_deg", std::to_string(worst));
}

TEST(PrincipalFrame, MarchingCubesOfARotatedVoxelBox) {
  // A scan-like, resampled surface: the SDF of a box with a hole, turned, sampled on 64³, meshed.
  std::mt19937 rng(4242);
  double worst = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const Mat3d q = random_rotation(rng, 20, 45), qt = q.transposed();
    const int n = 64;
    Grid3f g(n, n, n);
    g.set_spacing(1.0);
    const Vec3d c(32, 32, 32), h(20, 14, 8);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Vec3d p = qt * (g.voxel_center(i, j, k) - c);  // part coordinates
          const Vec3d d{std::abs(p.x) - h.x, std::abs(p.y) - h.y, std::abs(p.z) - h.z};
          const Vec3d dpos{std::max(d.x, 0.0), std::max(d.y, 0.0), std::max(d.z, 0.0)};
          const double box = norm(dpos) + std::min(std::max({d.x, d.y, d.z}), 0.0);
          const double hole = 5.0 - std::hypot(p.x - 6, p.y);  // positive inside the hole
          g(i, j, k) = float(std::max(box, hole));
        }
    auto mesh = marching_cubes(g);
    ASSERT_TRUE(mesh) << mesh.error().message;
    ASSERT_GT(mesh->triangle_count(), 10000u);
    auto f = principal_frame(*mesh);
    ASSERT_TRUE(f) << f.error().message;
    EXPECT_EQ(f->method, FrameMethod::Normals);
    const double err = frame_error_deg(f->rotation, q);
    worst = std::max(worst, err);
    EXPECT_LT(err, 0.5) << "trial " << trial;
  }
  std::printf("marching cubes 64³: worst angular error %.3f degrees\n", worst);
  RecordProperty("resampled_worst_error_deg", std::to_string(worst));
}

TEST(PrincipalFrame, CylinderGivesItsAxisDeterministically) {
  const TriMesh m = cylinder();
  // Upright: exactly the identity (the caps give z, the world's x completes the frame).
  auto f0 = principal_frame(m);
  ASSERT_TRUE(f0);
  EXPECT_EQ(f0->rotation, Mat3d::identity());
  EXPECT_EQ(f0->method, FrameMethod::Normals);
  EXPECT_EQ(f0->found_axes, 1);
  std::mt19937 rng(99);
  for (int trial = 0; trial < 8; ++trial) {
    const Mat3d q = random_rotation(rng, 20, 45);
    const TriMesh in = rotated(m, q, {1, 2, 3});
    auto f = principal_frame(in);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->method, FrameMethod::Normals);
    EXPECT_EQ(f->found_axes, 1);
    // The cylinder's axis becomes one of the world axes.
    const Vec3d axis = f->rotation * (q * Vec3d{0, 0, 1});
    const double best = std::max({std::abs(axis.x), std::abs(axis.y), std::abs(axis.z)});
    EXPECT_LT(std::acos(std::min(1.0, best)) / kDegree, 0.5) << "trial " << trial;
    auto g = principal_frame(in);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->rotation, f->rotation);
  }
}

TEST(PrincipalFrame, CoarsePolygonalCylinderAlignsToAFacet) {
  // A 32-gon's facets stand out from the floor between them: a face direction, and still the axis.
  std::mt19937 rng(123);
  for (int trial = 0; trial < 4; ++trial) {
    const Mat3d q = random_rotation(rng, 20, 45);
    auto f = principal_frame(rotated(cylinder(32), q, {0, 0, 0}));
    ASSERT_TRUE(f);
    EXPECT_EQ(f->found_axes, 3);
    const Vec3d axis = f->rotation * (q * Vec3d{0, 0, 1});
    EXPECT_GT(std::max({std::abs(axis.x), std::abs(axis.y), std::abs(axis.z)}), std::cos(0.5 * kDegree));
  }
}

TEST(PrincipalFrame, EllipsoidFallsBackToInertia) {
  const TriMesh m = ellipsoid(10, 13, 17);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const Mat3d q = random_rotation(rng, 20, 45);
    const TriMesh in = rotated(m, q, {0, 0, 0});
    auto f = principal_frame(in);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->method, FrameMethod::Inertia);
    EXPECT_EQ(f->found_axes, 3);
    EXPECT_LT(frame_error_deg(f->rotation, q), 0.5) << "trial " << trial;
    auto g = principal_frame(in);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->rotation, f->rotation);
  }
  // A spheroid (two equal moments): its axis of symmetry, the rest completed from the world axes.
  const Mat3d q = Mat3d::rotation({1, 1, 0}, 30 * kDegree);
  auto f = principal_frame(rotated(ellipsoid(10, 10, 16), q, {0, 0, 0}));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->method, FrameMethod::Inertia);
  EXPECT_EQ(f->found_axes, 1);
  const Vec3d axis = f->rotation * (q * Vec3d{0, 0, 1});
  EXPECT_GT(std::max({std::abs(axis.x), std::abs(axis.y), std::abs(axis.z)}), std::cos(0.5 * kDegree));
}

TEST(PrincipalFrame, SphereKeepsTheInputFrame) {
  const TriMesh m = make_icosphere({5, 5, 5}, 10, 3);
  for (const Mat3d& q : {Mat3d::identity(), Mat3d::rotation({1, -2, 0.5}, 33 * kDegree)}) {
    auto f = principal_frame(rotated(m, q, {0, 0, 0}));
    ASSERT_TRUE(f);
    EXPECT_EQ(f->method, FrameMethod::Identity);
    EXPECT_EQ(f->rotation, Mat3d::identity());
    EXPECT_EQ(f->found_axes, 0);
    EXPECT_LT(f->agreeing_share, 0.05);
  }
}

TEST(PrincipalFrame, NoisySphereIsDeterministic) {
  // Noise breaks the sphere's symmetry a little: whatever frame comes out, never from normals (none
  // dominates), and the same every time.
  const TriMesh m = noisy(make_icosphere({0, 0, 0}, 10, 4), 0.005, 0.02, 31);
  auto f = principal_frame(m);
  ASSERT_TRUE(f);
  EXPECT_NE(f->method, FrameMethod::Normals);
  for (int i = 0; i < 3; ++i) {
    auto g = principal_frame(m);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->rotation, f->rotation);
    EXPECT_EQ(g->method, f->method);
  }
}

TEST(PrincipalFrame, BadInputIsAClearError) {
  auto e = principal_frame(TriMesh{});
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().kind, ErrorKind::InvalidValue);
  EXPECT_NE(e.error().message.find("no triangles"), std::string::npos) << e.error().message;

  TriMesh flat;  // collinear and repeated corners only
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}, {0, 0, 1}};
  e = principal_frame(flat);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("degenerate"), std::string::npos) << e.error().message;

  TriMesh bad_index = make_box({0, 0, 0}, {1, 1, 1});
  bad_index.triangles[3][1] = 8;
  e = principal_frame(bad_index);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("triangle 3 uses vertex 8"), std::string::npos) << e.error().message;

  TriMesh nan = make_box({0, 0, 0}, {1, 1, 1});
  nan.vertices[2].y = std::nan("");
  e = principal_frame(nan);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("non-finite"), std::string::npos) << e.error().message;

  PrincipalFrameOptions o;
  o.agree_degrees = 0;
  e = principal_frame(make_box({0, 0, 0}, {1, 1, 1}), o);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().kind, ErrorKind::InvalidValue);
}

TEST(PrincipalFrame, AlignMeshAndBack) {
  const TriMesh m = box_with_holes();
  const Mat3d q = Mat3d::rotation({0.3, -1, 0.4}, 27 * kDegree);
  const TriMesh in = rotated(m, q, {100, 0, -50});
  auto f = principal_frame(in);
  ASSERT_TRUE(f);
  const TriMesh a = align_mesh(in, *f);
  ASSERT_EQ(a.triangles, in.triangles);
  // Aligned: the bounding box is the part's own (60 x 40 x 12), centred where the input's box was.
  const Box3d b = mesh_bounds(a);
  EXPECT_NEAR(b.size().x, 60, 0.05);
  EXPECT_NEAR(b.size().y, 40, 0.05);
  EXPECT_NEAR(b.size().z, 12, 0.05);
  EXPECT_NEAR(signed_volume(a), signed_volume(in), 1e-6 * signed_volume(in));  // still outward
  auto fa = principal_frame(a);
  ASSERT_TRUE(fa);
  EXPECT_LT(fa->angle_degrees, 1e-6);
  // And back.
  const TriMesh back = unalign_mesh(a, *f);
  double worst = 0;
  for (size_t i = 0; i < back.vertices.size(); ++i) worst = std::max(worst, norm(back.vertices[i] - in.vertices[i]));
  EXPECT_LT(worst, 1e-9);
  const Vec3d p{1, 2, 3};
  EXPECT_LT(norm(from_aligned(*f, to_aligned(*f, p)) - p), 1e-12);
  EXPECT_NE(frame_summary(*f).find("normals"), std::string::npos);
}

TEST(Mat3d, RotationAngleAndProduct) {
  const Mat3d r = Mat3d::rotation({0, 0, 2}, 0.5);
  EXPECT_NEAR(rotation_angle(r), 0.5, 1e-15);
  EXPECT_NEAR(rotation_angle(Mat3d::rotation({1, 1, 1}, 1e-9)), 1e-9, 1e-20);
  EXPECT_NEAR(rotation_angle(Mat3d::rotation({1, 0, 0}, 3.0)), 3.0, 1e-12);
  const Vec3d v = r * Vec3d{1, 0, 0};
  EXPECT_NEAR(v.x, std::cos(0.5), 1e-15);
  EXPECT_NEAR(v.y, std::sin(0.5), 1e-15);
  const Mat3d i = r * r.transposed();
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(i.m[k], Mat3d::identity().m[k], 1e-15);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
}
