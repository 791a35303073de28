#include "render/side_by_side.h"

#include <algorithm>
#include <cstring>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/gl.h"

namespace prismcad::render {

Expected<Image> render_side_by_side(MeshRenderer& renderer, const std::vector<SidePanel>& panels, const SideBySideOptions& opts) {
  if (panels.empty()) return Error(ErrorKind::InvalidValue, "side by side: no panel");
  const int s = std::max(16, opts.panel), gap = std::max(0, opts.gap);
  Box3d box;
  for (const SidePanel& p : panels)
    if (p.mesh && !p.mesh->empty()) {
      const Box3d b = mesh_bounds(*p.mesh);
      box.add(b.lo);
      box.add(b.hi);
    }
  OrbitCamera cam;
  cam.set_view(opts.yaw, opts.pitch);
  if (!box.empty()) cam.fit(box);

  Image out;
  out.width = int(panels.size()) * s + (int(panels.size()) - 1) * gap;
  out.height = s;
  out.rgba.assign(size_t(out.width) * size_t(out.height) * 4, 0);
  for (size_t i = 0; i < out.rgba.size(); i += 4)
    for (int c = 0; c < 4; ++c) out.rgba[i + size_t(c)] = uint8_t(std::clamp(opts.background[size_t(c)], 0.0f, 1.0f) * 255.0f + 0.5f);

  GLint prev_fb = 0, vp[4];
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fb);
  glGetIntegerv(GL_VIEWPORT, vp);
  Framebuffer fb;
  if (auto st = fb.resize(s, s); !st) return st.error();
  for (size_t k = 0; k < panels.size(); ++k) {
    fb.bind();
    glClearColor(opts.background[0], opts.background[1], opts.background[2], opts.background[3]);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const SidePanel& p = panels[k];
    if (p.mesh && !p.mesh->empty()) {
      renderer.upload(*p.mesh);
      glEnable(GL_DEPTH_TEST);
      renderer.draw(cam.view(), cam.projection(1.0), p.style);
      glDisable(GL_DEPTH_TEST);
    }
    const Image img = fb.read_rgba();
    const int x0 = int(k) * (s + gap);
    for (int y = 0; y < s; ++y)
      std::memcpy(&out.rgba[(size_t(y) * size_t(out.width) + size_t(x0)) * 4], &img.rgba[size_t(y) * size_t(s) * 4], size_t(s) * 4);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fb));
  glViewport(vp[0], vp[1], vp[2], vp[3]);
  return out;
}

}  // namespace prismcad::render
