// OSMesa: Mesa's off-screen software context. It renders into client memory; we draw into FBOs, so the
// OSMesa buffer is only what makes the context current. GL functions come from libOSMesa itself.
#include <GL/osmesa.h>

#include <vector>

#include "render/context_backends.h"

namespace prismcad::render::detail {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(OSMesaContext c, int w, int h) : ctx_(c), w_(w), h_(h), buf_(size_t(w) * h * 4) {}
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }
  std::string name() const override { return "osmesa"; }
  bool headless() const override { return true; }
  void make_current() override { OSMesaMakeCurrent(ctx_, buf_.data(), GL_UNSIGNED_BYTE, w_, h_); }
  void swap_buffers() override {}
  int width() const override { return w_; }
  int height() const override { return h_; }

 private:
  OSMesaContext ctx_;
  int w_, h_;
  std::vector<unsigned char> buf_;
};

}  // namespace

Expected<std::unique_ptr<GlContext>> create_osmesa_context(const ContextOptions& opts) {
  const int attr[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                      OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                      OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attr, nullptr);
  if (!ctx) return Error(ErrorKind::Unsupported, "OSMesa: cannot create a GL 3.3 core context");
  auto c = std::make_unique<OsMesaContext>(ctx, opts.width, opts.height);
  c->make_current();
  return std::unique_ptr<GlContext>(std::move(c));
}

}  // namespace prismcad::render::detail
