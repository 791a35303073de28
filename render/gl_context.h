#pragma once
// GlContext: an OpenGL 3.3 core context chosen by name, behind one interface.
//   "glfw"   a window on the desktop (GLFW; X11/Wayland), with input events;
//   "egl"    a surfaceless EGL context (Mesa llvmpipe without a display), headless;
//   "osmesa" an OSMesa off-screen context (Mesa's software renderer), headless.
// Headless contexts render into a framebuffer object (render/framebuffer.h); their default framebuffer
// is not used. A binary can only hold the backends whose GL entry points it links: OSMesa exports its
// own gl* functions, which must not be mixed with the GLVND libOpenGL used by glfw and egl, so
// `prismcad` holds glfw + egl and `prismcad-gui-osmesa` holds osmesa (compiled_backends() says which).

#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"

namespace prismcad::render {

struct ContextOptions {
  int width = 1280;             ///< window or off-screen size, pixels
  int height = 800;
  std::string title = "prismcad";  ///< window title (glfw)
  bool vsync = true;            ///< glfw: swap interval 1
  int samples = 4;              ///< glfw: multisampling of the window (headless draws into FBOs)
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Backend name: "glfw", "egl" or "osmesa".
  virtual std::string name() const = 0;
  virtual bool headless() const = 0;
  virtual void make_current() = 0;
  /// Presents the default framebuffer (glfw); no-op when headless.
  virtual void swap_buffers() = 0;
  /// Framebuffer size in pixels (for glfw, the current window's).
  virtual int width() const = 0;
  virtual int height() const = 0;
  /// The GLFWwindow* of a glfw context (as void*, so this header stays free of GLFW); null otherwise.
  virtual void* native_window() const { return nullptr; }
  /// GL_RENDERER and GL_VERSION strings of the current context.
  std::string renderer_string() const;
};

/// Creates and makes current a context of backend `name`. Errors: unknown name, a backend not built
/// into this binary, no display / no driver.
Expected<std::unique_ptr<GlContext>> create_context(const std::string& name, const ContextOptions& opts = {});

/// Backends compiled into this binary, in order of preference for headless use.
std::vector<std::string> compiled_backends();

/// True for "glfw", "egl", "osmesa".
bool is_known_backend(const std::string& name);

}  // namespace prismcad::render
