// The `templates` subcommand end to end: list, render (PNG written), error exit codes.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace {
int run(const std::string& args) {
  std::string cmd = std::string(PRISMCAD_TEMPLATES_CLI) + " " + args + " > /dev/null 2>&1";
  int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }
}  // namespace

TEST(TemplatesCli, ListSucceeds) { EXPECT_EQ(run("templates list"), 0); }

TEST(TemplatesCli, RenderWritesPng) {
  const std::string out = tmp("cli_l_shape.png");
  std::remove(out.c_str());
  ASSERT_EQ(run("templates render l_shape --set leg_x=20 --set width=70 --size 256 -o " + out), 0);
  std::ifstream f(out, std::ios::binary);
  ASSERT_TRUE(f.good());
  char sig[8] = {};
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::remove(out.c_str());
}

TEST(TemplatesCli, UserErrorsExitWithTwo) {
  const std::string out = tmp("cli_bad.png");
  EXPECT_EQ(run("templates render no_such_template -o " + out), 2);
  EXPECT_EQ(run("templates render l_shape --set depth=3 -o " + out), 2);      // unknown parameter
  EXPECT_EQ(run("templates render l_shape --set leg_x=1000 -o " + out), 2);   // out of range
  EXPECT_EQ(run("templates render l_shape --set leg_x=abc -o " + out), 2);    // not a number
  EXPECT_EQ(run("templates render l_shape --set leg_x=75 -o " + out), 2);     // leg wider than the L
  EXPECT_EQ(run("templates render crescent --set inner_diameter=100 -o " + out), 2);  // cannot be solved
  EXPECT_EQ(run("templates variations --count nope=3 -o " + tmp("v.json")), 2);
  std::ifstream f(out);
  EXPECT_FALSE(f.good());  // nothing written on failure
}

TEST(TemplatesCli, VariationsWritesAsset) {
  const std::string out = tmp("cli_variations.json");
  ASSERT_EQ(run("templates variations --per-template 2 --count rectangle=3 -o " + out), 0);
  std::ifstream f(out);
  ASSERT_TRUE(f.good());
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("prismcad.sketch_variations"), std::string::npos);
  EXPECT_NE(text.find("\"t\": \"rectangle\"") == std::string::npos ? text.find("\"t\":\"rectangle\"") : 0, std::string::npos);
  std::remove(out.c_str());
}
