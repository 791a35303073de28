#include "render/texture.h"

#include <mutex>
#include <unordered_map>

#include "render/gl.h"

namespace prismcad::render {
namespace {

// Keyed by GL name; several contexts (tests) may live in one process, so it is locked.
std::mutex registry_mutex;
std::unordered_map<unsigned, uint64_t> registry;
uint64_t next_generation = 1;

void changed(unsigned id) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  registry[id] = next_generation++;
}

}  // namespace

uint64_t texture_generation(unsigned id) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  auto it = registry.find(id);
  return it == registry.end() ? 0 : it->second;
}

Texture::~Texture() {
  if (tex_) {
    {
      std::lock_guard<std::mutex> lock(registry_mutex);
      registry.erase(tex_);
    }
    glDeleteTextures(1, &tex_);
  }
}

void Texture::upload(const Image& img) {
  if (!tex_) glGenTextures(1, &tex_);
  GLint prev = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &prev);
  glBindTexture(GL_TEXTURE_2D, tex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, img.width, img.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               img.empty() ? nullptr : img.rgba.data());
  glBindTexture(GL_TEXTURE_2D, GLuint(prev));
  w_ = img.width;
  h_ = img.height;
  changed(tex_);
}

void Texture::copy_from(const Framebuffer& fb, bool linear) {
  if (!fb.valid()) return;
  if (!tex_) glGenTextures(1, &tex_);
  GLint prev_fb = 0, prev_tex = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fb);
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
  fb.bind();
  glBindTexture(GL_TEXTURE_2D, tex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, linear ? GL_LINEAR : GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, linear ? GL_LINEAR : GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glCopyTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 0, 0, fb.width(), fb.height(), 0);
  glBindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fb));
  w_ = fb.width();
  h_ = fb.height();
  changed(tex_);
}

Texture3D::~Texture3D() {
  if (tex_) glDeleteTextures(1, &tex_);
}

void Texture3D::upload(const float* data, int nx, int ny, int nz) {
  if (!tex_) glGenTextures(1, &tex_);
  GLint prev = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_3D, &prev);
  glBindTexture(GL_TEXTURE_3D, tex_);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, nz, ny, nx, 0, GL_RED, GL_FLOAT, data);
  glBindTexture(GL_TEXTURE_3D, GLuint(prev));
}

}  // namespace prismcad::render
