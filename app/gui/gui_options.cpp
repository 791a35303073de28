#include "app/gui/gui_options.h"

#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/document/document.h"

namespace prismcad::app {

void add_gui_options(CLI::App& cmd, GuiOptions& o) {
  cmd.add_option("file", o.file, "Model to open (voxel grid, mesh, STEP, JSON)");
  cmd.add_flag("--headless", o.headless, "Render off-screen without a window (scripts, screenshots)");
  cmd.add_option("--backend", o.backend, "GL backend: glfw (window), egl or osmesa (headless)")
      ->check(CLI::IsMember({"glfw", "egl", "osmesa"}));
  cmd.add_option("--size", o.size, "Window or image size, WIDTHxHEIGHT")->capture_default_str();
  cmd.add_option("--script", o.script, "Headless: JSON list of commands to run");
  cmd.add_option("--screenshot", o.screenshot, "Headless: write the final frame to this PNG");
  cmd.add_option("--bench-frames", o.bench_frames, "Headless: time this many frames after the script");
  cmd.add_flag("--bench-full-redraw", o.bench_full_redraw,
               "Headless: the timed frames redraw the whole image even when nothing changed");
  cmd.add_option("--frames", o.max_frames, "Windowed: close after this many frames (smoke tests)");
  cmd.add_option("--fine", o.fine,
                 "Cells per axis of the fine input the view and the deviation overlay show (a multiple of 64; "
                 "0: off, the 64³ grid only, as before)")
      ->capture_default_str()
      ->check([](const std::string& v) -> std::string {
        try {
          const int n = std::stoi(v);
          if (n >= 0 && n <= 1024 && n % 64 == 0) return "";
        } catch (const std::exception&) {
        }
        return "--fine " + v + ": expected 0 (off) or a multiple of 64 in [64, 1024]";
      });
}

void apply_gui_options(const GuiOptions& opts, DocumentOptions& doc) { doc.fine_resolution = opts.fine; }

bool parse_size(const std::string& s, int& width, int& height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) return false;
  if (w < 16 || h < 16 || w > 16384 || h > 16384) return false;
  width = w;
  height = h;
  return true;
}

}  // namespace prismcad::app
