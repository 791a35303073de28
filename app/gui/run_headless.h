#pragma once
// The headless runner: an off-screen context (egl or osmesa), the same UI code as the window, a script
// of commands, a fixed delta time (1/60 s), no ini file, the fixed start camera; the final frame is read
// back from an RGBA8 framebuffer. Repeated runs give bit-identical images.
//
// Each script command is applied as the UI would apply it; a failing one (a file that cannot be read)
// is shown in the UI as for a user and the run goes on. After each command the runner waits for the
// background work it started, so a screenshot shows a settled state. {"frames": N} renders N frames.

#include <string>
#include <vector>

#include "app/gui/gui_options.h"
#include "core/common/expected.h"
#include "core/document/command.h"
#include "render/image.h"

namespace prismcad::app {

struct HeadlessResult {
  render::Image image;           ///< the last frame, top row first
  std::string backend;           ///< the context used
  int frames = 0;                ///< frames rendered in all
  double first_frame_ms = 0;     ///< from the start of run_headless to the end of the first frame
  std::vector<double> bench_ms;  ///< per timed frame (--bench-frames), each ended by glFinish
  std::vector<std::string> command_errors;  ///< failures shown in the UI, in order
};

/// Runs `script` headless. Errors: no headless backend, context or ImGui failure (not command failures).
Expected<HeadlessResult> run_headless(const GuiOptions& opts, const std::vector<Command>& script);

/// The backend a headless run uses when none is named: the first of render::compiled_backends()
/// other than glfw that creates a context here.
std::string default_headless_backend();

/// `prismcad gui --headless ...`: reads the script, runs, writes the screenshot, prints timings.
/// Returns the process exit code (0; 1 when the run could not happen; 2 on a usage error).
int headless_main(const GuiOptions& opts);

}  // namespace prismcad::app
