#include "app/gui/run_headless.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>

#include "app/gui/gui_session.h"
#include "core/document/command_json.h"
#include "render/framebuffer.h"
#include "render/gl.h"
#include "render/gl_context.h"

namespace prismcad::app {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

std::string default_headless_backend() {
  for (const auto& b : render::compiled_backends())
    if (b != "glfw") return b;
  return {};
}

Expected<HeadlessResult> run_headless(const GuiOptions& opts, const std::vector<Command>& script) {
  Clock::time_point t0 = Clock::now();
  int w = 0, h = 0;
  if (!parse_size(opts.size, w, h))
    return Error(ErrorKind::InvalidValue, "--size '" + opts.size + "': expected WIDTHxHEIGHT, e.g. 1280x800");
  std::string backend = opts.backend.empty() ? default_headless_backend() : opts.backend;
  if (backend.empty()) return Error(ErrorKind::Unsupported, "no headless GL backend is built into this binary");
  if (backend == "glfw") return Error(ErrorKind::InvalidValue, "--headless needs --backend egl or osmesa, not glfw");
  render::ContextOptions co;
  co.width = w;
  co.height = h;
  auto ctx = render::create_context(backend, co);
  if (!ctx) return ctx.error();

  HeadlessResult res;
  res.backend = backend;
  {
    ui::UiOptions uo;
    uo.headless = true;
    DocumentOptions dopts = default_document_options();
    apply_gui_options(opts, dopts);
    GuiSession session(uo, dopts);
    if (auto s = session.init(**ctx); !s) return s.error();
    render::Framebuffer fb;
    if (auto s = fb.resize(w, h); !s) return s.error();
    GuiSession::FrameInput in;
    in.width = w;
    in.height = h;
    in.dt = 1.0f / 60.0f;
    in.target = &fb;
    auto render_frame = [&] {
      session.frame(in);
      ++res.frames;
      if (res.frames == 1) {
        glFinish();
        res.first_frame_ms = ms_since(t0);
      }
    };
    auto run = [&](const Command& c) {
      if (const auto* f = std::get_if<cmd::Frames>(&c)) {
        for (int i = 0; i < f->count; ++i) render_frame();
        return;
      }
      if (auto s = session.apply(c); !s) res.command_errors.push_back(s.error().message);
      session.doc().wait_idle();
    };
    if (!opts.file.empty()) run(cmd::Open{opts.file});
    size_t errors_seen = 0;
    for (const auto& c : script) {
      run(c);
      // Failures that arrived from the worker (an unreadable file) are command errors too.
      if (session.doc().error() && res.command_errors.size() == errors_seen &&
          kind_of(c) == CommandKind::Open)
        res.command_errors.push_back(session.doc().error()->message);
      errors_seen = res.command_errors.size();
    }
    for (int i = 0; i < opts.settle_frames; ++i) render_frame();
    glFinish();
    res.image = fb.read_rgba();
    in.full_redraw = opts.bench_full_redraw;
    for (int i = 0; i < opts.bench_frames; ++i) {
      Clock::time_point tf = Clock::now();
      render_frame();
      glFinish();
      res.bench_ms.push_back(ms_since(tf));
    }
    render::Framebuffer::unbind();
  }
  return res;
}

int headless_main(const GuiOptions& opts) {
  std::vector<Command> script;
  if (!opts.script.empty()) {
    auto s = read_script(opts.script);
    if (!s) {
      std::fprintf(stderr, "prismcad gui: %s\n", s.error().message.c_str());
      return 2;
    }
    script = std::move(*s);
  }
  auto r = run_headless(opts, script);
  if (!r) {
    std::fprintf(stderr, "prismcad gui: %s\n", r.error().message.c_str());
    return 1;
  }
  for (const auto& e : r->command_errors) std::fprintf(stderr, "prismcad gui: command failed (shown in the UI): %s\n", e.c_str());
  if (!opts.screenshot.empty()) {
    if (auto s = render::write_png(opts.screenshot, r->image); !s) {
      std::fprintf(stderr, "prismcad gui: %s\n", s.error().message.c_str());
      return 1;
    }
  }
  std::printf("backend %s, %d frames, first frame after %.1f ms\n", r->backend.c_str(), r->frames, r->first_frame_ms);
  if (!r->bench_ms.empty()) {
    std::vector<double> t = r->bench_ms;
    std::sort(t.begin(), t.end());
    double mean = std::accumulate(t.begin(), t.end(), 0.0) / double(t.size());
    std::printf("frame time over %zu frames: median %.2f ms, mean %.2f ms, min %.2f ms, max %.2f ms\n", t.size(),
                t[t.size() / 2], mean, t.front(), t.back());
  }
  return 0;
}

}  // namespace prismcad::app
