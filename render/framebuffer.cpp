#include "render/framebuffer.h"

#include <cstring>
#include <string>

#include "render/gl.h"

namespace prismcad::render {

Framebuffer::~Framebuffer() { release(); }

void Framebuffer::release() {
  if (depth_) glDeleteRenderbuffers(1, &depth_);
  if (tex_) glDeleteTextures(1, &tex_);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  fbo_ = tex_ = depth_ = 0;
  w_ = h_ = 0;
}

Status Framebuffer::resize(int width, int height) {
  if (width <= 0 || height <= 0)
    return Error(ErrorKind::InvalidValue,
                 "framebuffer size " + std::to_string(width) + "x" + std::to_string(height) + " is empty");
  if (fbo_ && width == w_ && height == h_) return {};
  release();
  GLint prev = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenTextures(1, &tex_);
  glBindTexture(GL_TEXTURE_2D, tex_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex_, 0);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
  GLenum st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev));
  if (st != GL_FRAMEBUFFER_COMPLETE) {
    release();
    return Error(ErrorKind::Unsupported, "framebuffer incomplete (status " + std::to_string(st) + ")");
  }
  w_ = width;
  h_ = height;
  return {};
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, w_, h_);
}

void Framebuffer::unbind() { glBindFramebuffer(GL_FRAMEBUFFER, 0); }

Image Framebuffer::read_rgba() const {
  Image img;
  if (!fbo_) return img;
  img.width = w_;
  img.height = h_;
  img.rgba.resize(size_t(w_) * h_ * 4);
  GLint prev = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev));
  flip_rows(img);
  return img;
}

}  // namespace prismcad::render
