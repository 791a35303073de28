// Surfaceless EGL (EGL_MESA_platform_surfaceless): a headless GL 3.3 core context without any display.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "render/context_backends.h"

namespace prismcad::render::detail {
namespace {

class EglContext final : public GlContext {
 public:
  EglContext(EGLDisplay d, EGLContext c, int w, int h) : dpy_(d), ctx_(c), w_(w), h_(h) {}
  ~EglContext() override {
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy_, ctx_);
    eglTerminate(dpy_);
  }
  std::string name() const override { return "egl"; }
  bool headless() const override { return true; }
  void make_current() override { eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_); }
  void swap_buffers() override {}
  int width() const override { return w_; }
  int height() const override { return h_; }

 private:
  EGLDisplay dpy_;
  EGLContext ctx_;
  int w_, h_;
};

std::string egl_error(const char* what) {
  char buf[96];
  snprintf(buf, sizeof buf, "EGL: %s failed (error 0x%x)", what, unsigned(eglGetError()));
  return buf;
}

}  // namespace

Expected<std::unique_ptr<GlContext>> create_egl_context(const ContextOptions& opts) {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  EGLDisplay dpy = EGL_NO_DISPLAY;
  if (get_platform_display) dpy = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) return Error(ErrorKind::Unsupported, "EGL: no surfaceless platform display");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) return Error(ErrorKind::Unsupported, egl_error("eglInitialize"));
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(dpy);
    return Error(ErrorKind::Unsupported, egl_error("eglBindAPI(OpenGL)"));
  }
  const EGLint cfg_attr[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                             EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  EGLConfig cfg = nullptr;
  EGLint n = 0;
  // Surfaceless contexts need no config; pass one when the driver offers it.
  if (!eglChooseConfig(dpy, cfg_attr, &cfg, 1, &n) || n == 0) cfg = nullptr;
  const EGLint ctx_attr[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                             EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, cfg, EGL_NO_CONTEXT, ctx_attr);
  if (ctx == EGL_NO_CONTEXT) {
    std::string e = egl_error("eglCreateContext(3.3 core)");
    eglTerminate(dpy);
    return Error(ErrorKind::Unsupported, e);
  }
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    std::string e = egl_error("eglMakeCurrent(surfaceless)");
    eglDestroyContext(dpy, ctx);
    eglTerminate(dpy);
    return Error(ErrorKind::Unsupported, e);
  }
  return std::unique_ptr<GlContext>(new EglContext(dpy, ctx, opts.width, opts.height));
}

}  // namespace prismcad::render::detail
