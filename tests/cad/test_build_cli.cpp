// `prismcad build` through its test driver (the same registration app/main.cpp uses).

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

#include "core/cad/step_read.h"
#include "core/model/model_json.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args, std::string& out) {
  out.clear();
  FILE* p = ::popen((std::string(PRISMCAD_BUILD_CLI) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

struct Dir {
  std::string path;
  Dir() {
    path = (fs::temp_directory_path() / ("pc_build_cli_" + std::to_string(::getpid()))).string();
    fs::create_directories(path);
  }
  ~Dir() { fs::remove_all(path); }
};

TEST(BuildCli, WritesStepStlFreecadAndJson) {
  Dir d;
  double volume = 0;
  ASSERT_TRUE(write_model_file(d.path + "/b.json", fixtures::boss_on_base(&volume)));
  std::string out;
  const int rc = run("build " + d.path + "/b.json -o " + d.path + "/b.step --stl " + d.path + "/b.stl --freecad " +
                         d.path + "/b.py --json " + d.path + "/b2.json",
                     out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("valid solid"), std::string::npos) << out;
  Expected<StepModel> step = read_step(d.path + "/b.step");
  ASSERT_TRUE(step) << step.error().message;
  EXPECT_NEAR(step->volume, volume, 1e-6 * volume);
  EXPECT_TRUE(fs::exists(d.path + "/b.stl"));
  EXPECT_TRUE(fs::exists(d.path + "/b.py"));
  Expected<ParametricModel> back = read_model_file(d.path + "/b2.json");
  ASSERT_TRUE(back);
  EXPECT_TRUE(models_equal(*back, fixtures::boss_on_base()));
}

TEST(BuildCli, ErrorsExitTwoAndWriteNothing) {
  Dir d;
  std::ofstream(d.path + "/bad.json") << "{\"format\": \"prismcad.parametric_model\", \"version\": 1}";
  std::string out;
  EXPECT_EQ(run("build " + d.path + "/bad.json -o " + d.path + "/x.step", out), 2);
  EXPECT_NE(out.find("prismcad: error: "), std::string::npos) << out;
  EXPECT_NE(out.find("bad.json"), std::string::npos) << out;
  EXPECT_NE(out.find("recipe"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d.path + "/x.step"));
  EXPECT_EQ(run("build " + d.path + "/missing.json -o " + d.path + "/x.step", out), 2);
  EXPECT_EQ(run("build", out), 1);  // usage: model and -o are required

  // A hole crossing the outer loop: rejected with --no-repair, repaired (and reported) without it.
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(
      Axis::Z, BoolOp::New, 10, 20,
      {fixtures::at_corner(fixtures::sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 34}}, {0, 0}, 0.5), 12, 17)}));
  ASSERT_TRUE(write_model_file(d.path + "/touch.json", m));
  EXPECT_EQ(run("build " + d.path + "/touch.json --no-repair -o " + d.path + "/t.step", out), 2) << out;
  EXPECT_NE(out.find("touch or cross"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d.path + "/t.step"));
  EXPECT_EQ(run("build " + d.path + "/touch.json -o " + d.path + "/t.step", out), 0) << out;
  EXPECT_NE(out.find("repair: "), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(d.path + "/t.step"));
}

}  // namespace
}  // namespace prismcad
