// Dispatch by backend name. Compiled once per binary flavour with PRISMCAD_HAVE_GLFW / _EGL / _OSMESA.
#include "render/gl_context.h"

#include "render/context_backends.h"
#include "render/gl.h"

namespace prismcad::render {

std::string GlContext::renderer_string() const {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + " / " + (v ? v : "?");
}

bool is_known_backend(const std::string& name) {
  return name == "glfw" || name == "egl" || name == "osmesa";
}

std::vector<std::string> compiled_backends() {
  std::vector<std::string> out;
#ifdef PRISMCAD_HAVE_EGL
  out.push_back("egl");
#endif
#ifdef PRISMCAD_HAVE_OSMESA
  out.push_back("osmesa");
#endif
#ifdef PRISMCAD_HAVE_GLFW
  out.push_back("glfw");
#endif
  return out;
}

Expected<std::unique_ptr<GlContext>> create_context(const std::string& name, const ContextOptions& opts) {
  if (!is_known_backend(name))
    return Error(ErrorKind::InvalidValue, "unknown GL backend '" + name + "' (expected glfw, egl or osmesa)");
  if (opts.width <= 0 || opts.height <= 0 || opts.width > 16384 || opts.height > 16384)
    return Error(ErrorKind::InvalidValue, "context size " + std::to_string(opts.width) + "x" +
                                              std::to_string(opts.height) + " is out of range");
#ifdef PRISMCAD_HAVE_GLFW
  if (name == "glfw") return detail::create_glfw_context(opts);
#endif
#ifdef PRISMCAD_HAVE_EGL
  if (name == "egl") return detail::create_egl_context(opts);
#endif
#ifdef PRISMCAD_HAVE_OSMESA
  if (name == "osmesa") return detail::create_osmesa_context(opts);
#endif
  return Error(ErrorKind::Unsupported, "GL backend '" + name + "' is not built into this binary");
}

}  // namespace prismcad::render
