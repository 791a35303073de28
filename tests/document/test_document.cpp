// Document tests: commands drive the document as the UI does; the document is asserted afterwards.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/document/command_json.h"
#include "core/document/document.h"

using namespace prismcad;

namespace {
const std::string kSample = std::string(PRISMCAD_ASSETS_DIR) + "/samples/bracket.npy";
const std::string kOther = std::string(PRISMCAD_ASSETS_DIR) + "/samples/angle.npy";
const std::string kBad = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/voxel/bad_magic.npy";

void open_and_wait(Document& d, const std::string& path) {
  ASSERT_TRUE(d.apply(cmd::Open{path}));
  d.wait_idle();
}
}  // namespace

TEST(Document, StartsEmpty) {
  Document d;
  EXPECT_EQ(d.model(), nullptr);
  EXPECT_FALSE(d.error());
  EXPECT_FALSE(d.can_undo());
  EXPECT_TRUE(d.panel_open(PanelId::Viewer));
  EXPECT_FALSE(d.panel_open(PanelId::FileBrowser));
}

TEST(Document, OpenLoadsModelAndSurfaceOffTheCallingThread) {
  Document d;
  ASSERT_TRUE(d.apply(cmd::Open{kSample}));
  EXPECT_TRUE(d.busy());       // queued, not done inside apply
  EXPECT_EQ(d.model(), nullptr);
  d.wait_idle();
  ASSERT_NE(d.model(), nullptr);
  EXPECT_EQ(d.model()->format, "npy");
  EXPECT_EQ(d.model()->sdf.nx(), 64);
  EXPECT_GT(d.model()->surface.triangle_count(), 100u);
  EXPECT_FALSE(d.model()->bounds.empty());
  EXPECT_FALSE(d.error());
  ASSERT_FALSE(d.recent_files().empty());
  EXPECT_EQ(d.recent_files().front(), kSample);
  EXPECT_TRUE(d.can_undo());
}

TEST(Document, BadFileSetsErrorAndKeepsPreviousModel) {
  Document d;
  open_and_wait(d, kSample);
  const Model* before = d.model();
  ASSERT_NE(before, nullptr);
  ASSERT_TRUE(d.apply(cmd::Open{kBad}));  // exists: the read fails on the worker
  d.wait_idle();
  ASSERT_TRUE(d.error());
  EXPECT_NE(d.error()->message.find("bad_magic.npy"), std::string::npos) << d.error()->message;
  EXPECT_EQ(d.model(), before);
  EXPECT_EQ(d.model()->path, kSample);
  // Undo still goes back past the good open only (the failed one pushed nothing).
  ASSERT_TRUE(d.apply(cmd::DismissError{}));
  EXPECT_FALSE(d.error());
}

TEST(Document, MissingFileFailsImmediately) {
  Document d;
  auto st = d.apply(cmd::Open{"/nonexistent/part.npy"});
  ASSERT_FALSE(st);
  ASSERT_TRUE(d.error());
  EXPECT_NE(d.error()->message.find("/nonexistent/part.npy"), std::string::npos);
  EXPECT_EQ(d.model(), nullptr);
}

TEST(Document, UndoRestoresRoundingPreview) {
  Document d;
  open_and_wait(d, kSample);
  ASSERT_TRUE(d.apply(cmd::SetRoundingPreview{2.0}));
  d.wait_idle();
  ASSERT_NE(d.rounded_preview(), nullptr);
  EXPECT_DOUBLE_EQ(d.rounded_preview()->radius, 2.0);
  EXPECT_GT(d.rounded_preview()->surface.triangle_count(), 100u);
  ASSERT_TRUE(d.apply(cmd::SetRoundingPreview{3.5}));
  d.wait_idle();
  EXPECT_DOUBLE_EQ(d.state().rounding_radius, 3.5);
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_DOUBLE_EQ(d.state().rounding_radius, 2.0);
  d.wait_idle();
  ASSERT_NE(d.rounded_preview(), nullptr);
  EXPECT_DOUBLE_EQ(d.rounded_preview()->radius, 2.0);
  ASSERT_TRUE(d.apply(cmd::Redo{}));
  EXPECT_DOUBLE_EQ(d.state().rounding_radius, 3.5);
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_DOUBLE_EQ(d.state().rounding_radius, 0.0);
  d.wait_idle();
  EXPECT_EQ(d.rounded_preview(), nullptr);
}

TEST(Document, RoundingPreviewRejectsBadRadiusAndKeepsState) {
  Document d;
  EXPECT_FALSE(d.apply(cmd::SetRoundingPreview{2.0}));  // no model
  open_and_wait(d, kSample);
  ASSERT_TRUE(d.apply(cmd::DismissError{}));
  auto st = d.apply(cmd::SetRoundingPreview{-1.0});
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("-1"), std::string::npos);
  EXPECT_TRUE(d.error());
  EXPECT_FALSE(d.apply(cmd::SetRoundingPreview{1e9}));
  EXPECT_DOUBLE_EQ(d.state().rounding_radius, 0.0);
}

TEST(Document, StaleRoundingResultIsDropped) {
  Document d;
  open_and_wait(d, kSample);
  ASSERT_TRUE(d.apply(cmd::SetRoundingPreview{1.0}));
  ASSERT_TRUE(d.apply(cmd::SetRoundingPreview{4.0}));  // before the first finishes
  d.wait_idle();
  ASSERT_NE(d.rounded_preview(), nullptr);
  EXPECT_DOUBLE_EQ(d.rounded_preview()->radius, 4.0);
}

TEST(Document, UndoOpenRestoresPreviousModel) {
  Document d;
  open_and_wait(d, kSample);
  open_and_wait(d, kOther);
  EXPECT_EQ(d.model()->path, kOther);
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_EQ(d.model()->path, kSample);
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_EQ(d.model(), nullptr);
  EXPECT_FALSE(d.apply(cmd::Undo{}));
  EXPECT_EQ(d.recent_files().front(), kOther);
}

TEST(Document, DisplayTogglesAreUndoableViewAndPanelsAreNot) {
  Document d;
  ASSERT_TRUE(d.apply(cmd::SetWireframe{true}));
  ASSERT_TRUE(d.apply(cmd::SetTransparency{true}));
  EXPECT_TRUE(d.state().wireframe);
  EXPECT_TRUE(d.state().transparent);
  uint64_t serial = d.view_request().serial;
  ASSERT_TRUE(d.apply(cmd::View{ViewPreset::Top}));
  EXPECT_EQ(d.view_request().preset, ViewPreset::Top);
  EXPECT_EQ(d.view_request().serial, serial + 1);
  ASSERT_TRUE(d.apply(cmd::Panel{PanelId::FileBrowser, true}));
  EXPECT_TRUE(d.panel_open(PanelId::FileBrowser));
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_FALSE(d.state().transparent);
  EXPECT_TRUE(d.state().wireframe);
  EXPECT_TRUE(d.panel_open(PanelId::FileBrowser));
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_FALSE(d.state().wireframe);
}

TEST(Document, CancelStopsQueuedOpen) {
  Document d;
  ASSERT_TRUE(d.apply(cmd::SetWireframe{true}));
  // The first open may already run; the second is queued and sees the cancel before it starts.
  ASSERT_TRUE(d.apply(cmd::Open{kSample}));
  ASSERT_TRUE(d.apply(cmd::Open{kOther}));
  ASSERT_TRUE(d.apply(cmd::Cancel{}));
  d.wait_idle();
  EXPECT_FALSE(d.error());
  EXPECT_TRUE(d.model() == nullptr || d.model()->path == kSample);
  EXPECT_NE(d.message().find("cancelled"), std::string::npos) << d.message();
}

TEST(Script, ParsesEveryCommandAndRoundTrips) {
  auto s = parse_script(R"([{"open": "a.npy"}, {"frames": 3}, {"panel": "file_browser"},
      {"panel": {"name": "help_keys", "open": false}}, {"view": "iso"}, {"rounding_preview": 3.7},
      {"wireframe": true}, {"transparency": false}, {"undo": null}, {"redo": null},
      {"cancel": null}, {"dismiss_error": null}])");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->size(), 12u);
  EXPECT_EQ(std::get<cmd::Open>((*s)[0]).path, "a.npy");
  EXPECT_EQ(std::get<cmd::Frames>((*s)[1]).count, 3);
  EXPECT_EQ(std::get<cmd::Panel>((*s)[3]).id, PanelId::HelpKeys);
  EXPECT_FALSE(std::get<cmd::Panel>((*s)[3]).open);
  EXPECT_DOUBLE_EQ(std::get<cmd::SetRoundingPreview>((*s)[5]).radius, 3.7);
  for (const auto& c : *s) {
    auto back = parse_script("[" + command_to_json(c) + "]");
    ASSERT_TRUE(back) << command_to_json(c);
    EXPECT_EQ(kind_of((*back)[0]), kind_of(c));
  }
}

TEST(Script, ErrorsNameTheEntry) {
  auto a = parse_script(R"([{"frames": 1}, {"explode": 1}])");
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("entry 1"), std::string::npos);
  EXPECT_NE(a.error().message.find("explode"), std::string::npos);
  EXPECT_FALSE(parse_script("{}"));
  EXPECT_FALSE(parse_script("[{\"view\": \"upside\"}]"));
  EXPECT_FALSE(parse_script("[{\"frames\": -2}]"));
  EXPECT_FALSE(parse_script("[{\"open\": 1, \"frames\": 2}]"));
  EXPECT_FALSE(parse_script("not json"));
}
