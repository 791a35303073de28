#pragma once
// Internal to render/: one creator per backend, each in its own .cpp (context_glfw.cpp, context_egl.cpp,
// context_osmesa.cpp); gl_context.cpp dispatches to those built into this binary.
#include <memory>

#include "render/gl_context.h"

namespace prismcad::render::detail {
Expected<std::unique_ptr<GlContext>> create_glfw_context(const ContextOptions& opts);
Expected<std::unique_ptr<GlContext>> create_egl_context(const ContextOptions& opts);
Expected<std::unique_ptr<GlContext>> create_osmesa_context(const ContextOptions& opts);
}  // namespace prismcad::render::detail
