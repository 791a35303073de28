// Pair search by synthesis (core/infer/pair_search.h) on built parts and the bundled samples: the
// symmetry classes, the loop count of a mask, and the description length choosing the recipe a part
// was designed as.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <map>
#include <set>

#include "core/infer/pair_search.h"
#include "core/infer/reconstruct_stages.h"
#include "core/infer/refine_model.h"
#include "core/input/load_input.h"
#include "core/recipe/recipe.h"
#include "core/voxel/normalize.h"

namespace prismcad {
namespace {

namespace {
std::string asset(const std::string& rel) { return std::string(PRISMCAD_ASSETS_DIR) + "/" + rel; }

}  // namespace
Grid3f canonical_sample(const std::string& name) {
  auto in = load_input(asset(name));
  EXPECT_TRUE(in) << name;
  auto c = to_canonical(in->sdf);
  EXPECT_TRUE(c) << name;
  return c ? c->sdf : Grid3f();
}

}  // namespace
int id(char c) { return *recipe_index(std::string(1, c)); }

namespace {
TEST(PairSearch, SymmetryClassesAreTheHeadersCount) {
  std::set<std::string> keys;
  std::map<int, std::set<std::string>> per_recipe;
  for (int r = 0; r < recipe_count(); ++r)
    for (const Orientation& o : all_orientations()) {
      keys.insert(pair_symmetry_key(r, o));
      per_recipe[r].insert(pair_symmetry_key(r, o));
    }
  EXPECT_EQ(keys.size(), 100u);
  EXPECT_EQ(per_recipe[id('A')].size(), 3u);   // the axis only
  EXPECT_EQ(per_recipe[id('B')].size(), 3u);   // the axis: a boss on a plate is a plate on a boss
  EXPECT_EQ(per_recipe[id('D')].size(), 6u);   // the axis and which way the common start faces
  EXPECT_EQ(per_recipe[id('E')].size(), 6u);   // the base's axis and the cut's
  EXPECT_EQ(per_recipe[id('F')].size(), 3u);   // two joined: the pair of axes
  EXPECT_EQ(per_recipe[id('N')].size(), 1u);   // three orthogonal joins
  EXPECT_EQ(per_recipe[id('J')].size(), 3u);   // the base's axis; the two cuts commute
  EXPECT_EQ(per_recipe[id('M')].size(), 12u);
}

TEST(PairSearch, MaskLoopsCountOutersAndHolesButNotSpecks) {
  std::vector<uint8_t> m(64 * 64, 0);
  auto box = [&](int u0, int u1, int v0, int v1, uint8_t val) {
    for (int u = u0; u < u1; ++u)
      for (int v = v0; v < v1; ++v) m[size_t(u * 64 + v)] = val;
  };
  box(10, 40, 10, 40, 1);  // a plate
  box(15, 20, 15, 20, 0);  // a hole
  box(30, 35, 30, 35, 0);  // another
  box(50, 60, 50, 60, 1);  // a second component
  box(2, 4, 2, 4, 1);      // a 4-pixel speck
  EXPECT_EQ(count_mask_loops(m, 8), 4);
  EXPECT_EQ(count_mask_loops(m, 1), 5);
}

TEST(PairSearch, TheBracketNeedsTwoExtrusionsAndAChangedSymmetricPairScoresTheSame) {
  const Grid3f sdf = canonical_sample("samples/bracket.npy");
  auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  auto pairs = synthesize_pairs(sdf);
  const double cpu_ms = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(pairs) << pairs.error().message;
  ASSERT_EQ(pairs->size(), 216u);
  std::printf("synthesis of 216 pairs (100 distinct): %.0f ms wall, %.0f ms CPU\n", ms, cpu_ms);
  size_t distinct = 0;
  double best_a = 1e300, best_b = 1e300;
  for (size_t i = 0; i < pairs->size(); ++i) {
    const PairSynthesis& p = (*pairs)[i];
    if (p.same_as < 0) {
      ++distinct;
      EXPECT_EQ(i + 1, distinct) << "the distinct pairs come first";
      if (i > 0) {
        EXPECT_GE(p.bits, (*pairs)[i - 1].bits) << "lowest bits first";
      }
      EXPECT_NEAR(p.bits, synthesis_bits(p.soft, p.extrusions, p.loops, {}), 1e-9);
    } else {
      ASSERT_LT(size_t(p.same_as), distinct);
      EXPECT_EQ(p.bits, (*pairs)[size_t(p.same_as)].bits);
    }
    if (recipe_at(p.recipe).id == 'A') best_a = std::min(best_a, p.bits);
    if (recipe_at(p.recipe).id == 'B') best_b = std::min(best_b, p.bits);
  }
  EXPECT_EQ(distinct, 100u);
  // One extrusion leaves out the boss or the plate: thousands of voxels. The boss on the plate explains
  // them for 2 planes and 2 loops.
  EXPECT_LT(best_b + 2000, best_a);
  EXPECT_GE(pairs->front().extrusions, 2);
  // Symmetry checked by computing it: B upside down (o2) scores as B (o0), as the classes say.
  std::vector<double> iou;
  for (int o : {0, 2}) {
    auto fit = fit_recipe_masks(id('B'), all_orientations()[size_t(o)], sdf);
    ASSERT_TRUE(fit);
    std::printf("B/o%d mask fit IoU %.4f\n", o, fit->iou);
    iou.push_back(fit->iou);
  }
  EXPECT_GT(iou[0], 0.97);
  EXPECT_NEAR(iou[0], iou[1], 0.002);
  EXPECT_EQ(pair_symmetry_key(id('B'), all_orientations()[0]), pair_symmetry_key(id('B'), all_orientations()[2]));
  EXPECT_NE(pair_symmetry_key(id('D'), all_orientations()[0]), pair_symmetry_key(id('D'), all_orientations()[2]));
}

TEST(PairSearch, AWrongVoxelCostsHowClearlyItIsInOrOut) {
  Grid3f sdf(64, 64, 64, 1.0f);
  sdf(10, 10, 10) = -3.0f;  // clearly inside
  sdf(11, 10, 10) = -0.2f;  // on the surface
  sdf(12, 10, 10) = 0.25f;  // half a band out
  const Grid3f w = surface_weights(sdf, 0.5);
  EXPECT_FLOAT_EQ(w(10, 10, 10), 1.0f);
  EXPECT_NEAR(w(11, 10, 10), 0.4, 1e-6);
  EXPECT_NEAR(w(12, 10, 10), 0.5, 1e-6);
  EXPECT_FLOAT_EQ(surface_weights(sdf, 0)(11, 10, 10), 1.0f);
  const Grid3u8 input = ModelVoxelizer::input_occupancy(sdf);
  Grid3u8 model(64, 64, 64, 0);  // misses the two inside voxels, adds the one outside
  model(12, 10, 10) = 1;
  EXPECT_NEAR(soft_errors(model, input, w), 1.0 + 0.4 + 0.5, 1e-6);
  EXPECT_NEAR(soft_errors(model, input, surface_weights(sdf, 0)), 3.0, 1e-9);
  EXPECT_NEAR(soft_errors(input, input, w), 0.0, 1e-12);
}

// A disc whose top face passes through the centres of a voxel layer: which of that layer's voxels are
// inside is up to the grid's rounding (here the half with x < 32). Counting every wrong voxel, a boss
// of that half disc one layer high explains them more cheaply than their count; with the surface band
// they cost nothing, and one extrusion is the best explanation, as designed.
TEST(PairSearch, ALayerOnTheSurfaceIsNoReasonForASecondExtrusion) {
  Grid3f sdf(64, 64, 64, 1.0f);
  const double top = 40.5;  // the centres of layer 40
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double r = std::hypot(i + 0.5 - 32.0, j + 0.5 - 32.0) - 20.0;
        const double z = std::max(12.0 - (k + 0.5), (k + 0.5) - top);
        double d = std::max(r, z);
        if (k == 40 && r < 0) d = i < 32 ? -0.01 : 0.01;
        sdf(i, j, k) = float(d);
      }
  auto best_extrusions = [&](double band) {
    SynthesisOptions o;
    o.surface_band = band;
    auto pairs = synthesize_pairs(sdf, o);
    EXPECT_TRUE(pairs);
    return pairs ? pairs->front().extrusions : -1;
  };
  EXPECT_EQ(best_extrusions(0.0), 2);
  EXPECT_EQ(best_extrusions(0.5), 1);
}

TEST(PairSearch, ABoxIsFittedAsOneExtrusionAlongEachOfItsAxes) {
  // A 40 x 30 x 10 box: one rectangle extruded along any of its axes explains it exactly, with as
  // many loops and wrong voxels. Those are not the same explanation (only the one through the
  // plate's thickness is its outline), so the pairs chosen for fitting run along all three axes.
  Grid3f sdf(64, 64, 64, 1.0f);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double x = i + 0.5, y = j + 0.5, z = k + 0.5;
        sdf(i, j, k) = float(std::max({12.0 - x, x - 52.0, 17.0 - y, y - 47.0, 27.0 - z, z - 37.0}));
      }
  ReconstructOptions opt;
  HeadRanking ranking;
  auto chosen = reconstruct_stages::synthesis_pairs(sdf, opt, ranking);
  ASSERT_TRUE(chosen) << chosen.error().message;
  std::set<int> axes;
  for (const reconstruct_stages::SynthesizedPair& p : *chosen) {
    EXPECT_EQ(p.extrusions, 1);
    EXPECT_EQ(p.z_axis, ranking.pairs[size_t(p.pair)].result.orient.src[2]);
    axes.insert(p.z_axis);
  }
  EXPECT_EQ(axes.size(), 3u);
}

TEST(PairSearch, ABadGridIsAnError) {
  EXPECT_FALSE(synthesize_pairs(Grid3f(32, 32, 32, 1.0f)));
}

}  // namespace
}  // namespace prismcad
