#include "app/gui/run_window.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "app/gui/gui_session.h"
#include "core/common/atomic_file.h"
#include "render/gl_context.h"

namespace fs = std::filesystem;

namespace prismcad::app {
namespace {

std::string config_dir() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg) return (fs::path(xdg) / "prismcad").string();
  if (home && *home) return (fs::path(home) / ".config" / "prismcad").string();
  return {};
}

std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> out;
  auto bytes = read_file_bytes(path);
  if (!bytes) return out;
  std::istringstream in(*bytes);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

struct DropQueue {
  std::vector<std::string> paths;
  bool exposed = false;  ///< the window system asked for a redraw (its pixels were lost)
};

void on_drop(GLFWwindow* w, int count, const char** paths) {
  auto* q = static_cast<DropQueue*>(glfwGetWindowUserPointer(w));
  for (int i = 0; i < count; ++i) q->paths.emplace_back(paths[i]);
}

}  // namespace

int window_main(const GuiOptions& opts) {
  int w = 0, h = 0;
  if (!parse_size(opts.size, w, h)) {
    std::fprintf(stderr, "prismcad gui: --size '%s': expected WIDTHxHEIGHT\n", opts.size.c_str());
    return 2;
  }
  render::ContextOptions co;
  co.width = w;
  co.height = h;
  co.title = "prismcad";
  auto ctx = render::create_context("glfw", co);
  if (!ctx) {
    std::fprintf(stderr, "prismcad gui: %s (try --headless)\n", ctx.error().message.c_str());
    return 1;
  }
  auto* win = static_cast<GLFWwindow*>((*ctx)->native_window());
  const std::string dir = config_dir();
  const std::string ini = dir.empty() ? "" : (fs::path(dir) / "imgui.ini").string();
  const std::string recent = dir.empty() ? "" : (fs::path(dir) / "recent.txt").string();

  int rc = 0;
  {
    ui::UiOptions uo;
    DocumentOptions dopts = default_document_options();
    apply_gui_options(opts, dopts);
    GuiSession session(uo, dopts);
    if (auto s = session.init(**ctx); !s) {
      std::fprintf(stderr, "prismcad gui: %s\n", s.error().message.c_str());
      return 1;
    }
    ImGui_ImplGlfw_InitForOpenGL(win, true);
    DropQueue drops;
    glfwSetWindowUserPointer(win, &drops);
    glfwSetDropCallback(win, on_drop);
    glfwSetWindowRefreshCallback(win, [](GLFWwindow* w) { static_cast<DropQueue*>(glfwGetWindowUserPointer(w))->exposed = true; });
    if (!ini.empty()) {
      if (auto bytes = read_file_bytes(ini)) ImGui::LoadIniSettingsFromMemory(bytes->data(), bytes->size());
    }
    if (!recent.empty()) session.doc().set_recent_files(read_lines(recent));
    if (!opts.file.empty()) (void)session.apply(cmd::Open{opts.file});

    std::error_code ec;
    if (!dir.empty()) fs::create_directories(dir, ec);
    auto save_settings = [&] {
      if (dir.empty()) return;
      size_t n = 0;
      const char* data = ImGui::SaveIniSettingsToMemory(&n);
      (void)write_file_atomic(ini, std::string(data, n));
      std::string lines;
      for (const auto& f : session.doc().recent_files()) lines += f + "\n";
      (void)write_file_atomic(recent, lines);
      ImGui::GetIO().WantSaveIniSettings = false;
    };
    std::vector<std::string> last_recent = session.doc().recent_files();
    for (int frame = 0; !glfwWindowShouldClose(win) && frame != opts.max_frames; ++frame) {
      // Idle: wait for events (a tenth of a second at most, so finished work still shows promptly).
      if (session.doc().busy() || frame < 2) glfwPollEvents();
      else glfwWaitEventsTimeout(0.1);
      for (const auto& p : drops.paths) (void)session.apply(cmd::Open{p});
      drops.paths.clear();
      GuiSession::FrameInput in;
      glfwGetFramebufferSize(win, &in.width, &in.height);
      in.set_display = false;
      in.platform_new_frame = [] { ImGui_ImplGlfw_NewFrame(); };
      auto t0 = std::chrono::steady_clock::now();
      if (drops.exposed) session.invalidate();
      drops.exposed = false;
      session.frame(in);
      // An unchanged frame draws nothing (app/gui/draw_damage.h): the window keeps showing the last one.
      if (session.last_frame_drawn()) (*ctx)->swap_buffers();
      session.ui_state().last_frame_ms =
          float(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (ImGui::GetIO().WantSaveIniSettings || session.doc().recent_files() != last_recent) {
        save_settings();
        last_recent = session.doc().recent_files();
      }
    }
    save_settings();
    ImGui_ImplGlfw_Shutdown();
  }
  return rc;
}

}  // namespace prismcad::app
