// Meshes as scanners and exporters write them (tests/data/mesh/make_untidy_meshes.py; README.md there):
// each is loaded through load_input, as `prismcad info` and the viewer load it, voxelized into the
// default canonical 64³ frame, and checked against the part's analytic volume, against known interior
// and exterior points, and for warnings that name what is wrong with the file.
//
// Volume tolerance: 3% of the analytic volume at 64³ (the longest side spans 60 voxels; 3% is the
// volume of a layer 0.13 to 0.26 voxels thick over these parts' surfaces). The inside count times
// the voxel volume can differ from the true volume only through voxels the surface cuts. The faces
// here are axis-aligned: a face between two planes of voxel centres contributes no error when it lies
// half-way and at most half a voxel layer of its area otherwise; a face lying on a plane of voxel
// centres (this frame puts y = 0, 10, 20, 30 and x = 15, 25 of the holed box and y = 0, 10, 30 of the
// L-bracket on one) makes those centres ties, decided by rounding in the last bit, each tie layer
// counting wholly in or out.
// Measured: +1.68% for the holed box (its tie layers mostly fall inside), +1.11% for the L-bracket,
// 0.00% for the cubes and the box with a void (all faces half-way between centres). 3% is above that
// and below the failures it is there for: a shell or region decided by the wrong rule (the void
// counted solid is +3.8%, one of the two bodies lost is -11%, the hole filled is +9%). The every-voxel
// check below is the precise one: each voxel not on the surface must have the exact sign and, within
// 0.01 voxels, the exact distance of the part.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/input/load_input.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/voxelize.h"

using namespace prismcad;

namespace {

const std::string kData = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/mesh/";
constexpr double kVolumeTolerance = 0.03;

/// A part as a union of cells of an axis-aligned lattice (as the generator builds it): its exact
/// signed distance is the distance to the occupied cells outside and minus the distance to the empty
/// cells (the lattice extended to infinity on every side) inside.
struct Lattice {
  std::vector<double> lines[3];
  std::vector<std::array<int, 3>> cells;

  bool occupied(int i, int j, int k) const {
    for (const auto& c : cells)
      if (c[0] == i && c[1] == j && c[2] == k) return true;
    return false;
  }
  static double box_distance(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double e = std::max({lo[a] - p[a], 0.0, p[a] - hi[a]});
      d2 += e * e;
    }
    return std::sqrt(d2);
  }
  /// Exact signed distance, negative inside.
  double sdf(const Vec3d& p) const {
    const double inf = 1e30;
    double out = inf, in = inf;
    const int n[3] = {int(lines[0].size()), int(lines[1].size()), int(lines[2].size())};
    // Cells -1 .. n - 1 along each axis: -1 and n - 1 are the unbounded cells beyond the lattice.
    for (int i = -1; i < n[0]; ++i)
      for (int j = -1; j < n[1]; ++j)
        for (int k = -1; k < n[2]; ++k) {
          const int c[3] = {i, j, k};
          Vec3d lo, hi;
          for (int a = 0; a < 3; ++a) {
            lo[a] = c[a] < 0 ? -inf : lines[a][size_t(c[a])];
            hi[a] = c[a] + 1 >= n[a] ? inf : lines[a][size_t(c[a] + 1)];
          }
          const double d = box_distance(p, lo, hi);
          if (occupied(i, j, k)) out = std::min(out, d);
          else in = std::min(in, d);
        }
    return out > 0 ? out : -in;
  }
};

// The holed box: 40 x 30 x 20 with a 10 x 10 hole [15, 25] x [10, 20] through it along z.
const Lattice kHoledBox{{{0, 15, 25, 40}, {0, 10, 20, 30}, {0, 20}},
                        {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 1, 0}, {0, 2, 0}, {1, 2, 0}, {2, 2, 0}}};
// The L-bracket: [0, 40] x [0, 10] foot and [0, 10] x [10, 30] upright, z in [0, 20].
const Lattice kLBracket{{{0, 10, 40}, {0, 10, 30}, {0, 20}}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
const Lattice kTwoBodies{{{0, 20, 30, 40}, {0, 10, 20}, {0, 10, 20}},
                         {{0, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 1}, {2, 0, 0}}};
const Lattice kInternalVoid = [] {
  Lattice l{{{0, 10, 20, 30}, {0, 10, 20, 30}, {0, 10, 20, 30}}, {}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        if (i != 1 || j != 1 || k != 1) l.cells.push_back({i, j, k});
  return l;
}();
const Lattice kEdgeSharing{{{0, 20, 40}, {0, 20, 40}, {0, 20}}, {{0, 0, 0}, {1, 1, 0}}};

struct Case {
  const char* file;
  const Lattice* part;
  const char* format;  ///< InputFormat::name
  double volume;       ///< analytic, world units³
  std::vector<Vec3d> inside, outside;
  std::vector<const char*> warn;     ///< each must appear in some warning; none: no warnings at all
  std::vector<const char*> no_warn;  ///< none may appear in any warning
};

const std::vector<Vec3d> kHoledIn = {{5, 5, 10}, {35, 25, 10}, {20, 5, 10}, {20, 25, 3}, {10, 15, 17}, {30, 15, 2}};
const std::vector<Vec3d> kHoledOut = {{20, 15, 10}, {20, 15, 1}, {20, 15, 19}, {16, 11, 10}, {24, 19, 10}, {-1, 15, 10}, {20, 15, 21}};
// (25, 20) and (35, 25) lie in the L-bracket's notch, which a fan from (40, 0) covers.
const std::vector<Vec3d> kLIn = {{30, 5, 10}, {5, 25, 10}, {5, 5, 10}, {25, 5, 18}, {38, 8, 2}};
const std::vector<Vec3d> kLOut = {{25, 20, 10}, {35, 25, 10}, {20, 15, 5}, {12, 12, 10}, {15, 28, 18}};

std::vector<Case> cases() {
  return {
      {"dup_vertices_holed_box.stl", &kHoledBox, "stl-binary", 22000, kHoledIn, kHoledOut, {}, {}},
      {"dup_vertices_holed_box.obj", &kHoledBox, "obj", 22000, kHoledIn, kHoledOut, {}, {}},
      {"flipped_l_bracket.stl", &kLBracket, "stl-ascii", 12000, kLIn, kLOut, {"flipped", "unaffected"}, {"not closed"}},
      {"crack_holed_box.stl", &kHoledBox, "stl-binary", 22000,
       // (25, y, z): the voxel centres in the missing sliver of the top face.
       [] { auto v = kHoledIn; v.push_back({25, 5, 10}); v.push_back({25, 25, 17}); return v; }(), kHoledOut,
       {"not closed", "boundary edges", "odd number of times"}, {}},
      {"two_bodies.stl", &kTwoBodies, "stl-ascii", 9000, {{10, 10, 10}, {2, 18, 2}, {35, 5, 5}}, {{25, 5, 5}, {35, 15, 15}, {35, 5, 15}, {22, 10, 10}}, {}, {}},
      {"internal_void.obj", &kInternalVoid, "obj", 26000, {{5, 5, 5}, {15, 15, 5}, {15, 15, 25}, {25, 15, 15}, {15, 8, 15}},
       {{15, 15, 15}, {12, 12, 12}, {18, 15, 15}, {15, 18, 11}}, {}, {}},
      {"nonmanifold_edge.stl", &kEdgeSharing, "stl-binary", 16000, {{10, 10, 10}, {30, 30, 10}, {19, 19, 10}, {21, 21, 10}},
       {{30, 10, 10}, {10, 30, 10}, {21, 19, 10}, {19, 21, 10}}, {"non-manifold", "well defined"}, {"not closed"}},
      {"ngon_l_bracket.obj", &kLBracket, "obj", 12000, kLIn, kLOut, {}, {}},
      {"color_holed_box_binary.ply", &kHoledBox, "ply-binary-little-endian", 22000, kHoledIn, kHoledOut, {}, {}},
      {"color_l_bracket_ascii.ply", &kLBracket, "ply-ascii", 12000, kLIn, kLOut, {}, {}},
      {"bom_crlf_l_bracket.obj", &kLBracket, "obj", 12000, kLIn, kLOut, {}, {}},
      {"bom_crlf_holed_box.stl", &kHoledBox, "stl-ascii", 22000, kHoledIn, kHoledOut, {}, {}},
      {"doubled_l_bracket.stl", &kLBracket, "stl-ascii", 12000, kLIn, kLOut, {"28 triangles repeat another triangle"}, {"non-manifold"}},
  };
}

/// The sdf value of the voxel whose cell contains world point p (fails when p is outside the grid).
float value_at(const Grid3f& g, const Vec3d& p) {
  int idx[3];
  const int dims[3] = {g.nx(), g.ny(), g.nz()};
  for (int a = 0; a < 3; ++a) {
    idx[a] = int(std::floor((p[a] - g.origin()[a]) / g.spacing()[a]));
    EXPECT_TRUE(idx[a] >= 0 && idx[a] < dims[a]) << "point outside the grid along " << "xyz"[a];
    idx[a] = std::clamp(idx[a], 0, dims[a] - 1);
  }
  return g(idx[0], idx[1], idx[2]);
}

std::string joined(const std::vector<std::string>& w) {
  std::string s;
  for (const auto& x : w) s += "\n  " + x;
  return s.empty() ? " (none)" : s;
}

bool any_has(const std::vector<std::string>& w, const char* needle) {
  for (const auto& x : w)
    if (x.find(needle) != std::string::npos) return true;
  return false;
}

/// Every voxel against the exact signed distance of the part: the sign wherever the centre is not on
/// the surface (a centre on a face, to rounding, is a tie), the distance everywhere within 0.01 voxels
/// (the voxelizer is exact within its band and within 0.002 voxels beyond it; the crack moves the top
/// face's edges by 0.002 units, 0.003 voxels). Returns the number of voxels wrong in either.
size_t count_wrong_voxels(const Grid3f& g, const Lattice& part) {
  const double dist_tol = 0.01 * std::max({g.spacing().x, g.spacing().y, g.spacing().z});
  size_t wrong_sign = 0, wrong_distance = 0;
  double worst = 0;
  Vec3d worst_at;
  for (int i = 0; i < g.nx(); ++i)
    for (int j = 0; j < g.ny(); ++j)
      for (int k = 0; k < g.nz(); ++k) {
        const Vec3d p = g.voxel_center(i, j, k);
        const double want = part.sdf(p), got = g(i, j, k);
        const bool bad_sign = std::abs(want) > 1e-9 && (got < 0) != (want < 0);
        const double err = std::abs(std::abs(got) - std::abs(want));
        wrong_sign += bad_sign;
        wrong_distance += err > dist_tol;
        if (err > worst) { worst = err; worst_at = p; }
      }
  std::printf("  %dx%dx%d: %zu voxels of the wrong sign, %zu with a distance off by more than %.4f; worst %.4f at (%g, %g, %g)\n",
              g.nx(), g.ny(), g.nz(), wrong_sign, wrong_distance, dist_tol, worst, worst_at.x, worst_at.y, worst_at.z);
  EXPECT_EQ(wrong_sign, 0u);
  EXPECT_EQ(wrong_distance, 0u);
  return wrong_sign + wrong_distance;
}

}  // namespace

TEST(UntidyMeshes, VolumeInsideAndWarnings) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.file);
    auto in = load_input(kData + c.file);
    if (!in) {
      ADD_FAILURE() << in.error().message;
      continue;
    }
    EXPECT_EQ(in->kind, InputKind::Mesh);
    EXPECT_EQ(in->format, c.format);
    const Grid3f& g = in->sdf;
    ASSERT_EQ(g.nx(), 64);
    size_t inside = 0;
    for (float v : g.values()) inside += v < 0;
    const double voxel = g.spacing().x * g.spacing().y * g.spacing().z;
    const double vol = double(inside) * voxel;
    std::printf("%-28s inside %6zu voxels x %.5f = %9.1f, analytic %7.0f (%+.2f%%), %zu warnings%s\n", c.file, inside,
                voxel, vol, c.volume, 100.0 * (vol / c.volume - 1.0), in->warnings.size(), joined(in->warnings).c_str());
    EXPECT_NEAR(vol / c.volume, 1.0, kVolumeTolerance);
    for (const Vec3d& p : c.inside) EXPECT_LT(value_at(g, p), 0.0f) << "should be inside: " << p.x << " " << p.y << " " << p.z;
    for (const Vec3d& p : c.outside) EXPECT_GT(value_at(g, p), 0.0f) << "should be outside: " << p.x << " " << p.y << " " << p.z;
    EXPECT_EQ(count_wrong_voxels(g, *c.part), 0u);
    if (c.warn.empty()) EXPECT_TRUE(in->warnings.empty()) << "a well-formed part, no warning expected:" << joined(in->warnings);
    for (const char* w : c.warn) EXPECT_TRUE(any_has(in->warnings, w)) << "no warning says '" << w << "':" << joined(in->warnings);
    for (const char* w : c.no_warn) EXPECT_FALSE(any_has(in->warnings, w)) << "a warning says '" << w << "':" << joined(in->warnings);
  }
}

TEST(UntidyMeshes, ExactAtAnotherResolution) {
  // 47³: no face on a plane of voxel centres, the crack between two of them (missed by every ray).
  InputOptions opt;
  opt.resolution = 47;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.file);
    auto in = load_input(kData + c.file, opt);
    if (!in) {
      ADD_FAILURE() << in.error().message;
      continue;
    }
    ASSERT_EQ(in->sdf.nx(), 47);
    std::printf("%s\n", c.file);
    EXPECT_EQ(count_wrong_voxels(in->sdf, *c.part), 0u);
  }
}

TEST(UntidyMeshes, RaysAlongTheNonManifoldEdge) {
  // Voxel centres on integers: the z scanline at (20, 20) runs along the shared edge, and every x and
  // y scanline at 20 crosses it. The watertight ray test still counts each surface once.
  InputOptions opt;
  Box3d b;
  b.add({-0.5, -0.5, -0.5});
  b.add({39.5, 39.5, 39.5});
  opt.bounds = b;
  opt.resolution = 40;
  auto in = load_input(kData + "nonmanifold_edge.stl", opt);
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->sdf.spacing(), Vec3d(1, 1, 1));
  ASSERT_EQ(in->warnings.size(), 1u) << joined(in->warnings);
  EXPECT_NE(in->warnings[0].find("1 non-manifold edges"), std::string::npos) << in->warnings[0];
  EXPECT_EQ(count_wrong_voxels(in->sdf, kEdgeSharing), 0u);
  EXPECT_LT(value_at(in->sdf, {19, 19, 10}), 0.0f);
  EXPECT_LT(value_at(in->sdf, {21, 21, 10}), 0.0f);
  EXPECT_GT(value_at(in->sdf, {21, 19, 10}), 0.0f);
  EXPECT_GT(value_at(in->sdf, {19, 21, 10}), 0.0f);
}

TEST(UntidyMeshes, AnOpenSheetIsStillRejected) {
  // A single open quad (not closed at all): it reads, voxelizes to nothing inside, and load_input
  // refuses it as before; the voxelizer says why.
  const std::string path = kData + "quad_negative.obj";
  auto in = load_input(path);
  ASSERT_FALSE(in);
  EXPECT_NE(in.error().message.find(path + ": voxelizing gave a grid with nothing inside"), std::string::npos)
      << in.error().message;
  Expected<TriMesh> m = read_mesh(path);
  ASSERT_TRUE(m) << m.error().message;
  Expected<VoxelizeResult> r = voxelize_canonical(*m);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->inside_voxels, 0u);
  EXPECT_TRUE(any_has(r->warnings, "mesh is not closed: 4 boundary edges")) << joined(r->warnings);
  EXPECT_TRUE(any_has(r->warnings, "no voxel is inside the mesh")) << joined(r->warnings);
}
