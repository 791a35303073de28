// Synthetic training data: loop library, determinism, every recipe, ground truth, input SDF, rounding.
#include <gtest/gtest.h>

#include <cmath>

#include "core/data/synth.h"
#include "core/recipe/assemble.h"
#include "core/voxel/rounding.h"

namespace prismcad::test {

std::shared_ptr<const LoopLibrary> exact_library();  // test_synth_fixture.cpp
std::shared_ptr<const LoopLibrary> asset_library();

namespace {

long count_inside(const Grid3f& sdf) {
  long n = 0;
  for (size_t i = 0; i < sdf.size(); ++i) n += sdf[i] < 0;
  return n;
}

TEST(SynthLoops, ExactLibraryWeightsFollowThePaper) {
  auto lib = exact_library();
  ASSERT_EQ(lib->family_count(), 4);
  double total = 0;
  for (int f = 0; f < lib->family_count(); ++f) total += lib->family_weight(f);
  EXPECT_NEAR(total, 1.0, 1e-12);
  const double c = lib->family_weight(lib->find_family("circle")), r = lib->family_weight(lib->find_family("rectangle"));
  EXPECT_NEAR(c / r, 0.4153 / 0.2597, 1e-9);
  EXPECT_NEAR(lib->family_weight(lib->find_family("slot")) / c, 0.0075 / 0.4153, 1e-9);
  // Drawn frequencies follow the weights.
  SynthRng rng(5);
  std::vector<int> n(4, 0);
  for (int i = 0; i < 20000; ++i) ++n[size_t(lib->sample_family(rng))];
  for (int f = 0; f < 4; ++f) EXPECT_NEAR(n[f] / 20000.0, lib->family_weight(f), 0.01);
}

TEST(SynthLoops, AssetLibraryHasEveryFamilyWithAFloor) {
  auto lib = asset_library();
  ASSERT_GE(lib->find_family("circle"), 0);
  ASSERT_GE(lib->find_family("rectangle"), 0);
  for (int f = 0; f < lib->family_count(); ++f) EXPECT_GE(lib->family_weight(f), 0.004) << lib->family_name(f);
  EXPECT_GT(lib->family_weight(lib->find_family("circle")), 0.3);
}

TEST(SynthRecipes, WeightsAreFlooredAndNormalised) {
  SynthOptions opt;
  auto w = recipe_weights(opt);
  ASSERT_EQ(w.size(), 18u);
  double total = 0;
  for (double x : w) total += x;
  EXPECT_NEAR(total, 1.0, 1e-12);
  for (double x : w) EXPECT_GE(x, 0.02 / 1.2);
  EXPECT_GT(w[0], 0.4);  // A still dominates
}

TEST(Synth, SameSeedAndIndexGiveTheSameSample) {
  SynthGenerator gen(exact_library(), SynthOptions{});
  auto a = gen.generate(1, 3), b = gen.generate(1, 3), c = gen.generate(1, 4);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->sample.recipe, b->sample.recipe);
  EXPECT_EQ(a->sample.input_sdf.values(), b->sample.input_sdf.values());
  EXPECT_EQ(a->sample.target.values(), b->sample.target.values());
  ASSERT_EQ(a->sample.profiles.size(), b->sample.profiles.size());
  for (size_t i = 0; i < a->sample.profiles.size(); ++i)
    EXPECT_EQ(a->sample.profiles[i].values(), b->sample.profiles[i].values());
  EXPECT_EQ(a->info.to_json(), b->info.to_json());
  EXPECT_NE(a->sample.target.values(), c->sample.target.values());
}

// Checks that must hold for every sample: sizes, ground truth = per-extrusion voxelization, shared
// planes, sign agreement of the unrounded SDF, and its zero crossings at the planes along z.
void check_sample(const SynthResult& r) {
  const Sample& s = r.sample;
  const Recipe& rec = recipe_at(s.recipe);
  // Sizes (validate_sample, which lives in pc_net, is checked in test_synth_io).
  ASSERT_EQ(s.input_sdf.dims(), (std::array<int, 3>{64, 64, 64}));
  ASSERT_EQ(s.target.dims(), (std::array<int, 3>{64, 64, 64}));
  ASSERT_EQ(int(s.profiles.size()), rec.num_extrusions());
  ASSERT_EQ(int(s.starts.size()), rec.num_extrusions());
  ASSERT_EQ(int(s.ends.size()), rec.num_extrusions());
  for (int i = 0; i < rec.num_extrusions(); ++i) {
    ASSERT_EQ(s.profiles[size_t(i)].dims(), (std::array<int, 2>{128, 128}));
    ASSERT_EQ(s.starts[size_t(i)].size(), 64u);
    ASSERT_EQ(s.ends[size_t(i)].size(), 64u);
  }
  // Target = independent per-extrusion voxelization of the exact model.
  const Grid3u8 occ = combine_occupancies(s.recipe, extrusion_occupancies(r.model, s.profiles));
  EXPECT_EQ(occ.values(), s.target.values()) << rec.id;
  // Shared planes: the arrays of a shared plane are the same array up to the recipe's sign.
  for (int i = 0; i < rec.num_extrusions(); ++i) {
    for (int side = 0; side < 2; ++side) {
      const PlaneRef& ref = side == 0 ? rec.extrusions[i].start : rec.extrusions[i].end;
      const EnvelopeArraySpec& owner = rec.arrays[size_t(ref.array)];
      const auto& own = owner.side == PlaneSide::Start ? s.starts[size_t(owner.extrusion)] : s.ends[size_t(owner.extrusion)];
      const auto& mine = side == 0 ? s.starts[size_t(i)] : s.ends[size_t(i)];
      const auto so = signed_from_binary(own), sm = signed_from_binary(mine);
      for (int k = 0; k < 64; ++k) EXPECT_EQ(sm[k], ref.sign * so[k]) << rec.id << " extrusion " << i << " side " << side;
    }
  }
  // Sign agreement (unrounded).
  long agree = 0;
  for (size_t i = 0; i < s.target.size(); ++i) agree += (s.input_sdf[i] < 0) == (s.target[i] != 0);
  EXPECT_GE(double(agree) / double(s.target.size()), 0.99) << rec.id;
  // Along z, every change of the target between slices k and k+1 has the SDF's zero crossing within
  // half a voxel of the boundary k+1 (planes are integers; crossings from x / y profiles are too).
  int transitions = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k + 1 < 64; ++k) {
        if (s.target(i, j, k) == s.target(i, j, k + 1)) continue;
        const float a = s.input_sdf(i, j, k), b = s.input_sdf(i, j, k + 1);
        if ((a < 0) == (b < 0)) continue;  // the rare disagreeing voxels
        const double zc = k + 0.5 + a / (a - b);
        EXPECT_NEAR(zc, k + 1.0, 0.5 + 1e-4) << rec.id << " column " << i << "," << j;
        ++transitions;
      }
  EXPECT_GT(transitions, 0);
}

TEST(Synth, EveryRecipeCanBeGeneratedAndIsConsistent) {
  SynthOptions opt;
  opt.rounding = 0;
  for (int r = 0; r < recipe_count(); ++r) {
    opt.force_recipe = r;
    SynthGenerator gen(asset_library(), opt);
    auto res = gen.generate(11, uint64_t(r));
    ASSERT_TRUE(bool(res)) << res.error().message;
    EXPECT_EQ(res->sample.recipe, r);
    EXPECT_EQ(res->info.rounding, 0.0);
    check_sample(*res);
  }
}

TEST(Synth, SingleExtrusionFacesAreExactlyAtThePlanes) {
  SynthOptions opt;
  opt.rounding = 0;
  opt.force_recipe = 0;
  SynthGenerator gen(exact_library(), opt);
  for (uint64_t idx = 0; idx < 3; ++idx) {
    auto res = gen.generate(21, idx);
    ASSERT_TRUE(bool(res));
    const double s0 = res->model.extrusions[0].start, e0 = res->model.extrusions[0].end;
    EXPECT_EQ(s0, std::round(s0));
    EXPECT_EQ(e0, std::round(e0));
    const Grid3f& sdf = res->sample.input_sdf;
    int checked = 0;
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 64; ++j) {
        const int kt = int(e0) - 1;  // last slice inside
        if (!res->sample.target(i, j, kt) || sdf(i, j, kt) > -0.4999f) continue;  // face, not near a side
        const float a = sdf(i, j, kt), b = sdf(i, j, kt + 1);
        EXPECT_NEAR(kt + 0.5 + a / (a - b), e0, 1e-3);
        ++checked;
      }
    EXPECT_GT(checked, 20);
    // Its extent is the canonical one: the longest side spans [2, 62].
    auto [lo, hi] = model_bounds(res->model);
    EXPECT_NEAR(std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}), 60.0, 0.51);
  }
}

TEST(Synth, RoundingReducesTheVolumeMonotonically) {
  SynthOptions opt;
  opt.rounding = 0;
  opt.force_recipe = 1;  // B: a boss on a plate
  SynthGenerator gen(exact_library(), opt);
  auto res = gen.generate(31, 0);
  ASSERT_TRUE(bool(res));
  const Grid3f& sdf = res->sample.input_sdf;
  double prev = sdf_volume(sdf);
  for (double r : {1.6, 3.7, 5.8, 8.0}) {
    const Grid3f rounded = round_sdf(sdf, r);
    const double v = sdf_volume(rounded);
    EXPECT_LE(v, prev + 1e-6) << r;
    if (r == 1.6) {
      EXPECT_LT(v, prev);
    }
    prev = v;
  }
  // build() with a radius is round_sdf of the unrounded input.
  auto built = gen.build(res->model, 3.7);
  ASSERT_TRUE(bool(built));
  EXPECT_EQ(built->input_sdf.values(), round_sdf(sdf, 3.7).values());
  EXPECT_EQ(built->target.values(), res->sample.target.values());  // the target is never rounded
}

TEST(Synth, DrawnRadiusIsLoweredOnlyWhenTheInputWouldVanish) {
  SynthOptions opt;
  opt.rounding_radii = {8.0};  // only the largest radius
  SynthGenerator gen(exact_library(), opt);
  for (uint64_t idx = 0; idx < 4; ++idx) {
    auto res = gen.generate(41, idx);
    ASSERT_TRUE(bool(res));
    EXPECT_EQ(res->info.rounding_drawn, 8.0);
    long target = 0;
    for (size_t i = 0; i < res->sample.target.size(); ++i) target += res->sample.target[i];
    if (res->info.rounding < 8.0) {
      EXPECT_EQ(res->info.rounding, 0.0);  // the only smaller radius is "none"
      EXPECT_EQ(res->sample.input_sdf.values(), model_sdf(res->model).values());
    } else {
      EXPECT_GE(double(count_inside(res->sample.input_sdf)), 0.5 * double(target));
    }
  }
}

}  // namespace
}  // namespace prismcad::test
