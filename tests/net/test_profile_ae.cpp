// 2D profile autoencoder: shapes, training lowers the loss, checkpoint/weights round trip.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/net/profile_autoencoder.h"
#include "net_fixtures.h"

using namespace prismcad;
using namespace prismcad::testing;

namespace {
// A disc or a rectangle loop as an SDF image (pixels) plus its mask (1 outside).
ProfileSample loop(int kind, double a, double b) {
  Grid2f mask = kind == 0 ? disc_profile(32, 32, a) : rect_profile(32 - a, 32 + a, 32 - b, 32 + b);
  Grid2u8 inside(128, 128);
  for (size_t i = 0; i < mask.size(); ++i) inside[i] = mask[i] < 0.5f;
  ProfileSample s;
  s.sdf = signed_distance_from_occupancy(inside);
  s.mask = mask;
  return s;
}
}  // namespace

TEST(ProfileAutoencoder, ShapesPaperAndLight) {
  for (auto opt : {ProfileAutoencoderOptions::paper(), ProfileAutoencoderOptions::light()}) {
    auto ae = ProfileAutoencoder::create(opt, 2);
    ASSERT_TRUE(ae) << ae.error().message;
    auto z = ae->encode({loop(0, 20, 0).sdf, loop(1, 20, 10).sdf});
    ASSERT_TRUE(z);
    ASSERT_EQ(z->size(), 2u);
    EXPECT_EQ((*z)[0].size(), 64u);
    auto im = ae->decode(*z);
    ASSERT_TRUE(im);
    ASSERT_EQ(im->size(), 2u);
    EXPECT_EQ((*im)[0].nu(), 128);
    EXPECT_EQ((*im)[0].nv(), 128);
    EXPECT_FALSE(ae->encode({Grid2f(64, 64)}));
  }
}

TEST(ProfileTrainer, StepsLowerLossAndResume) {
  TrainerOptions to;
  to.learning_rate = 1e-3;
  auto tr = ProfileTrainer::create(ProfileAutoencoderOptions::light(), to);
  ASSERT_TRUE(tr);
  std::vector<ProfileSample> batch = {loop(0, 20, 0), loop(1, 24, 8), loop(0, 10, 0), loop(1, 8, 20)};
  auto before = tr->evaluate(batch);
  ASSERT_TRUE(before);
  for (int i = 0; i < 15; ++i) ASSERT_TRUE(tr->train_step(batch));
  auto after = tr->evaluate(batch);
  ASSERT_TRUE(after);
  EXPECT_LT(after->total, 0.98 * before->total) << before->total << " -> " << after->total;

  auto dir = std::filesystem::temp_directory_path() / ("prismcad_test_ae_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string ck = (dir / "ck.pt").string();
  ASSERT_TRUE(tr->save_checkpoint(ck, "0 4"));
  auto next = tr->train_step(batch);
  std::string st;
  auto re = ProfileTrainer::resume(ck, to, &st);
  ASSERT_TRUE(re) << re.error().message;
  auto again = re->train_step(batch);
  ASSERT_TRUE(next && again);
  EXPECT_NEAR(next->total, again->total, 1e-5 * next->total);
  const std::string w = (dir / "w.pt").string();
  ASSERT_TRUE(re->autoencoder().save(w));
  auto loaded = ProfileAutoencoder::load(w);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->options().encoder_channels, ProfileAutoencoderOptions::light().encoder_channels);
  std::filesystem::remove_all(dir);
}
