#include "render/thumbnail.h"

#include "render/gl.h"

namespace prismcad::render {

Status Thumbnail::render(MeshRenderer& renderer, const TriMesh& mesh, const ThumbnailOptions& opts) {
  GLint prev_fb = 0, vp[4];
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fb);
  glGetIntegerv(GL_VIEWPORT, vp);
  if (auto s = fb_.resize(opts.size, opts.size); !s) return s;
  fb_.bind();
  glClearColor(opts.background[0], opts.background[1], opts.background[2], opts.background[3]);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!mesh.empty()) {
    renderer.upload(mesh);
    OrbitCamera cam;
    cam.set_view(opts.yaw, opts.pitch);
    cam.fit(mesh_bounds(mesh));
    glEnable(GL_DEPTH_TEST);
    renderer.draw(cam.view(), cam.projection(1.0), opts.style);
    glDisable(GL_DEPTH_TEST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fb));
  glViewport(vp[0], vp[1], vp[2], vp[3]);
  return {};
}

}  // namespace prismcad::render
