// Recipe table consistency, orientations and the CPU assembly of φ.
#include <gtest/gtest.h>

#include <set>

#include "core/recipe/assemble.h"
#include "core/recipe/orientation.h"
#include "core/recipe/recipe.h"

using namespace prismcad;

TEST(RecipeTable, EighteenRowsInOrder) {
  ASSERT_EQ(recipe_count(), 18);
  double share = 0;
  for (int i = 0; i < 18; ++i) {
    const Recipe& r = recipe_at(i);
    EXPECT_EQ(r.index, i);
    EXPECT_EQ(r.id, char('A' + i));
    ASSERT_GE(r.num_extrusions(), 1) << r.id;
    ASSERT_LE(r.num_extrusions(), 3) << r.id;
    EXPECT_EQ(r.extrusions[0].axis, Axis::Z) << r.id;
    EXPECT_EQ(r.extrusions[0].op, BoolOp::New) << r.id;
    bool seen_x = false;
    for (int e = 1; e < r.num_extrusions(); ++e) {
      EXPECT_NE(r.extrusions[e].op, BoolOp::New) << r.id;
      // the second direction that appears is x
      if (r.extrusions[e].axis == Axis::Y) {
        EXPECT_TRUE(seen_x) << r.id;
      }
      if (r.extrusions[e].axis == Axis::X) seen_x = true;
    }
    share += r.deepcad_share;
    EXPECT_EQ(recipe_index(std::string(1, r.id)).value(), i);
  }
  EXPECT_NEAR(share, 0.8037, 0.005);  // the paper: 80.37% of DeepCAD
  EXPECT_FALSE(recipe_index("S"));
  EXPECT_EQ(max_extrusions(), 3);
}

TEST(RecipeTable, SharedPlanesValid) {
  int total_shared = 0;
  for (const Recipe& r : all_recipes()) {
    int n = r.num_extrusions();
    int shared = 0;
    for (char c : r.shared_text) shared += (c == '=');
    total_shared += shared;
    EXPECT_EQ(r.num_arrays(), 2 * n - shared) << r.id;
    std::vector<int> uses(size_t(r.num_arrays()), 0);
    for (int e = 0; e < n; ++e) {
      for (const PlaneRef* p : {&r.extrusions[e].start, &r.extrusions[e].end}) {
        ASSERT_GE(p->array, 0) << r.id;
        ASSERT_LT(p->array, r.num_arrays()) << r.id;
        EXPECT_TRUE(p->sign == 1.0f || p->sign == -1.0f);
        uses[size_t(p->array)]++;
        // a shared array joins parallel extrusions only
        const EnvelopeArraySpec& owner = r.arrays[size_t(p->array)];
        EXPECT_EQ(r.extrusions[owner.extrusion].axis, r.extrusions[e].axis) << r.id;
        EXPECT_LE(owner.extrusion, e);
      }
    }
    for (int u : uses) EXPECT_GE(u, 1) << r.id;
    // the owner of each array uses it with sign +1 on its own side
    for (int a = 0; a < r.num_arrays(); ++a) {
      const EnvelopeArraySpec& o = r.arrays[size_t(a)];
      const PlaneRef& ref = o.side == PlaneSide::Start ? r.extrusions[o.extrusion].start : r.extrusions[o.extrusion].end;
      EXPECT_EQ(ref.array, a);
      EXPECT_EQ(ref.sign, 1.0f);
    }
  }
  EXPECT_EQ(total_shared, 18);
  // Spot checks against the recipe table: B's boss starts at the base's end, S1 = -E0.
  const Recipe& b = recipe_at(1);
  EXPECT_EQ(b.extrusions[1].start.array, b.extrusions[0].end.array);
  EXPECT_EQ(b.extrusions[1].start.sign, -1.0f);
  // C's cut shares the end plane with the same sign.
  const Recipe& c = recipe_at(2);
  EXPECT_EQ(c.extrusions[1].end.array, c.extrusions[0].end.array);
  EXPECT_EQ(c.extrusions[1].end.sign, 1.0f);
  // K: E2 = S0 (boss below the base), negated.
  const Recipe& k = recipe_at(10);
  EXPECT_EQ(k.extrusions[2].end.array, k.extrusions[0].start.array);
  EXPECT_EQ(k.extrusions[2].end.sign, -1.0f);
  // J: three axes z, x, y, all independent.
  const Recipe& j = recipe_at(9);
  EXPECT_EQ(j.num_arrays(), 6);
  EXPECT_EQ(j.extrusions[2].axis, Axis::Y);
}

TEST(RecipeTable, ProfileAxes) {
  EXPECT_EQ(profile_axes(Axis::Z), std::make_pair(Axis::X, Axis::Y));
  EXPECT_EQ(profile_axes(Axis::X), std::make_pair(Axis::Y, Axis::Z));
  EXPECT_EQ(profile_axes(Axis::Y), std::make_pair(Axis::Z, Axis::X));
}

TEST(Orientation, TwelveProperRotations) {
  const auto& all = all_orientations();
  ASSERT_EQ(all.size(), 12u);
  EXPECT_TRUE(all[0].is_identity());
  std::set<std::string> names;
  for (const auto& o : all) {
    EXPECT_EQ(orientation_determinant(o), 1) << o.name();
    EXPECT_FALSE(o.flip[0]) << o.name();
    names.insert(o.name());
    EXPECT_EQ(parse_orientation(o.name()).value(), o);
  }
  EXPECT_EQ(names.size(), 12u);
  auto perms = permutation_orientations();
  ASSERT_EQ(perms.size(), 6u);
  std::set<std::pair<int, int>> zx;
  for (const auto& o : perms) zx.insert({o.src[2], o.src[0]});
  EXPECT_EQ(zx.size(), 6u);
  auto paper = paper_orientations();
  ASSERT_EQ(paper.size(), 3u);
  for (const auto& o : paper) EXPECT_GE(orientation_index(o), 0) << o.name();
  EXPECT_EQ(paper[1].name(), "z=+y x=+x");
  EXPECT_EQ(paper[2].name(), "z=-x x=+z");
}

TEST(Orientation, GridRoundTripAndPointMapping) {
  Grid3f g(4, 5, 6);
  for (size_t i = 0; i < g.size(); ++i) g[i] = float(i);
  for (const auto& o : all_orientations()) {
    Grid3f r = to_recipe_frame(g, o);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(r.dim(a), g.dim(o.src[a]));
    Grid3f back = from_recipe_frame(r, o);
    ASSERT_EQ(back.dims(), g.dims());
    EXPECT_EQ(back.values(), g.values()) << o.name();
    // voxel centres map onto each other
    for (int t = 0; t < 20; ++t) {
      int i = t % r.nx(), j = (t * 7) % r.ny(), k = (t * 3) % r.nz();
      Vec3d p;
      for (int a = 0; a < 3; ++a) {
        double n = g.dim(o.src[a]);
        double rc = (a == 0 ? i : a == 1 ? j : k) + 0.5;
        p[o.src[a]] = o.flip[a] ? n - rc : rc;
      }
      Vec3d c = recipe_point_to_input(Vec3d(i + 0.5, j + 0.5, k + 0.5), o, g.nx());
      if (g.nx() == g.ny() && g.ny() == g.nz()) EXPECT_EQ(c, p);
      EXPECT_EQ(r(i, j, k), g(int(p.x), int(p.y), int(p.z))) << o.name();
    }
  }
  Orientation o = paper_orientations()[2];
  Vec3d p(10, 20, 30);
  Vec3d q = input_point_to_recipe(recipe_point_to_input(p, o), o);
  EXPECT_NEAR(q.x, p.x, 1e-12);
  EXPECT_NEAR(q.y, p.y, 1e-12);
  EXPECT_NEAR(q.z, p.z, 1e-12);
}

namespace {
// Binary (1 outside) 128² image of an axis-aligned rectangle [u0,u1]x[v0,v1] in voxel units.
Grid2f rect_image(double u0, double u1, double v0, double v1) {
  Grid2f im(128, 128, 1.0f);
  for (int p = 0; p < 128; ++p)
    for (int q = 0; q < 128; ++q) {
      double u = 0.5 + 0.5 * p, v = 0.5 + 0.5 * q;
      if (u > u0 && u < u1 && v > v0 && v < v1) im(p, q) = 0.0f;
    }
  return im;
}
size_t count(const Grid3u8& g) {
  size_t c = 0;
  for (size_t i = 0; i < g.size(); ++i) c += g[i] != 0;
  return c;
}
}  // namespace

TEST(Assembly, AverageDownsamplerRoundsOnlyCorners) {
  // The network's averaging downsampler on a binary box keeps every voxel but the 4 x 32 corner column
  // voxels (4 of 9 taps inside there), which is why ground truth uses centre sampling.
  const Recipe& a = recipe_at(0);
  std::vector<Grid2f> p = {signed_from_binary(rect_image(10, 30, 20, 44))};
  auto phi = assemble_phi(a, p, {signed_from_binary(start_array_from_plane(8))},
                          {signed_from_binary(end_array_from_plane(40))});
  ASSERT_TRUE(phi);
  size_t inside = 0;
  for (size_t i = 0; i < phi->size(); ++i) inside += (*phi)[i] < 0;
  EXPECT_EQ(inside, size_t(20 * 24 * 32 - 4 * 32));
  EXPECT_GT((*phi)(10, 20, 20), 0);  // corner column
  EXPECT_LT((*phi)(11, 20, 20), 0);
  EXPECT_FLOAT_EQ((*phi)(15, 30, 20), -1.0f);  // interior: mean of 9 taps of -1
}

TEST(Assembly, DownsampleConstantAndSymmetric) {
  Grid2f im(128, 128, 2.0f);
  Grid2f d = downsample_profile(im, 1.0f / 9);
  ASSERT_EQ(d.nu(), 64);
  EXPECT_FLOAT_EQ(d(10, 20), 2.0f);
  EXPECT_FLOAT_EQ(d(0, 20), 2.0f * 6 / 9);  // zero padding at the border
  Grid2f d3 = downsample_profile(im, 1.0f / 3);
  EXPECT_FLOAT_EQ(d3(10, 20), 6.0f);
}

TEST(Assembly, SingleBoxExactVoxels) {
  // A: box u in (10, 30), v in (20, 44), z in [8, 40] -> 20 x 24 x 32 voxels.
  const Recipe& a = recipe_at(0);
  auto occ = voxelize_recipe(a, {rect_image(10, 30, 20, 44)}, {{8.0, 40.0}});
  ASSERT_TRUE(occ) << occ.error().message;
  EXPECT_EQ(count(*occ), size_t(20 * 24 * 32));
  EXPECT_TRUE((*occ)(10, 20, 8));
  EXPECT_FALSE((*occ)(9, 20, 8));
  EXPECT_FALSE((*occ)(10, 20, 7));
  EXPECT_TRUE((*occ)(29, 43, 39));
  EXPECT_FALSE((*occ)(29, 43, 40));
}

TEST(Assembly, BossOnTopSharesThePlane) {
  // B: base z in [8, 30], boss from the base's top (shared plane) to 50. The arrays the network
  // decodes are S0, E0, E1; S1 = -E0.
  const Recipe& b = recipe_at(1);
  ASSERT_EQ(b.num_arrays(), 3);
  std::vector<std::vector<float>> arrays(3);
  arrays[0] = signed_from_binary(start_array_from_plane(8));
  arrays[1] = signed_from_binary(end_array_from_plane(30));
  arrays[2] = signed_from_binary(end_array_from_plane(50));
  std::vector<Grid2f> prof = {signed_from_binary(rect_image(4, 60, 4, 60)), signed_from_binary(rect_image(20, 40, 20, 40))};
  AssemblyOptions centre;
  centre.centre_sample = true;
  auto phi = assemble_phi_from_arrays(b, prof, arrays, centre);
  ASSERT_TRUE(phi);
  size_t inside = 0;
  for (size_t i = 0; i < phi->size(); ++i) inside += (*phi)[i] < 0;
  EXPECT_EQ(inside, size_t(56 * 56 * 22 + 20 * 20 * 20));
  // No gap and no overlap: slice 30 (just above the base) is boss, slice 29 is base.
  EXPECT_LT((*phi)(30, 30, 30), 0);
  EXPECT_LT((*phi)(5, 5, 29), 0);
  EXPECT_GT((*phi)(5, 5, 30), 0);
  EXPECT_GT((*phi)(30, 30, 50), 0);
}

TEST(Assembly, CutFromTopAndOrthogonalAxes) {
  // C: plate z in [10, 40], pocket from z = 25 to the shared top plane.
  const Recipe& c = recipe_at(2);
  auto occ = voxelize_recipe(c, {rect_image(4, 60, 4, 60), rect_image(20, 40, 20, 40)}, {{10, 40}, {25, 40}});
  ASSERT_TRUE(occ);
  EXPECT_EQ(count(*occ), size_t(56 * 56 * 30 - 20 * 20 * 15));
  EXPECT_FALSE((*occ)(30, 30, 30));
  EXPECT_TRUE((*occ)(30, 30, 20));
  // E: orthogonal cut along x: the profile's (u, v) are (y, z); cut y in (28, 36), z in (30, 60),
  // x in [0, 64]: a slot through the top of a block.
  const Recipe& e = recipe_at(4);
  auto occ2 = voxelize_recipe(e, {rect_image(8, 56, 8, 56), rect_image(28, 36, 30, 60)}, {{8, 40}, {0, 64}});
  ASSERT_TRUE(occ2);
  EXPECT_EQ(count(*occ2), size_t(48 * 48 * 32 - 48 * 8 * 10));
  EXPECT_FALSE((*occ2)(20, 30, 35));  // x = 20, y = 30, z = 35 is in the slot
  EXPECT_TRUE((*occ2)(20, 20, 35));
  EXPECT_TRUE((*occ2)(20, 30, 25));
  // J's third extrusion runs along y: profile (u, v) = (z, x).
  const Recipe& j = recipe_at(9);
  auto occ3 = voxelize_recipe(j, {rect_image(8, 56, 8, 56), rect_image(0, 64, 0, 0), rect_image(30, 50, 0, 64)},
                              {{8, 40}, {0, 64}, {0, 64}});
  ASSERT_TRUE(occ3);
  EXPECT_FALSE((*occ3)(20, 20, 35));  // z = 35 within (30, 50): cut through along y
  EXPECT_TRUE((*occ3)(20, 20, 25));
}

TEST(Assembly, WrongSizesAreErrors) {
  const Recipe& b = recipe_at(1);
  auto r = assemble_phi_from_arrays(b, {Grid2f(128, 128)}, {{}, {}, {}});
  EXPECT_FALSE(r);
  auto r2 = voxelize_recipe(b, {Grid2f(64, 64), Grid2f(128, 128)}, {{0, 1}, {1, 2}});
  ASSERT_FALSE(r2);
  EXPECT_NE(r2.error().message.find("profile 0"), std::string::npos);
}
