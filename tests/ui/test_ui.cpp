// UI tests: the real UI code runs headless (EGL) on a Document; commands are driven as a script or a
// user would issue them, and the Document is asserted afterwards.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <imgui.h>
#include <imgui_internal.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "app/cmd_gui.h"
#include "app/gui/gui_session.h"
#include "app/gui/run_headless.h"
#include "core/document/command_json.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "ui/frame.h"

using namespace prismcad;
using namespace prismcad::app;

namespace {

const std::string kSample = std::string(PRISMCAD_ASSETS_DIR) + "/samples/bracket.npy";
const std::string kBad = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/voxel/bad_magic.npy";

struct Headless {
  std::unique_ptr<render::GlContext> ctx;
  std::unique_ptr<GuiSession> session;
  render::Framebuffer fb;
  bool ok = false;
  Headless(int w = 640, int h = 400) {
    render::ContextOptions o;
    o.width = w;
    o.height = h;
    auto c = render::create_context(default_headless_backend(), o);
    if (!c) return;
    ctx = std::move(*c);
    ui::UiOptions uo;
    uo.headless = true;
    session = std::make_unique<GuiSession>(uo);
    ok = bool(session->init(*ctx)) && bool(fb.resize(w, h));
  }
  std::vector<Command> frame() {
    GuiSession::FrameInput in;
    in.width = fb.width();
    in.height = fb.height();
    in.target = &fb;
    return session->frame(in);
  }
  ~Headless() { session.reset(); }
};

#define REQUIRE_GL(h) \
  if (!(h).ok) GTEST_SKIP() << "no headless GL context here"

/// Opens the sample with the Parameters panel (which asks for the reconstruction) and waits for it;
/// null when a command fails or there is no reconstruction.
const ReconstructResult* open_reconstructed(Headless& h) {
  if (!h.session->apply(cmd::Open{kSample}) || !h.session->apply(cmd::Panel{PanelId::Parameters, true})) return nullptr;
  h.session->doc().wait_idle();
  return h.session->doc().reconstruction();
}

/// The first loop of the reconstruction whose sketch has a named dimension, and that dimension
/// (loop -1 when none has).
std::pair<int, Dimension> first_dimension(const Document& d, const ReconstructResult& r) {
  for (int i = 0; i < int(r.loops.size()); ++i)
    if (const ModelSketch* s = edited_sketch(r, d.state().sketch_edits, i); s && !s->sketch.dimensions.empty())
      return {i, s->sketch.dimensions[0]};
  return {-1, Dimension{}};
}

/// Dimension `name` of loop `loop`'s sketch as the CAD preview shows it (NaN when there is none).
double shown_dimension(const Document& d, int loop, const std::string& name) {
  const ModelSketch* shown = d.cad_preview() ? edited_sketch(d.cad_preview()->result, {}, loop) : nullptr;
  if (shown)
    for (const Dimension& x : shown->sketch.dimensions)
      if (x.name == name) return x.value;
  return NAN;
}

}  // namespace

TEST(Ui, IdleFramesIssueNoCommands) {
  Headless h;
  REQUIRE_GL(h);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(h.frame().empty());
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  h.session->doc().wait_idle();
  ASSERT_TRUE(h.session->apply(cmd::Panel{PanelId::FileBrowser, true}));
  ASSERT_TRUE(h.session->apply(cmd::Panel{PanelId::HelpKeys, true}));
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(h.frame().empty());
}

TEST(Ui, OpenBadFileShowsErrorAndKeepsDocument) {
  Headless h;
  REQUIRE_GL(h);
  auto& doc = h.session->doc();
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  doc.wait_idle();
  h.frame();
  const Model* before = doc.model();
  ASSERT_NE(before, nullptr);
  (void)h.session->apply(cmd::Open{kBad});
  doc.wait_idle();
  h.frame();
  h.frame();
  ASSERT_TRUE(doc.error());
  EXPECT_EQ(doc.model(), before);
  // The error dialog is the open modal (read between frames from ImGui's popup stack).
  ImGuiWindow* modal = ImGui::GetTopMostPopupModal();
  ASSERT_NE(modal, nullptr);
  EXPECT_EQ(std::string(modal->Name).rfind("Error", 0), 0u) << modal->Name;
}

TEST(Ui, UndoRestoresRoundingPreviewAndViewerUploadsIt) {
  Headless h;
  REQUIRE_GL(h);
  auto& doc = h.session->doc();
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  doc.wait_idle();
  ASSERT_TRUE(h.session->apply(cmd::SetRoundingPreview{2.5}));
  doc.wait_idle();
  h.frame();
  ASSERT_NE(doc.rounded_preview(), nullptr);
  EXPECT_EQ(h.session->ui_state().gl->rounded_ptr, doc.rounded_preview());
  EXPECT_FLOAT_EQ(h.session->ui_state().rounding_slider, 2.5f);
  ASSERT_TRUE(h.session->apply(cmd::Undo{}));
  doc.wait_idle();
  h.frame();
  EXPECT_EQ(doc.rounded_preview(), nullptr);
  EXPECT_FLOAT_EQ(h.session->ui_state().rounding_slider, 0.0f);
  ASSERT_TRUE(h.session->apply(cmd::Redo{}));
  doc.wait_idle();
  h.frame();
  ASSERT_NE(doc.rounded_preview(), nullptr);
  EXPECT_DOUBLE_EQ(doc.rounded_preview()->radius, 2.5);
}

TEST(Ui, ViewPresetMovesCameraAndNewModelIsFitted) {
  Headless h;
  REQUIRE_GL(h);
  auto& doc = h.session->doc();
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  doc.wait_idle();
  h.frame();
  const auto& cam = h.session->ui_state().camera;
  EXPECT_NEAR(cam.target().x, doc.model()->bounds.center().x, 1e-9);
  ASSERT_TRUE(h.session->apply(cmd::View{ViewPreset::Top}));
  h.frame();
  EXPECT_GT(cam.pitch(), 1.5);
  ASSERT_TRUE(h.session->apply(cmd::View{ViewPreset::Front}));
  h.frame();
  EXPECT_NEAR(cam.pitch(), 0.0, 1e-12);
}

TEST(Headless, RepeatedRunsAreBitIdentical) {
  if (default_headless_backend().empty()) GTEST_SKIP();
  auto script = parse_script(R"([{"open": ")" + kSample + R"("}, {"frames": 2}, {"view": "iso"},
                                 {"wireframe": true}, {"frames": 1}])");
  ASSERT_TRUE(script);
  GuiOptions o;
  o.size = "320x200";
  auto a = run_headless(o, *script);
  if (!a) GTEST_SKIP() << a.error().message;
  auto b = run_headless(o, *script);
  ASSERT_TRUE(b);
  EXPECT_EQ(a->image.width, 320);
  EXPECT_EQ(a->image.rgba, b->image.rgba);
  EXPECT_TRUE(a->command_errors.empty());
}

TEST(Headless, FailingCommandIsReportedAndRunGoesOn) {
  if (default_headless_backend().empty()) GTEST_SKIP();
  auto script = parse_script(R"([{"open": "/no/such/file.npy"}, {"frames": 1}, {"rounding_preview": 99}])");
  ASSERT_TRUE(script);
  GuiOptions o;
  o.size = "320x200";
  auto r = run_headless(o, *script);
  if (!r) GTEST_SKIP() << r.error().message;
  ASSERT_EQ(r->command_errors.size(), 2u);
  EXPECT_NE(r->command_errors[0].find("/no/such/file.npy"), std::string::npos);
  EXPECT_GE(r->frames, 4);
}

TEST(Cli, GuiSubcommandRunsHeadlessAndWritesScreenshot) {
  if (default_headless_backend().empty()) GTEST_SKIP();
  std::string out = (std::filesystem::temp_directory_path() / "pc_ui_cli.png").string();
  std::filesystem::remove(out);
  CLI::App app;
  int rc = -1;
  register_gui_command(app, rc);
  std::vector<std::string> args = {"prismcad", "gui", "--headless", "--backend", "egl", "--size", "200x120",
                                   "--screenshot", out, kSample};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  app.parse(int(argv.size()), argv.data());
  if (rc == 1) GTEST_SKIP() << "egl unavailable";
  EXPECT_EQ(rc, 0);
  auto img = render::read_png(out);
  ASSERT_TRUE(img) << img.error().message;
  EXPECT_EQ(img->width, 200);
  EXPECT_EQ(img->height, 120);
}

TEST(Ui, SceneIsRedrawnOnlyWhenSomethingChanged) {
  Headless h;
  REQUIRE_GL(h);
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  h.session->doc().wait_idle();
  h.frame();
  size_t n = h.session->ui_state().gl->scene_draws;
  h.frame();
  h.frame();
  EXPECT_EQ(h.session->ui_state().gl->scene_draws, n);
  h.session->ui_state().camera.orbit(5, 0);
  h.frame();
  EXPECT_EQ(h.session->ui_state().gl->scene_draws, n + 1);
  ASSERT_TRUE(h.session->apply(cmd::SetWireframe{true}));
  h.frame();
  EXPECT_EQ(h.session->ui_state().gl->scene_draws, n + 2);
}

TEST(Window, OpensRunsFramesAndSavesSettingsWhenADisplayExists) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no DISPLAY (run under xvfb-run for this test)";
  auto cfg = std::filesystem::temp_directory_path() / "pc_ui_window_cfg";
  std::filesystem::remove_all(cfg);
  setenv("XDG_CONFIG_HOME", cfg.c_str(), 1);
  // PRISMCAD_TEST_WINDOW_FRAMES keeps the window up longer (to take a screenshot of it by hand).
  const char* frames = std::getenv("PRISMCAD_TEST_WINDOW_FRAMES");
  EXPECT_EQ(open_gui(kSample, frames ? std::atoi(frames) : 5), 0);
  // Layout and recent files persist, written atomically into the config folder.
  EXPECT_TRUE(std::filesystem::exists(cfg / "prismcad" / "imgui.ini"));
  auto recent = std::filesystem::path(cfg / "prismcad" / "recent.txt");
  ASSERT_TRUE(std::filesystem::exists(recent));
  std::filesystem::remove_all(cfg);
}

TEST(Cli, OsmesaBackendRunsTheOsmesaRunnerBesideTheBinary) {
  // prismcad-gui-osmesa is built into the same bin/ folder as this test; the gui command execs it.
  auto runner = std::filesystem::read_symlink("/proc/self/exe").parent_path() / "prismcad-gui-osmesa";
  if (!std::filesystem::exists(runner)) GTEST_SKIP() << "no " << runner;
  std::string out = (std::filesystem::temp_directory_path() / "pc_ui_cli_osmesa.png").string();
  std::filesystem::remove(out);
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    CLI::App app;
    int rc = -1;
    register_gui_command(app, rc);
    std::vector<std::string> args = {"prismcad", "gui", "--headless", "--backend", "osmesa", "--size", "160x100",
                                     "--screenshot", out, kSample};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    app.parse(int(argv.size()), argv.data());
    _exit(rc == 0 ? 0 : 100 + rc);  // reached only if the exec failed
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  auto img = render::read_png(out);
  ASSERT_TRUE(img) << img.error().message;
  EXPECT_EQ(img->width, 160);
}

TEST(Ui, HeadGalleryRendersThumbnailsOnceAndAClickSelectsThePair) {
  Headless h(1280, 800);
  REQUIRE_GL(h);
  if (h.session->doc().options().extrusion_weights.empty()) GTEST_SKIP() << "no network weights";
  ASSERT_TRUE(h.session->apply(cmd::Panel{PanelId::Heads, true}));
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  h.session->doc().wait_idle();
  const HeadGallery* g = h.session->doc().head_gallery();
  ASSERT_NE(g, nullptr);
  h.frame();
  ui::HeadsGl& gl = *h.session->ui_state().heads_gl;
  const size_t first = gl.renders;
  EXPECT_GT(first, 3u);                      // the visible rows
  EXPECT_LT(first, g->ranking.pairs.size()); // not the rows scrolled out of view
  h.frame();
  h.frame();
  EXPECT_EQ(gl.renders, first);              // cached textures afterwards
  ASSERT_GT(gl.buttons.size(), 1u);
  // Click the second thumbnail: press and release over it.
  const auto r = gl.buttons[1];
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = ImVec2((r.x0 + r.x1) / 2, (r.y0 + r.y1) / 2);
  h.frame();
  io.MouseDown[0] = true;
  h.frame();
  io.MouseDown[0] = false;
  auto cmds = h.frame();
  ASSERT_EQ(cmds.size(), 1u);
  auto* sel = std::get_if<cmd::SelectHead>(&cmds[0]);
  ASSERT_NE(sel, nullptr);
  EXPECT_EQ(sel->recipe, g->ranking.pairs[1].result.recipe);
  EXPECT_EQ(sel->orientation, g->ranking.pairs[1].orientation_index);
  h.session->doc().wait_idle();  // the frame applied it
  EXPECT_EQ(h.session->doc().chosen_pair(), 1);
  ASSERT_NE(h.session->doc().profiles(), nullptr);
  EXPECT_EQ(h.session->doc().profiles()->recipe, sel->recipe);
  EXPECT_EQ(h.session->doc().head_gallery(), g);
  h.frame();
  EXPECT_EQ(gl.renders, first);  // selecting does not re-render the gallery
}

TEST(Ui, SketchBrowserClickSwapsTheCandidateAndTheCadRebuilds) {
  Headless h(1280, 800);
  REQUIRE_GL(h);
  if (h.session->doc().options().assets.extrusion_weights.empty()) GTEST_SKIP() << "no reconstruction assets";
  // The GUI reconstructs on demand: opening the sketch browser asks for it.
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  h.session->doc().wait_idle();
  EXPECT_EQ(h.session->doc().reconstruction(), nullptr);
  ASSERT_TRUE(h.session->apply(cmd::Panel{PanelId::Sketches, true}));
  h.session->doc().wait_idle();
  const ReconstructResult* r = h.session->doc().reconstruction();
  ASSERT_NE(r, nullptr);
  ASSERT_NE(h.session->doc().cad_preview(), nullptr);
  h.frame();
  const auto& buttons = h.session->ui_state().sketches.buttons;
  auto it = std::find_if(buttons.begin(), buttons.end(), [&](const auto& b) {
    return b.candidate != r->loops[size_t(b.loop)].chosen && b.y1 < 760;  // on screen
  });
  ASSERT_NE(it, buttons.end());
  const auto b = *it;
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = ImVec2((b.x0 + b.x1) / 2, (b.y0 + b.y1) / 2);
  h.frame();
  io.MouseDown[0] = true;
  h.frame();
  io.MouseDown[0] = false;
  auto cmds = h.frame();
  ASSERT_EQ(cmds.size(), 1u);
  auto* sw = std::get_if<cmd::SwapSketch>(&cmds[0]);
  ASSERT_NE(sw, nullptr);
  EXPECT_EQ(sw->loop, b.loop);
  EXPECT_EQ(sw->candidate, b.candidate);
  h.session->doc().wait_idle();
  ASSERT_NE(h.session->doc().cad_preview(), nullptr);
  EXPECT_EQ(h.session->doc().cad_preview()->result.loops[size_t(b.loop)].chosen, b.candidate);
  ASSERT_TRUE(h.session->apply(cmd::Undo{}));
  h.session->doc().wait_idle();
  EXPECT_EQ(h.session->doc().cad_preview()->result.loops[size_t(b.loop)].chosen, r->loops[size_t(b.loop)].chosen);
}

TEST(Ui, UnchangedFrameDrawsNothingAndAPartialFrameEqualsAFullOne) {
  Headless h(1280, 800);
  REQUIRE_GL(h);
  if (h.session->doc().options().extrusion_weights.empty()) GTEST_SKIP() << "no network weights";
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  ASSERT_TRUE(h.session->apply(cmd::Panel{PanelId::Heads, true}));
  h.session->doc().wait_idle();
  for (int i = 0; i < 3; ++i) h.frame();
  // Nothing changed: nothing is drawn.
  h.frame();
  EXPECT_FALSE(h.session->last_frame_drawn());
  EXPECT_EQ(h.session->last_frame_pixels(), 0);
  // The mouse over a thumbnail: its highlight and tooltip are drawn, a part of the image only.
  const ui::HeadsGl& gl = *h.session->ui_state().heads_gl;
  ASSERT_GT(gl.buttons.size(), 2u);
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = ImVec2((gl.buttons[2].x0 + gl.buttons[2].x1) / 2, (gl.buttons[2].y0 + gl.buttons[2].y1) / 2);
  h.frame();
  EXPECT_TRUE(h.session->last_frame_drawn());
  EXPECT_GT(h.session->last_frame_pixels(), 0);
  EXPECT_LT(h.session->last_frame_pixels(), 1280L * 800 / 2);
  h.frame();  // the tooltip settles (ImGui sizes it on its second frame)
  const render::Image partial = h.fb.read_rgba();
  // The same frame drawn from scratch gives the same pixels.
  h.session->invalidate();
  h.frame();
  EXPECT_EQ(h.session->last_frame_pixels(), 1280L * 800);
  const render::Image full = h.fb.read_rgba();
  ASSERT_EQ(partial.rgba.size(), full.rgba.size());
  EXPECT_TRUE(partial.rgba == full.rgba) << "a partially redrawn frame differs from the full redraw";
  // The mouse leaves: the highlight goes again, and the image is the idle one.
  io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
  h.frame();
  h.frame();
  h.frame();
  EXPECT_FALSE(h.session->last_frame_drawn());
}

// A drag over the viewport orbits the camera; while it lasts the scene is drawn at half resolution,
// and the frame after the release draws it in full again. The wheel likewise.
TEST(Ui, DraggingTheViewDrawsAtHalfResolutionAndTheReleaseRedrawsInFull) {
  Headless h(1280, 800);
  REQUIRE_GL(h);
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  h.session->doc().wait_idle();
  for (int i = 0; i < 3; ++i) h.frame();
  ui::UiState& st = h.session->ui_state();
  ASSERT_TRUE(st.gl);
  const int fw = st.gl->viewport.width(), fh = st.gl->viewport.height();
  ASSERT_GT(fw, 200);
  ASSERT_GT(fh, 200);
  const double yaw0 = st.camera.yaw();
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = ImVec2(640, 420);
  h.frame();
  io.MouseDown[0] = true;
  h.frame();
  for (int i = 0; i < 4; ++i) {
    io.MousePos.x += 15;
    h.frame();
  }
  EXPECT_TRUE(st.view_interacting);
  EXPECT_NE(st.camera.yaw(), yaw0);
  EXPECT_EQ(st.gl->viewport.width(), fw / 2);
  EXPECT_EQ(st.gl->viewport.height(), fh / 2);
  io.MouseDown[0] = false;
  h.frame();
  h.frame();
  EXPECT_FALSE(st.view_interacting);
  EXPECT_EQ(st.gl->viewport.width(), fw);
  EXPECT_EQ(st.gl->viewport.height(), fh);
  // The wheel zooms: the zoomed view comes at half resolution, the frame after in full.
  const double d0 = st.camera.distance();
  io.MouseWheel = 1;
  h.frame();
  io.MouseWheel = 0;
  EXPECT_NE(st.camera.distance(), d0);
  h.frame();
  EXPECT_EQ(st.gl->viewport.width(), fw / 2);
  h.frame();
  EXPECT_EQ(st.gl->viewport.width(), fw);
  io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
}

TEST(Ui, ParameterDragPreviewsTheCadAndTheReleaseCommitsOneUndoableEdit) {
  Headless h(1280, 800);
  REQUIRE_GL(h);
  if (h.session->doc().options().assets.extrusion_weights.empty()) GTEST_SKIP() << "no reconstruction assets";
  Document& d = h.session->doc();
  const ReconstructResult* r = open_reconstructed(h);
  ASSERT_NE(r, nullptr);
  const auto [loop, dim] = first_dimension(d, *r);
  ASSERT_GE(loop, 0);
  const CadPreview* before = d.cad_preview();
  ASSERT_NE(before, nullptr);
  const double volume0 = before->result.solid.volume();
  // Dragging: three previews, none of them an edit.
  const double v1 = dim.value + 0.25 * (dim.max - dim.value);
  for (double v : {dim.value + 0.05 * (v1 - dim.value), dim.value + 0.5 * (v1 - dim.value), v1})
    ASSERT_TRUE(h.session->apply(cmd::PreviewParameter{loop, dim.name, v}));
  EXPECT_TRUE(d.previewing());
  d.wait_idle();
  const CadPreview* preview = d.cad_preview();
  ASSERT_NE(preview, nullptr);
  ASSERT_FALSE(d.stages().cad.pending);
  EXPECT_NEAR(shown_dimension(d, loop, dim.name), v1, 1e-6) << "the preview shows the last dragged value";
  // The Document replaces its preview when the release's rebuild lands: keep what is compared after.
  const bool preview_valid = preview->result.valid;
  const double preview_volume = preview_valid ? preview->result.solid.volume() : 0.0;
  if (preview_valid) EXPECT_NE(preview_volume, volume0);
  EXPECT_EQ(d.state().sketch_edits.sketch.count(loop), 0u) << "a preview is not an edit";
  // The release commits it: one edit, the same value, undoable back to the start.
  ASSERT_TRUE(h.session->apply(cmd::SetParameter{loop, dim.name, v1}));
  EXPECT_FALSE(d.previewing());
  d.wait_idle();
  ASSERT_NE(d.cad_preview(), nullptr);
  ASSERT_EQ(d.state().sketch_edits.sketch.count(loop), 1u);
  if (preview_valid && d.cad_preview()->result.valid)
    EXPECT_NEAR(d.cad_preview()->result.solid.volume(), preview_volume, 1e-6 * std::abs(preview_volume));
  ASSERT_TRUE(h.session->apply(cmd::Undo{}));
  d.wait_idle();
  ASSERT_NE(d.cad_preview(), nullptr);
  EXPECT_EQ(d.state().sketch_edits.sketch.count(loop), 0u);
  EXPECT_NEAR(d.cad_preview()->result.solid.volume(), volume0, 1e-9 * std::abs(volume0));
}

// A drag faster than the builder: the rebuild of a value that a newer value overtook while it was
// being built is still shown (it is newer than what is on screen), and the newer one follows.
TEST(Ui, ADragFasterThanTheBuilderShowsEachFinishedRebuild) {
  Headless h(1280, 800);
  REQUIRE_GL(h);
  if (h.session->doc().options().assets.extrusion_weights.empty()) GTEST_SKIP() << "no reconstruction assets";
  Document& d = h.session->doc();
  const ReconstructResult* r = open_reconstructed(h);
  ASSERT_NE(r, nullptr);
  const auto [loop, dim] = first_dimension(d, *r);
  ASSERT_GE(loop, 0);
  EXPECT_EQ(d.cad_shown_draft(), 0u);
  const double v1 = dim.value + 0.1 * (dim.max - dim.value), v2 = dim.value + 0.2 * (dim.max - dim.value);
  ASSERT_TRUE(h.session->apply(cmd::PreviewParameter{loop, dim.name, v1}));
  const uint64_t id1 = d.draft_id();
  ASSERT_GT(id1, 0u);
  // The worker builds v1; its completion waits until the document polls. Then v2 is asked for.
  for (int i = 0; i < 20000 && (d.job_status().running || d.job_status().queued > 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(h.session->apply(cmd::PreviewParameter{loop, dim.name, v2}));
  const uint64_t id2 = d.draft_id();
  ASSERT_GT(id2, id1);
  d.poll();
  EXPECT_GE(d.cad_shown_draft(), id1) << "the overtaken value's finished rebuild is shown";
  ASSERT_NE(d.cad_preview(), nullptr);
  if (d.stages().cad.pending) {
    EXPECT_EQ(d.cad_shown_draft(), id1);
    EXPECT_NEAR(shown_dimension(d, loop, dim.name), v1, 1e-6);
  }
  d.wait_idle();
  EXPECT_FALSE(d.stages().cad.pending);
  EXPECT_EQ(d.cad_shown_draft(), id2);
  EXPECT_NEAR(shown_dimension(d, loop, dim.name), v2, 1e-6);
  // The release commits v2; the preview is then the edit state's again.
  ASSERT_TRUE(h.session->apply(cmd::SetParameter{loop, dim.name, v2}));
  d.wait_idle();
  EXPECT_EQ(d.draft_id(), 0u);
  EXPECT_EQ(d.cad_shown_draft(), 0u);
  EXPECT_EQ(d.state().sketch_edits.sketch.count(loop), 1u);
}

TEST(Ui, InterpolationFramesAreExportedAsPngs) {
  Headless h(1280, 800);
  REQUIRE_GL(h);
  if (h.session->doc().options().assets.extrusion_weights.empty()) GTEST_SKIP() << "no reconstruction assets";
  Document& d = h.session->doc();
  ASSERT_TRUE(h.session->apply(cmd::Open{kSample}));
  ASSERT_TRUE(h.session->apply(cmd::Panel{PanelId::Interpolation, true}));
  d.wait_idle();
  ASSERT_NE(d.profiles(), nullptr);
  const auto refs = profile_loop_refs(*d.profiles());
  if (refs.size() < 2) GTEST_SKIP() << "the sample's chosen pair has fewer than two loops";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("prismcad_interp_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  // Before any interpolation there is nothing to export: an error, shown in the UI.
  EXPECT_FALSE(h.session->apply(cmd::ExportInterpolation{dir.string(), 3}));
  ASSERT_TRUE(d.error().has_value());
  ASSERT_TRUE(h.session->apply(cmd::DismissError{}));
  ASSERT_TRUE(h.session->apply(cmd::Interpolate{0, int(refs.size()) - 1, 0.5}));
  d.wait_idle();
  // From a script line, as a headless run issues it.
  auto script = parse_script("[{\"export_interpolation\": {\"dir\": \"" + dir.string() + "\", \"frames\": 4}}]");
  ASSERT_TRUE(script) << script.error().message;
  ASSERT_EQ(script->size(), 1u);
  ASSERT_TRUE(h.session->apply((*script)[0]));
  d.wait_idle();
  ASSERT_FALSE(d.error().has_value()) << d.error()->message;
  std::vector<render::Image> frames;
  for (int i = 0; i < 4; ++i) {
    const auto path = dir / interpolation_frame_name(i);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    auto img = render::read_png(path.string());
    ASSERT_TRUE(img) << img.error().message;
    EXPECT_GT(img->width, 0);
    frames.push_back(std::move(*img));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / interpolation_frame_name(4)));
  for (const auto& e : std::filesystem::directory_iterator(dir))  // no temporaries left behind
    EXPECT_EQ(e.path().extension(), ".png") << e.path();
  ASSERT_EQ(frames.front().rgba.size(), frames.back().rgba.size());
  EXPECT_FALSE(frames.front().rgba == frames.back().rgba) << "t = 0 and t = 1 give the same picture";
  // A file where the directory should be: the error names it and is shown.
  const std::filesystem::path file = dir / "not_a_dir";
  { std::ofstream(file.string()) << "x"; }
  EXPECT_FALSE(h.session->apply(cmd::ExportInterpolation{file.string(), 3}));
  ASSERT_TRUE(d.error().has_value());
  EXPECT_NE(d.error()->message.find("not_a_dir"), std::string::npos) << d.error()->message;
  std::filesystem::remove_all(dir);
}
