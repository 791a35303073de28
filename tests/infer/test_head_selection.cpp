#include "core/infer/head_selection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/recipe/recipe.h"

using namespace prismcad;

namespace {

/// A canonical 64³ SDF of a box (exact distance), voxel units.
Grid3f box_sdf(Vec3d lo, Vec3d hi) {
  Grid3f g(64, 64, 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        Vec3d p = g.voxel_center(i, j, k), c = (lo + hi) * 0.5, h = (hi - lo) * 0.5;
        Vec3d q{std::abs(p.x - c.x) - h.x, std::abs(p.y - c.y) - h.y, std::abs(p.z - c.z) - h.z};
        Vec3d o{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
        g(i, j, k) = float(norm(o) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0));
      }
  return g;
}

ExtrusionNet light_net() {
  auto preset = ExtrusionNetOptions::preset("light");
  EXPECT_TRUE(preset);
  auto net = ExtrusionNet::create(*preset, 7);
  EXPECT_TRUE(net) << net.error().message;
  return *net;
}

}  // namespace

TEST(HeadSelection, OrientationSets) {
  EXPECT_EQ(orientation_set(OrientationSet::Paper3).size(), 3u);
  EXPECT_EQ(orientation_set(OrientationSet::Permutations6).size(), 6u);
  EXPECT_EQ(orientation_set(OrientationSet::All12).size(), 12u);
  EXPECT_EQ(*parse_orientation_set("12"), OrientationSet::All12);
  auto bad = parse_orientation_set("5");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("'5'"), std::string::npos);
}

TEST(HeadSelection, RanksEveryPairByBceAndMapsPhiBack) {
  ExtrusionNet net = light_net();
  Grid3f sdf = box_sdf({8, 14, 20}, {56, 50, 34});
  HeadSelectionOptions opt;
  opt.orientations = OrientationSet::Paper3;
  auto ranking = rank_heads(net, sdf, opt);
  ASSERT_TRUE(ranking) << ranking.error().message;
  ASSERT_EQ(ranking->pairs.size(), size_t(recipe_count()) * 3);
  std::vector<int> seen(size_t(recipe_count()) * 12, 0);
  for (size_t i = 0; i < ranking->pairs.size(); ++i) {
    const RankedHead& p = ranking->pairs[i];
    if (i > 0) EXPECT_LE(ranking->pairs[i - 1].result.bce, p.result.bce);
    ASSERT_GE(p.orientation_index, 0);
    EXPECT_EQ(all_orientations()[p.orientation_index], p.result.orient);
    ++seen[size_t(p.result.recipe) * 12 + p.orientation_index];
    EXPECT_GE(p.result.iou, 0.f);
    EXPECT_LE(p.result.iou, 1.f);
  }
  // Every (head, orientation) pair appears exactly once.
  int pairs = 0;
  for (int s : seen) {
    EXPECT_LE(s, 1);
    pairs += s;
  }
  EXPECT_EQ(pairs, recipe_count() * 3);
  // φ of a rotated pair maps back onto the input grid: its recomputed IoU with the input (in the input
  // frame) equals the IoU the network reported (in the recipe frame).
  for (const RankedHead& p : ranking->pairs) {
    if (p.result.orient.is_identity()) continue;
    Grid3f phi = phi_in_input_frame(p);
    ASSERT_EQ(phi.dims(), sdf.dims());
    size_t inter = 0, uni = 0;
    for (size_t v = 0; v < phi.size(); ++v) {
      bool a = phi[v] < 0, b = sdf[v] < 0;
      inter += a && b;
      uni += a || b;
    }
    double iou = uni ? double(inter) / double(uni) : 1.0;
    EXPECT_NEAR(iou, p.result.iou, 1e-4);
    break;
  }
}

TEST(HeadSelection, RanksByIouWithAPenaltyPerExtraExtrusion) {
  EXPECT_EQ(*parse_rank_criterion("bce"), RankCriterion::Bce);
  EXPECT_EQ(*parse_rank_criterion("iou"), RankCriterion::Iou);
  auto bad = parse_rank_criterion("loss");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("'loss'"), std::string::npos);

  // The score: IoU less the penalty for each extrusion beyond the first.
  HeadResult single, three;
  single.recipe = 0;  // A: one extrusion
  three.recipe = 6;   // G: three
  ASSERT_EQ(recipe_at(three.recipe).num_extrusions(), 3);
  single.iou = three.iou = 0.8f;
  EXPECT_NEAR(iou_rank_score(single), 0.8, 1e-6);
  EXPECT_NEAR(iou_rank_score(three), 0.8 - 2 * kExtrusionPenalty, 1e-6);

  ExtrusionNet net = light_net();
  Grid3f sdf = box_sdf({8, 14, 20}, {56, 50, 34});
  HeadSelectionOptions opt;
  opt.orientations = OrientationSet::Paper3;
  opt.rank = RankCriterion::Iou;
  auto by_iou = rank_heads(net, sdf, opt);
  ASSERT_TRUE(by_iou) << by_iou.error().message;
  ASSERT_EQ(by_iou->pairs.size(), size_t(recipe_count()) * 3);
  for (size_t i = 1; i < by_iou->pairs.size(); ++i)
    EXPECT_GE(iou_rank_score(by_iou->pairs[i - 1].result), iou_rank_score(by_iou->pairs[i].result));
  // The same pairs as the BCE ranking, in another order.
  opt.rank = RankCriterion::Bce;
  auto by_bce = rank_heads(net, sdf, opt);
  ASSERT_TRUE(by_bce);
  auto key = [](const RankedHead& p) { return p.result.recipe * 12 + p.orientation_index; };
  std::vector<int> a, b;
  for (const RankedHead& p : by_iou->pairs) a.push_back(key(p));
  for (const RankedHead& p : by_bce->pairs) b.push_back(key(p));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
}
