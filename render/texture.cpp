#include "render/texture.h"

#include "render/gl.h"

namespace prismcad::render {

Texture::~Texture() {
  if (tex_) glDeleteTextures(1, &tex_);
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
}

void Texture::copy_from(const Framebuffer& fb) {
  if (!fb.valid()) return;
  if (!tex_) glGenTextures(1, &tex_);
  GLint prev_fb = 0, prev_tex = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fb);
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
  fb.bind();
  glBindTexture(GL_TEXTURE_2D, tex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glCopyTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 0, 0, fb.width(), fb.height(), 0);
  glBindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fb));
  w_ = fb.width();
  h_ = fb.height();
}

}  // namespace prismcad::render
