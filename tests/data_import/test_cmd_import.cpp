// `prismcad import` end to end: the subcommand registered on a CLI11 app as app/main.cpp does, run
// on the repository's fixtures (tests/data/cad_json); outputs written and readable, and none left
// behind on failure. CmdImportExternal repeats the runs on the real third-party samples when
// PRISMCAD_EXTERNAL_DATA names a folder holding them.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cmd_import.h"
#include "core/cad/step_read.h"
#include "core/voxel/npy_io.h"
#include "tests/common/external_data.h"

namespace fs = std::filesystem;
using namespace prismcad;

namespace {

using prismcad::testing::external_data_file;
using prismcad::testing::external_data_missing;

std::string fixture(const std::string& n) { return std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/" + n; }
const double kPi = 3.14159265358979323846;

int run_cli(const std::vector<std::string>& args) {
  CLI::App app{"prismcad"};
  int code = 0;
  prismcad::app::register_import_command(app, code);
  std::vector<const char*> argv{"prismcad"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(int(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code() == 0 ? 0 : 1;
  }
  return code;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::path(::testing::TempDir()) / ("cmd_import_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  size_t count() const { return size_t(std::distance(fs::directory_iterator(path), fs::directory_iterator())); }
};

}  // namespace

TEST(CmdImport, WritesInputTargetAndStep) {
  TempDir d;
  const std::string out = (d.path / "bracket.npy").string(), target = (d.path / "bracket_target.npy").string(),
                    step = (d.path / "bracket.step").string();
  ASSERT_EQ(run_cli({"import", "fusion", fixture("fusion_bracket.json"), "-o", out, "--target", target, "--step", step,
                     "--round", "1.5"}),
            0);
  auto in = read_npy_grid3(out);
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->sdf.nx(), 64);
  EXPECT_FALSE(in->had_sidecar);  // canonical frame: bare grid
  auto tg = read_npy_grid3(target);
  ASSERT_TRUE(tg) << tg.error().message;
  EXPECT_TRUE(tg->from_occupancy);
  auto st = read_step(step);
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_NEAR(st->volume, (42 - 2 * kPi) * 1000.0, 1e-3);  // cm³ -> mm³
  EXPECT_EQ(d.count(), 3u);
}

TEST(CmdImport, DeepCadResolutionOption) {
  TempDir d;
  const std::string out = (d.path / "bushing.npy").string();
  ASSERT_EQ(run_cli({"import", "deepcad", fixture("deepcad_bushing.json"), "-o", out, "--res", "32"}), 0);
  auto in = read_npy_grid3(out);
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->sdf.nx(), 32);
  EXPECT_EQ(d.count(), 1u);
}

TEST(CmdImport, FailuresLeaveNoFiles) {
  TempDir d;
  const std::string out = (d.path / "x.npy").string(), target = (d.path / "x_target.npy").string();
  EXPECT_EQ(run_cli({"import", "fusion", fixture("fusion_block_invalid.json"), "-o", out, "--target", target}), 2);
  EXPECT_EQ(d.count(), 0u);
  EXPECT_EQ(run_cli({"import", "deepcad", fixture("deepcad_keyhole.json"), "-o", out, "--strict"}), 2);
  EXPECT_EQ(d.count(), 0u);
  EXPECT_EQ(run_cli({"import", "deepcad", (d.path / "missing.json").string(), "-o", out}), 2);
  EXPECT_EQ(d.count(), 0u);
  // The STEP write fails (its folder does not exist) after the grids were written: they are removed.
  EXPECT_EQ(run_cli({"import", "deepcad", fixture("deepcad_keyhole.json"), "-o", out, "--target", target, "--step",
                     (d.path / "no_such_dir" / "x.step").string()}),
            2);
  EXPECT_EQ(d.count(), 0u);
  EXPECT_EQ(run_cli({"import", "onshape", fixture("deepcad_keyhole.json"), "-o", out}), 1);  // usage error
  EXPECT_EQ(d.count(), 0u);
  // Without --strict the keyhole imports (its empty features are skipped): the failures above are the
  // invalid inputs', not the file's.
  EXPECT_EQ(run_cli({"import", "deepcad", fixture("deepcad_keyhole.json"), "-o", out}), 0);
  EXPECT_EQ(d.count(), 1u);
}

// --- Optional: the real third-party samples (PRISMCAD_EXTERNAL_DATA) -------------------------------------

TEST(CmdImportExternal, HexagonWritesInputTargetAndStep) {
  const std::string hexagon = external_data_file("fusion360/Hexagon.json");
  if (hexagon.empty()) GTEST_SKIP() << external_data_missing("fusion360/Hexagon.json");
  TempDir d;
  const std::string out = (d.path / "hex.npy").string(), target = (d.path / "hex_target.npy").string(),
                    step = (d.path / "hex.step").string();
  ASSERT_EQ(run_cli({"import", "fusion", hexagon, "-o", out, "--target", target, "--step", step, "--round", "1.5"}), 0);
  auto in = read_npy_grid3(out);
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->sdf.nx(), 64);
  EXPECT_FALSE(in->had_sidecar);
  auto tg = read_npy_grid3(target);
  ASSERT_TRUE(tg) << tg.error().message;
  EXPECT_TRUE(tg->from_occupancy);
  auto st = read_step(step);
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_NEAR(st->volume, 20648.0, 1e-3);
  EXPECT_EQ(d.count(), 3u);
}

TEST(CmdImportExternal, DeepCad00500129ResolutionOption) {
  const std::string bushing = external_data_file("deepcad/00500129.json");
  if (bushing.empty()) GTEST_SKIP() << external_data_missing("deepcad/00500129.json");
  TempDir d;
  const std::string out = (d.path / "bushing.npy").string();
  ASSERT_EQ(run_cli({"import", "deepcad", bushing, "-o", out, "--res", "32"}), 0);
  auto in = read_npy_grid3(out);
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->sdf.nx(), 32);
  EXPECT_EQ(d.count(), 1u);
}

TEST(CmdImportExternal, FailuresLeaveNoFiles) {
  const std::string invalid = external_data_file("fusion360/SingleSketchExtrude_Invalid.json");
  const std::string empty = external_data_file("deepcad/00100029.json");
  if (invalid.empty()) GTEST_SKIP() << external_data_missing("fusion360/SingleSketchExtrude_Invalid.json");
  if (empty.empty()) GTEST_SKIP() << external_data_missing("deepcad/00100029.json");
  TempDir d;
  const std::string out = (d.path / "x.npy").string(), target = (d.path / "x_target.npy").string();
  EXPECT_EQ(run_cli({"import", "fusion", invalid, "-o", out, "--target", target}), 2);
  EXPECT_EQ(d.count(), 0u);
  EXPECT_EQ(run_cli({"import", "deepcad", empty, "-o", out, "--strict"}), 2);
  EXPECT_EQ(d.count(), 0u);
  EXPECT_EQ(run_cli({"import", "deepcad", empty, "-o", out, "--target", target, "--step",
                     (d.path / "no_such_dir" / "x.step").string()}),
            2);
  EXPECT_EQ(d.count(), 0u);
}
