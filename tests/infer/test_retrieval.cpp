#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/common/atomic_file.h"
#include "core/infer/retrieval.h"
#include "core/sketch/rasterize.h"
#include "core/sketch/variations_io.h"

namespace prismcad {
namespace {

const VariationSet& variations() {
  static const VariationSet v = [] {
    auto s = read_variations(std::string(PRISMCAD_ASSETS_DIR) + "/templates/variations.json");
    return s ? *s : VariationSet{};
  }();
  return v;
}

const SketchVariation* first_of(const std::string& name) {
  for (const auto& v : variations().variations)
    if (v.template_name == name) return &v;
  return nullptr;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("prismcad_test_retrieval_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(Retrieval, RotationCountFollowsTheShapesSymmetry) {
  ASSERT_NE(first_of("circle"), nullptr);
  ASSERT_NE(first_of("l_shape"), nullptr);
  EXPECT_EQ(rotation_count(first_of("circle")->profile), 1);
  EXPECT_EQ(rotation_count(first_of("l_shape")->profile), 4);
  Profile rect;
  rect.loops.push_back({Curve2::line({0, 0}, {4, 0}), Curve2::line({4, 0}, {4, 2}), Curve2::line({4, 2}, {0, 2}),
                        Curve2::line({0, 2}, {0, 0})});
  EXPECT_EQ(rotation_count(rect), 2);
}

TEST(Retrieval, TurnedProfileIsTheRasterTurned) {
  const Profile& l = first_of("l_shape")->profile;
  const Profile t = turn_profile(l, 1);
  const Box2d b0 = profile_bounds(l), b1 = profile_bounds(t);
  EXPECT_NEAR(b1.size().x, b0.size().y, 1e-9);
  EXPECT_NEAR(b1.size().y, b0.size().x, 1e-9);
  EXPECT_NEAR(profile_area(t), profile_area(l), 1e-9);
  const Profile back = turn_profile(t, 3);
  EXPECT_NEAR(profile_bounds(back).lo.x, b0.lo.x, 1e-9);
  EXPECT_NEAR(profile_bounds(back).hi.y, b0.hi.y, 1e-9);
}

class RetrievalIndexTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ProfileAutoencoderOptions o = ProfileAutoencoderOptions::light();
    auto ae = ProfileAutoencoder::create(o, 7);
    ASSERT_TRUE(ae) << ae.error().message;
    IndexBuildOptions opt;
    opt.only_templates = {"circle", "l_shape", "slot"};
    auto idx = build_retrieval_index(*ae, variations(), opt);
    ASSERT_TRUE(idx) << idx.error().message;
    index_ = new RetrievalIndex(std::move(*idx));
    ae_ = new ProfileAutoencoder(*ae);
  }
  static void TearDownTestSuite() {
    delete index_;
    delete ae_;
  }
  static RetrievalIndex* index_;
  static ProfileAutoencoder* ae_;
};
RetrievalIndex* RetrievalIndexTest::index_ = nullptr;
ProfileAutoencoder* RetrievalIndexTest::ae_ = nullptr;

TEST_F(RetrievalIndexTest, HoldsEverySingleLoopVariationInItsDistinctTurns) {
  size_t expected = 0;
  for (const auto& v : variations().variations) {
    if (v.template_name == "circle") expected += 1;
    if (v.template_name == "l_shape") expected += 4;
    if (v.template_name == "slot") expected += size_t(rotation_count(v.profile));
  }
  EXPECT_EQ(index_->entries.size(), expected);
  EXPECT_EQ(index_->embeddings.size(), expected * size_t(index_->dim));
  EXPECT_EQ(index_->dim, 64);
}

TEST_F(RetrievalIndexTest, AnEntrysOwnImageRetrievesItFirst) {
  // Embed l_shape variation 3 turned once, exactly as the index was built.
  const SketchVariation* v = nullptr;
  for (const auto& x : variations().variations)
    if (x.template_name == "l_shape" && x.index == 3) v = &x;
  ASSERT_NE(v, nullptr);
  auto emb = ae_->encode({rasterize_normalized(turn_profile(v->profile, 1)).sdf});
  ASSERT_TRUE(emb);
  const auto hits = nearest_entries(*index_, (*emb)[0], 5);
  ASSERT_EQ(hits.size(), 5u);
  const RetrievalEntry& e = index_->entries[size_t(hits[0].entry)];
  EXPECT_EQ(e.template_name, "l_shape");
  EXPECT_EQ(e.variation, 3);
  EXPECT_EQ(e.quarter_turns, 1);
  EXPECT_LT(hits[0].distance, 1e-4);
  for (size_t i = 1; i < hits.size(); ++i) EXPECT_LE(hits[i - 1].distance, hits[i].distance);
  EXPECT_TRUE(nearest_entries(*index_, std::vector<float>(3, 0.f), 5).empty());  // wrong size: nothing
}

TEST_F(RetrievalIndexTest, FileRoundTripIsExactAndBadFilesAreNamed) {
  RetrievalIndex idx = *index_;
  idx.weights_fingerprint = "00112233aabbccdd";
  idx.variations_fingerprint = "ffeeddccbbaa9988";
  const std::string path = temp_path("index.bin");
  ASSERT_TRUE(write_retrieval_index(path, idx));
  auto back = read_retrieval_index(path);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->dim, idx.dim);
  EXPECT_EQ(back->embeddings, idx.embeddings);
  EXPECT_EQ(back->weights_fingerprint, idx.weights_fingerprint);
  EXPECT_EQ(back->variations_fingerprint, idx.variations_fingerprint);
  ASSERT_EQ(back->entries.size(), idx.entries.size());
  for (size_t i = 0; i < idx.entries.size(); ++i) {
    EXPECT_EQ(back->entries[i].template_name, idx.entries[i].template_name);
    EXPECT_EQ(back->entries[i].variation, idx.entries[i].variation);
    EXPECT_EQ(back->entries[i].quarter_turns, idx.entries[i].quarter_turns);
  }

  auto bytes = read_file_bytes(path);
  ASSERT_TRUE(bytes);
  const std::string bad = temp_path("bad.bin");
  ASSERT_TRUE(write_file_atomic(bad, bytes->substr(0, bytes->size() - 10)));
  auto r = read_retrieval_index(bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find(bad), std::string::npos);
  EXPECT_NE(r.error().message.find("float32 embeddings"), std::string::npos);
  ASSERT_TRUE(write_file_atomic(bad, "not an index at all"));
  r = read_retrieval_index(bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("bad magic"), std::string::npos);
  std::string big = *bytes;
  big[8] = char(0xff), big[9] = char(0xff), big[10] = char(0xff), big[11] = char(0x7f);
  ASSERT_TRUE(write_file_atomic(bad, big));
  r = read_retrieval_index(bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("header length"), std::string::npos);
  std::filesystem::remove(path);
  std::filesystem::remove(bad);
  EXPECT_FALSE(read_retrieval_index(path));
}

TEST(Retrieval, FingerprintDependsOnEveryByte) {
  const std::string a = temp_path("fa"), b = temp_path("fb");
  ASSERT_TRUE(write_file_atomic(a, "hello world"));
  ASSERT_TRUE(write_file_atomic(b, "hello worle"));
  auto fa = file_fingerprint(a), fb = file_fingerprint(b);
  ASSERT_TRUE(fa && fb);
  EXPECT_EQ(fa->size(), 16u);
  EXPECT_NE(*fa, *fb);
  EXPECT_EQ(*fa, *file_fingerprint(a));
  std::filesystem::remove(a);
  std::filesystem::remove(b);
  EXPECT_FALSE(file_fingerprint(a));
}

}  // namespace
}  // namespace prismcad
