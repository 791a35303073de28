// Screenshot-regression tests: each scenario in tests/screenshots/scenarios/NAME.json runs headless
// (fixed size 1280x800, fixed delta time, no ini file, the fixed start camera) and its last frame is
// compared with golden/NAME.png within a tolerance. On a mismatch (or a missing golden) the test writes
// NAME.out.png and NAME.diff.png into the build's screenshots/ folder; tests/screenshots/accept promotes
// the outputs to goldens after a person has looked at them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "app/gui/run_headless.h"
#include "core/document/command_json.h"
#include "render/gl_context.h"
#include "render/image.h"

namespace fs = std::filesystem;
using namespace prismcad;

namespace {

const fs::path kDir = fs::path(PRISMCAD_SOURCE_DIR) / "tests/screenshots";

std::vector<std::string> scenario_names() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kDir / "scenarios", ec))
    if (e.path().extension() == ".json") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

class Screenshot : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Screenshot, MatchesGolden) {
  const std::string name = GetParam();
  std::string backend = app::default_headless_backend();
  if (backend.empty()) GTEST_SKIP() << "no headless GL backend in this binary";
  // Scenario paths are relative to the source tree (so screenshots show no machine paths).
  fs::current_path(PRISMCAD_SOURCE_DIR);
  auto script = read_script((kDir / "scenarios" / (name + ".json")).string());
  ASSERT_TRUE(script) << script.error().message;
  app::GuiOptions opts;
  opts.size = "1280x800";
  opts.backend = backend;
  auto run = app::run_headless(opts, *script);
  if (!run && run.error().kind == ErrorKind::Unsupported) GTEST_SKIP() << run.error().message;
  ASSERT_TRUE(run) << run.error().message;

  fs::path out_dir = PRISMCAD_SCREENSHOT_OUT;
  fs::create_directories(out_dir);
  std::string suffix = backend == "egl" ? "" : "." + backend;
  fs::path out_png = out_dir / (name + suffix + ".out.png");
  fs::path diff_png = out_dir / (name + suffix + ".diff.png");
  fs::remove(out_png);
  fs::remove(diff_png);
  if (std::getenv("PRISMCAD_SCREENSHOT_WRITE_ALL")) ASSERT_TRUE(render::write_png(out_png.string(), run->image));

  auto golden = render::read_png((kDir / "golden" / (name + ".png")).string());
  if (!golden) {
    ASSERT_TRUE(render::write_png(out_png.string(), run->image));
    FAIL() << "no golden for " << name << ": wrote " << out_png << "; look at it, then run tests/screenshots/accept";
  }
  render::CompareOptions co;  // channel tolerance 2, at most 0.05% of the pixels off
  // The deviation colours are the target's distance at each CAD vertex: last-digit differences of the
  // network's threaded float sums move the fitted solid by a hair and shift a few hundred pixels'
  // colours by a few levels (measured: 546 pixels, delta 6, between two clean builds).
  if (name == "deviation_overlay") {
    co.channel_tolerance = 8;
    co.max_bad_fraction = 0.002;
  }
  auto cmp = render::compare_images(run->image, *golden, co);
  if (!cmp.match) {
    ASSERT_TRUE(render::write_png(out_png.string(), run->image));
    if (cmp.same_size) ASSERT_TRUE(render::write_png(diff_png.string(), cmp.diff));
  }
  EXPECT_TRUE(cmp.match) << name << " (" << backend << "): " << cmp.bad_pixels << " pixels differ (max channel delta "
                         << cmp.max_channel_delta << ", size " << (cmp.same_size ? "same" : "different")
                         << "); see " << out_png << " and " << diff_png;
}

INSTANTIATE_TEST_SUITE_P(Scenarios, Screenshot, ::testing::ValuesIn(scenario_names()),
                         [](const auto& info) { return info.param; });
