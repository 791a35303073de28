// Document tests of the network stages: opening ranks every (head, orientation) pair on the worker,
// select_head overrides the chosen pair (undoable) and the profiles downstream follow it.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <thread>

#include "core/document/command_json.h"
#include "core/document/document.h"
#include "core/recipe/orientation.h"
#include "core/recipe/recipe.h"

using namespace prismcad;

namespace {
const std::string kSample = std::string(PRISMCAD_ASSETS_DIR) + "/samples/bracket.npy";
const std::string kWeights = std::string(PRISMCAD_ASSETS_DIR) + "/weights/extrusion_net.pt";

DocumentOptions net_options(OrientationSet set = OrientationSet::Paper3) {
  DocumentOptions o;
  o.extrusion_weights = kWeights;
  o.heads.orientations = set;
  return o;
}

bool have_weights() { return std::filesystem::exists(kWeights); }

void open_and_wait(Document& d, const std::string& path) {
  ASSERT_TRUE(d.apply(cmd::Open{path}));
  d.wait_idle();
}
}  // namespace

TEST(DocumentHeads, NoWeightsNoRanking) {
  Document d;  // default options: no network
  open_and_wait(d, kSample);
  EXPECT_EQ(d.head_gallery(), nullptr);
  EXPECT_EQ(d.chosen_pair(), -1);
  EXPECT_FALSE(d.apply(cmd::SelectHead{1, 0}));
  ASSERT_TRUE(d.error());
  EXPECT_NE(d.error()->message.find("weights"), std::string::npos) << d.error()->message;
}

TEST(DocumentHeads, OpenRanksEveryPairBestFirstWithSurfacesAndProfiles) {
  if (!have_weights()) GTEST_SKIP() << "no " << kWeights;
  Document d(net_options(OrientationSet::Permutations6));
  open_and_wait(d, kSample);
  ASSERT_FALSE(d.error()) << d.error()->message;
  const HeadGallery* g = d.head_gallery();
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(g->ranking.pairs.size(), size_t(recipe_count() * 6));
  ASSERT_EQ(g->surfaces.size(), g->ranking.pairs.size());
  std::set<std::pair<int, int>> seen;
  for (size_t i = 0; i < g->ranking.pairs.size(); ++i) {
    const RankedHead& p = g->ranking.pairs[i];
    if (i > 0) {  // best first by the criterion in use: synthesis bits (the default), else BCE
      if (DocumentOptions().heads.rank == RankCriterion::Synthesis)
        EXPECT_LE(g->ranking.pairs[i - 1].synthesis_bits, p.synthesis_bits);
      else
        EXPECT_LE(g->ranking.pairs[i - 1].result.bce, p.result.bce);
    }
    EXPECT_FALSE(p.result.phi.empty());
    seen.insert({p.result.recipe, p.orientation_index});
  }
  EXPECT_EQ(seen.size(), g->ranking.pairs.size());
  // The best pair's surface lies in the model's frame (the bracket's grid: 0..64 voxels).
  ASSERT_FALSE(g->surfaces[0].empty());
  Box3d b = mesh_bounds(g->surfaces[0]);
  EXPECT_GT(b.lo.x, -1.0);
  EXPECT_LT(b.hi.x, 65.0);
  EXPECT_EQ(d.chosen_pair(), 0);
  const ProfileStage* ps = d.profiles();
  ASSERT_NE(ps, nullptr);
  EXPECT_EQ(ps->recipe, g->ranking.pairs[0].result.recipe);
  EXPECT_EQ(int(ps->extrusions.size()), recipe_at(ps->recipe).num_extrusions());
  for (const auto& e : ps->extrusions) {
    EXPECT_EQ(e.image.nu(), 128);
    EXPECT_EQ(e.start.size(), 64u);
    if (e.planes_ok) {
      EXPECT_LT(e.start_plane, e.end_plane);
    }
  }
}

TEST(DocumentHeads, EveryPairCarriesItsSynthesisScoreAndSynthesisRankingOrdersByIt) {
  if (!have_weights()) GTEST_SKIP() << "no " << kWeights;
  for (RankCriterion rank : {RankCriterion::Bce, RankCriterion::Synthesis}) {
    DocumentOptions o = net_options();
    o.heads.rank = rank;
    Document d(o);
    open_and_wait(d, kSample);
    ASSERT_FALSE(d.error()) << d.error()->message;
    const HeadGallery* g = d.head_gallery();
    ASSERT_NE(g, nullptr);
    ASSERT_EQ(g->ranking.pairs.size(), size_t(recipe_count() * 3));
    for (size_t i = 0; i < g->ranking.pairs.size(); ++i) {
      const RankedHead& p = g->ranking.pairs[i];
      EXPECT_GT(p.synthesis_bits, 0.0);
      if (i == 0) continue;
      const RankedHead& q = g->ranking.pairs[i - 1];
      if (rank == RankCriterion::Bce) {
        EXPECT_LE(q.result.bce, p.result.bce);
      } else {
        EXPECT_LE(q.synthesis_bits, p.synthesis_bits);
      }
    }
    // The bracket is a plate with a boss: under synthesis no single extrusion comes first.
    if (rank == RankCriterion::Synthesis) {
      EXPECT_GT(recipe_at(g->ranking.pairs[0].result.recipe).num_extrusions(), 1);
    }
  }
}

TEST(DocumentHeads, SelectHeadOverridesRecomputesProfilesAndUndoRestores) {
  if (!have_weights()) GTEST_SKIP() << "no " << kWeights;
  Document d(net_options());
  open_and_wait(d, kSample);
  const HeadGallery* g = d.head_gallery();
  ASSERT_NE(g, nullptr);
  const RankedHead& best = g->ranking.pairs[0];
  // Pick a pair of another recipe, ranked lower.
  size_t pick = 1;
  while (pick < g->ranking.pairs.size() && g->ranking.pairs[pick].result.recipe == best.result.recipe) ++pick;
  ASSERT_LT(pick, g->ranking.pairs.size());
  const int recipe = g->ranking.pairs[pick].result.recipe, orient = g->ranking.pairs[pick].orientation_index;
  const ProfileStage* before = d.profiles();
  ASSERT_NE(before, nullptr);

  ASSERT_TRUE(d.apply(cmd::SelectHead{recipe, orient}));
  EXPECT_EQ(d.state().head_recipe, recipe);
  EXPECT_EQ(d.profiles(), nullptr);  // recomputing on the worker
  d.wait_idle();
  ASSERT_NE(d.chosen_head(), nullptr);
  EXPECT_EQ(d.chosen_pair(), int(pick));
  EXPECT_EQ(d.chosen_head()->result.recipe, recipe);
  EXPECT_EQ(d.head_gallery(), g);  // the ranking itself is not recomputed
  ASSERT_NE(d.profiles(), nullptr);
  EXPECT_EQ(d.profiles()->recipe, recipe);
  EXPECT_EQ(d.profiles()->orientation, orient);
  EXPECT_EQ(int(d.profiles()->extrusions.size()), recipe_at(recipe).num_extrusions());

  ASSERT_TRUE(d.apply(cmd::Undo{}));
  d.wait_idle();
  EXPECT_EQ(d.state().head_recipe, -1);
  EXPECT_EQ(d.chosen_pair(), 0);
  ASSERT_NE(d.profiles(), nullptr);
  EXPECT_EQ(d.profiles()->recipe, best.result.recipe);
  ASSERT_TRUE(d.apply(cmd::Redo{}));
  d.wait_idle();
  EXPECT_EQ(d.chosen_pair(), int(pick));
}

TEST(DocumentHeads, SelectHeadRejectsPairsOutsideTheRankingAndKeepsState) {
  if (!have_weights()) GTEST_SKIP() << "no " << kWeights;
  Document d(net_options());
  open_and_wait(d, kSample);
  ASSERT_NE(d.head_gallery(), nullptr);
  EXPECT_FALSE(d.apply(cmd::SelectHead{18, 0}));
  ASSERT_TRUE(d.error());
  EXPECT_NE(d.error()->message.find("recipe index 18"), std::string::npos) << d.error()->message;
  // Orientation 1 of all_orientations() is not one of the paper's 3 unless it is listed there.
  int outside = -1;
  std::set<int> paper;
  for (const auto& o : paper_orientations()) paper.insert(orientation_index(o));
  for (int i = 0; i < int(all_orientations().size()) && outside < 0; ++i)
    if (!paper.count(i)) outside = i;
  ASSERT_GE(outside, 0);
  EXPECT_FALSE(d.apply(cmd::SelectHead{0, outside}));
  EXPECT_NE(d.error()->message.find("orientation"), std::string::npos) << d.error()->message;
  EXPECT_EQ(d.state().head_recipe, -1);
  EXPECT_EQ(d.chosen_pair(), 0);
  EXPECT_TRUE(d.can_undo());  // only the open is on the stack
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_EQ(d.model(), nullptr);
}

TEST(DocumentHeads, CancelStopsTheRanking) {
  if (!have_weights()) GTEST_SKIP() << "no " << kWeights;
  Document d(net_options());
  ASSERT_TRUE(d.apply(cmd::Open{kSample}));
  // Wait for the open to land (the ranking is then queued or running), then cancel.
  for (int i = 0; i < 20000 && !d.model(); ++i) {
    d.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_NE(d.model(), nullptr);
  ASSERT_TRUE(d.stages().heads.pending);
  ASSERT_TRUE(d.apply(cmd::Cancel{}));
  d.wait_idle();
  EXPECT_EQ(d.head_gallery(), nullptr);
  ASSERT_TRUE(d.stages().heads.error);
  EXPECT_EQ(d.stages().heads.error->kind, ErrorKind::Cancelled);
  EXPECT_EQ(d.message(), "head ranking cancelled");
  EXPECT_FALSE(d.error());  // cancelling is not an error to show
}

TEST(Script, SelectHeadParsesIdsIndicesAndNull) {
  auto s = parse_script(R"([{"select_head": {"recipe": "B", "orientation": 2}}, {"select_head": {"recipe": 4}},
                            {"select_head": null}, {"panel": "heads"}])");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->size(), 4u);
  auto* a = std::get_if<cmd::SelectHead>(&(*s)[0]);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->recipe, 1);
  EXPECT_EQ(a->orientation, 2);
  EXPECT_EQ(std::get<cmd::SelectHead>((*s)[1]).recipe, 4);
  EXPECT_EQ(std::get<cmd::SelectHead>((*s)[2]).recipe, -1);
  EXPECT_EQ(std::get<cmd::Panel>((*s)[3]).id, PanelId::Heads);
  EXPECT_EQ(command_to_json((*s)[0]), R"({"select_head":{"orientation":2,"recipe":"B"}})");
  auto back = parse_script("[" + command_to_json((*s)[0]) + "]");
  ASSERT_TRUE(back);
  EXPECT_EQ(std::get<cmd::SelectHead>((*back)[0]).recipe, 1);
  auto bad = parse_script(R"([{"select_head": {"recipe": "Z"}}])");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("Z"), std::string::npos) << bad.error().message;
}
