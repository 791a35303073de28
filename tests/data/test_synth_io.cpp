// Synthetic samples and the core/net sample format: validate_sample for every recipe, and a round trip
// through a sample directory with the generator's extra JSON. Built where pc_net exists.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/common/atomic_file.h"
#include "core/data/synth.h"
#include "core/net/sample.h"

namespace prismcad::test {

std::shared_ptr<const LoopLibrary> exact_library();  // test_synth_fixture.cpp

namespace {

TEST(SynthSource, SamplesOfEveryRecipeValidate) {
  SynthOptions opt;
  opt.rounding = 0;
  for (int r = 0; r < recipe_count(); ++r) {
    opt.force_recipe = r;
    SynthGenerator gen(exact_library(), opt);
    auto res = gen.generate(51, uint64_t(r));
    ASSERT_TRUE(bool(res)) << res.error().message;
    EXPECT_TRUE(bool(validate_sample(res->sample))) << recipe_at(r).id;
  }
}

TEST(SynthSource, SampleDirectoriesRoundTrip) {
  SynthOptions opt;
  opt.rounding = 1.6;
  SynthGenerator gen(exact_library(), opt);
  auto r = gen.generate(3, 0);
  ASSERT_TRUE(bool(r));
  const std::string dir = testing::TempDir() + "/synth_roundtrip/sample_000000";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(bool(write_sample_dir(dir, r->sample, r->info.to_json())));
  auto back = read_sample_dir(dir);
  ASSERT_TRUE(bool(back)) << back.error().message;
  EXPECT_EQ(back->recipe, r->sample.recipe);
  EXPECT_EQ(back->target.values(), r->sample.target.values());
  EXPECT_EQ(back->input_sdf.values(), r->sample.input_sdf.values());
  EXPECT_EQ(back->starts, r->sample.starts);
  EXPECT_EQ(back->ends, r->sample.ends);
  auto json = read_file_bytes(dir + "/recipe.json");
  ASSERT_TRUE(bool(json));
  EXPECT_NE(json->find("\"rounding_radius\": 1.6"), std::string::npos);
  EXPECT_NE(json->find("\"family\""), std::string::npos);
}

}  // namespace
}  // namespace prismcad::test
