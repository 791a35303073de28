// The shipped extrusion network on the first parts of the held-out test stream (test seed 2000001,
// never trained on), each turned into orientation k mod 12 as `prismcad eval-heads` does: the selected
// pair's voxel IoU with the unrounded target must stay at what the shipped weights measured.
//
// The parts are generated, not stored (1.3 MB each as .npy): the generator is deterministic from
// (seed, index), and the test pins each part's recipe, rounding radius and target volume, so a change
// of the generator fails here instead of silently moving the samples.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/data/synth.h"
#include "core/data/synth_loops.h"
#include "core/infer/head_selection.h"
#include "core/recipe/recipe.h"
#include "core/voxel/occupancy.h"

using namespace prismcad;

namespace {

const std::string kAssets = PRISMCAD_ASSETS_DIR;

struct Pinned {
  char recipe;
  double rounding;
  long target_voxels;
};

}  // namespace

TEST(ShippedNetwork, SelectedPairsOfTheFirstTestPartsReachTheMeasuredIoU) {
  const std::string weights = kAssets + "/weights/extrusion_net.pt";
  if (!std::filesystem::exists(weights)) GTEST_SKIP() << "no " << weights;
  auto net = ExtrusionNet::load(weights);
  ASSERT_TRUE(net) << net.error().message;
  auto lib = LoopLibrary::load(kAssets);
  ASSERT_TRUE(lib) << lib.error().message;
  SynthGenerator gen(*lib, SynthOptions{});
  // The first 12 parts of the test stream.
  const Pinned pinned[] = {{'K', 0.0, 23699}, {'M', 1.6, 13950}, {'L', 1.6, 58080}, {'G', 1.6, 21832},
                           {'N', 5.8, 30992}, {'B', 3.7, 73267}, {'A', 0.0, 8424},   {'A', 0.0, 15456},
                           {'C', 1.6, 76784}, {'P', 0.0, 7664},  {'J', 1.6, 50599},  {'A', 0.0, 8664}};
  HeadSelectionOptions opt;
  opt.orientations = OrientationSet::Paper3;
  opt.keep_profiles = false;
  double sum = 0;
  for (int k = 0; k < 12; ++k) {
    auto s = gen.generate(kTestSeed, uint64_t(k));
    ASSERT_TRUE(s) << s.error().message;
    long voxels = 0;
    for (size_t i = 0; i < s->sample.target.size(); ++i) voxels += s->sample.target[i] != 0;
    EXPECT_EQ(recipe_at(s->info.recipe).id, pinned[k].recipe) << "test part " << k << ": the generator changed";
    EXPECT_EQ(s->info.rounding, pinned[k].rounding) << "test part " << k << ": the generator changed";
    EXPECT_NEAR(double(voxels), double(pinned[k].target_voxels), 0.005 * double(pinned[k].target_voxels))
        << "test part " << k << ": the generator changed";
    const Orientation& o = all_orientations()[size_t(k) % all_orientations().size()];
    auto ranking = rank_heads(*net, from_recipe_frame(s->sample.input_sdf, o), opt);
    ASSERT_TRUE(ranking) << ranking.error().message;
    auto iou_or = voxel_iou(occupancy_from_sdf(phi_in_input_frame(ranking->pairs.front())), from_recipe_frame(s->sample.target, o));
    ASSERT_TRUE(iou_or) << iou_or.error().message;
    const double iou = *iou_or;
    std::printf("part %d: selected %c/o%d, voxel IoU %.3f\n", k, recipe_at(ranking->pairs.front().result.recipe).id,
                ranking->pairs.front().orientation_index, iou);
    sum += iou;
  }
  // Measured with the shipped weights (step 12,500): 0.647; the weights of step 4,170 gave 0.511.
  std::printf("mean voxel IoU %.3f\n", sum / 12);
  EXPECT_GT(sum / 12, 0.60);
}
