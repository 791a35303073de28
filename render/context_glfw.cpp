// GLFW: a desktop window with a GL 3.3 core context (GLX/EGL through GLVND).
#include <GLFW/glfw3.h>

#include "render/context_backends.h"

namespace prismcad::render::detail {
namespace {

class GlfwContext final : public GlContext {
 public:
  explicit GlfwContext(GLFWwindow* w) : win_(w) {}
  ~GlfwContext() override {
    glfwDestroyWindow(win_);
    glfwTerminate();
  }
  std::string name() const override { return "glfw"; }
  bool headless() const override { return false; }
  void make_current() override { glfwMakeContextCurrent(win_); }
  void swap_buffers() override { glfwSwapBuffers(win_); }
  int width() const override { int w = 0, h = 0; glfwGetFramebufferSize(win_, &w, &h); return w; }
  int height() const override { int w = 0, h = 0; glfwGetFramebufferSize(win_, &w, &h); return h; }
  void* native_window() const override { return win_; }

 private:
  GLFWwindow* win_;
};

}  // namespace

Expected<std::unique_ptr<GlContext>> create_glfw_context(const ContextOptions& opts) {
  if (!glfwInit()) return Error(ErrorKind::Unsupported, "GLFW: cannot start the window system (no display?)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, opts.samples);
  GLFWwindow* win = glfwCreateWindow(opts.width, opts.height, opts.title.c_str(), nullptr, nullptr);
  if (!win) {
    glfwTerminate();
    return Error(ErrorKind::Unsupported, "GLFW: cannot create a GL 3.3 core window");
  }
  glfwMakeContextCurrent(win);
  glfwSwapInterval(opts.vsync ? 1 : 0);
  return std::unique_ptr<GlContext>(new GlfwContext(win));
}

}  // namespace prismcad::render::detail
