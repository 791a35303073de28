// Inputs of an evaluation run: expansion of directories, jobs, shards, and loading each kind of input
// (with the failures a batch must record rather than crash on).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "core/eval/eval_inputs.h"
#include "core/voxel/npy_io.h"
#include "eval_test_util.h"
#include "tests/common/external_data.h"

namespace fs = std::filesystem;

namespace prismcad {
namespace {


std::string temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pc_evalin_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

void write_text(const std::string& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

TEST(ExpandInputs, SamplesAndKnownFilesInSortedOrder) {
  const std::string d = temp_dir("expand");
  test::write_box_sample(d + "/set/sample_000001");
  test::write_box_sample(d + "/set/sample_000000");
  write_text(d + "/set/synth_stats.txt", "stats");
  write_text(d + "/set/b.json", "{}");
  write_text(d + "/set/grid.npy", "x");
  write_text(d + "/set/grid.json", "{}");  // the grid's sidecar, not an input
  write_text(d + "/set/.hidden.json", "{}");
  fs::create_directories(d + "/set/nested");
  write_text(d + "/set/nested/part.STEP", "x");
  auto in = expand_inputs({d + "/set", d + "/set/synth_stats.txt"});
  ASSERT_TRUE(in) << in.error().message;
  const std::vector<std::string> want = {d + "/set/b.json", d + "/set/grid.npy", d + "/set/nested/part.STEP",
                                         d + "/set/sample_000000", d + "/set/sample_000001",
                                         d + "/set/synth_stats.txt"};
  EXPECT_EQ(*in, want);
  auto missing = expand_inputs({d + "/nope"});
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no such file"), std::string::npos);
  fs::remove_all(d);
}

TEST(Jobs, RadiiPerInputAndSamplesAtTheirOwnRadius) {
  const std::string d = temp_dir("jobs");
  test::write_box_sample(d + "/s", 3.7);
  auto own = make_jobs({d + "/s", "x.json"}, {});
  ASSERT_EQ(own.size(), 2u);
  EXPECT_DOUBLE_EQ(own[0].round, 3.7);
  EXPECT_FALSE(own[0].round_given);
  EXPECT_DOUBLE_EQ(own[1].round, 0);
  auto swept = make_jobs({d + "/s", "x.json"}, {0, 1.6});
  ASSERT_EQ(swept.size(), 4u);
  EXPECT_EQ(swept[1].input, d + "/s");
  EXPECT_DOUBLE_EQ(swept[1].round, 1.6);
  EXPECT_TRUE(swept[1].round_given);
  fs::remove_all(d);
}

TEST(InputSourceGuess, LabelsFailedInputsByPath) {
  const std::string d = temp_dir("guess");
  test::write_box_sample(d + "/s");
  EXPECT_EQ(input_source_guess(d + "/s"), "synthetic");
  EXPECT_EQ(input_source_guess("x/00100029.JSON"), "json");
  EXPECT_EQ(input_source_guess("x/p.stp"), "step");
  EXPECT_EQ(input_source_guess("x/m.ply"), "mesh");
  EXPECT_EQ(input_source_guess("x/g.npy"), "voxel");
  EXPECT_EQ(input_source_guess("x/readme"), "file");
  fs::remove_all(d);
}

TEST(Shards, PartitionTheInputs) {
  std::vector<std::string> in;
  for (int i = 0; i < 10; ++i) in.push_back("in" + std::to_string(i));
  std::vector<std::string> all;
  for (int s = 0; s < 3; ++s)
    for (auto& x : shard_inputs(in, s, 3)) all.push_back(x);
  EXPECT_EQ(all.size(), 10u);
  std::sort(all.begin(), all.end());
  std::vector<std::string> sorted = in;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(all, sorted);
  EXPECT_EQ(shard_inputs(in, 1, 3), (std::vector<std::string>{"in1", "in4", "in7"}));
  auto s = parse_shard("2/5");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->first, 2);
  EXPECT_EQ(s->second, 5);
  EXPECT_FALSE(parse_shard("5/5"));
  EXPECT_FALSE(parse_shard("1"));
  EXPECT_FALSE(parse_shard("a/2"));
  EXPECT_FALSE(parse_shard("1/0"));
}

TEST(LoadEvalInput, SyntheticSampleAsIsAndRounded) {
  const std::string d = temp_dir("sample");
  test::write_box_sample(d + "/s", 0);
  auto as_is = load_eval_input({d + "/s", 0, false});
  ASSERT_TRUE(as_is) << as_is.error().message;
  EXPECT_EQ(as_is->source, "synthetic");
  EXPECT_EQ(as_is->gt_recipe, "A");
  EXPECT_TRUE(as_is->in_subset());
  EXPECT_EQ(as_is->input_sdf.nx(), 64);
  auto gone = load_eval_input({d + "/s", 20, true});  // the 24-voxel-thin box does not survive r = 20
  ASSERT_FALSE(gone);
  EXPECT_NE(gone.error().message.find("rounding by 20 voxels leaves nothing inside"), std::string::npos)
      << gone.error().message;
  auto rounded = load_eval_input({d + "/s", 5.8, true});
  ASSERT_TRUE(rounded) << rounded.error().message;
  // Rounding moves the corners in (the corner voxel of the box is outside after rounding), not the target.
  EXPECT_LT(as_is->input_sdf(16, 20, 12), 0);
  EXPECT_GT(rounded->input_sdf(16, 20, 12), 0);
  EXPECT_NE(rounded->target(16, 20, 12), 0);
  fs::remove_all(d);
}

TEST(LoadEvalInput, DeepCadAndFusionFilesImportIntoTheCanonicalFrame) {
  // The repository's fixtures (tests/data/cad_json/README.md): the DeepCAD keyhole (two empty features
  // skipped; circle r = 10 mm plus a tab, 5 mm thick), the Fusion symmetric block, the invalid block.
  const std::string fixtures = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/";
  auto dc = load_eval_input({fixtures + "deepcad_keyhole.json", 1.6, true});
  ASSERT_TRUE(dc) << dc.error().message;
  EXPECT_EQ(dc->source, "deepcad");
  EXPECT_EQ(dc->target.nx(), 64);
  EXPECT_TRUE(dc->gt_extrusions.has_value());
  EXPECT_TRUE(dc->gt_axis_aligned.has_value());
  size_t in_target = 0, in_input = 0;
  for (size_t i = 0; i < dc->target.size(); ++i) {
    in_target += dc->target[i] != 0;
    in_input += dc->input_sdf[i] < 0;
  }
  // The 30 mm long part spans 60 voxels (0.5 mm each): 439.65 mm² x 5 mm = 2198 mm³ = 17586 voxels.
  EXPECT_NEAR(double(in_target), 17586.0, 0.02 * 17586.0);
  EXPECT_LE(in_input, in_target);  // rounding only removes material
  EXPECT_LT(in_input, in_target);  // and a 1.6-voxel radius removes some
  auto fu = load_eval_input({fixtures + "fusion_block_symmetric.json", 0, true});
  ASSERT_TRUE(fu) << fu.error().message;
  EXPECT_EQ(fu->source, "fusion");
  auto invalid = load_eval_input({fixtures + "fusion_block_invalid.json", 0, true});
  ASSERT_FALSE(invalid);
  EXPECT_NE(invalid.error().message.find("has no reference_plane"), std::string::npos) << invalid.error().message;
}

// Optional: the same on the real third-party samples, when PRISMCAD_EXTERNAL_DATA names a folder holding them.
TEST(LoadEvalInputExternal, DeepCadAndFusionSamplesImportIntoTheCanonicalFrame) {
  const std::string deepcad = testing::external_data_file("deepcad/00100029.json");
  const std::string fusion = testing::external_data_file("fusion360/SingleSketchExtrude.json");
  const std::string invalid = testing::external_data_file("fusion360/SingleSketchExtrude_Invalid.json");
  if (deepcad.empty()) GTEST_SKIP() << testing::external_data_missing("deepcad/00100029.json");
  if (fusion.empty()) GTEST_SKIP() << testing::external_data_missing("fusion360/SingleSketchExtrude.json");
  if (invalid.empty()) GTEST_SKIP() << testing::external_data_missing("fusion360/SingleSketchExtrude_Invalid.json");
  auto dc = load_eval_input({deepcad, 1.6, true});
  ASSERT_TRUE(dc) << dc.error().message;
  EXPECT_EQ(dc->source, "deepcad");
  EXPECT_EQ(dc->target.nx(), 64);
  EXPECT_TRUE(dc->gt_extrusions.has_value());
  EXPECT_TRUE(dc->gt_axis_aligned.has_value());
  size_t in_target = 0, in_input = 0;
  for (size_t i = 0; i < dc->target.size(); ++i) {
    in_target += dc->target[i] != 0;
    in_input += dc->input_sdf[i] < 0;
  }
  EXPECT_GT(in_target, 1000u);
  EXPECT_LE(in_input, in_target);  // rounding only removes material
  auto fu = load_eval_input({fusion, 0, true});
  ASSERT_TRUE(fu) << fu.error().message;
  EXPECT_EQ(fu->source, "fusion");
  auto bad = load_eval_input({invalid, 0, true});
  EXPECT_FALSE(bad);
}

TEST(LoadEvalInput, StepSolid) {
  // The plate of tests/data/step: 180 x 150 x 20 mm with five through holes.
  auto st = load_eval_input({std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/step/plate_holes.step", 0, true});
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(st->source, "step");
  EXPECT_EQ(st->target_sdf.origin(), (Vec3d{0, 0, 0}));
  EXPECT_FALSE(st->in_subset());  // no ground truth sequence
  EXPECT_TRUE(st->warnings.empty()) << st->warnings.front();
  // Canonical frame: the 180 mm side spans 60 voxels (3 mm each), so the solid holds
  // (540000 - 16000 pi) / 27 = 18138 voxels; the 20 mm plate is under 7 voxels thick, so the count of
  // voxel centres inside is near that, within a layer.
  size_t inside = 0;
  for (auto v : st->target.values()) inside += v ? 1 : 0;
  const double expected = (540000.0 - 16000.0 * M_PI) / 27.0;
  EXPECT_NEAR(double(inside) / expected, 1.0, 0.16) << inside << " voxels inside";
}

// The CAx-IF plate the test read before (optional, third-party: tests/common/external_data.h).
TEST(LoadEvalInput, ThirdPartyStepSolid) {
  const char* rel = "step/bug3883_xr2-ct-214_plate.stp";
  const std::string p = prismcad::testing::external_data_file(rel);
  if (p.empty()) GTEST_SKIP() << prismcad::testing::external_data_missing(rel);
  auto st = load_eval_input({p, 0, true});
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(st->source, "step");
  EXPECT_EQ(st->target_sdf.origin(), (Vec3d{0, 0, 0}));
  EXPECT_FALSE(st->in_subset());
}

TEST(LoadEvalInput, BrokenInputsFailWithTheirReason) {
  const std::string d = temp_dir("broken");
  write_text(d + "/empty.json", "");
  write_text(d + "/object.json", "{\"parts\": []}");
  // A .npy cut off in the middle of its data.
  ASSERT_TRUE(write_npy(d + "/full.npy", test::box_sdf({16, 16, 16}, {48, 48, 48})));
  {
    std::ifstream in(d + "/full.npy", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write_text(d + "/truncated.npy", bytes.substr(0, bytes.size() / 2));
  }
  Grid3f nan_grid = test::box_sdf({16, 16, 16}, {48, 48, 48});
  nan_grid(3, 4, 5) = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(write_npy(d + "/nan.npy", nan_grid));
  write_text(d + "/nosolid.step",
             "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('','',(''),(''),'','','');\n"
             "FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\nENDSEC;\nDATA;\n#1=CARTESIAN_POINT('',(0.,0.,0.));\nENDSEC;\n"
             "END-ISO-10303-21;\n");
  const std::pair<const char*, const char*> cases[] = {{"empty.json", "not JSON"},
                                                      {"object.json", "neither DeepCAD"},
                                                      {"truncated.npy", "truncated.npy"},
                                                      {"nan.npy", "NaN"},
                                                      {"nosolid.step", "nosolid.step"}};
  for (const auto& [file, reason] : cases) {
    auto r = load_eval_input({d + "/" + file, 0, true});
    ASSERT_FALSE(r) << file;
    EXPECT_NE(r.error().message.find(reason), std::string::npos) << file << ": " << r.error().message;
  }
  auto ok = load_eval_input({d + "/full.npy", 0, true});
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->source, "voxel");
  fs::remove_all(d);
}

}  // namespace
}  // namespace prismcad
