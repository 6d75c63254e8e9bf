#include "blendmetric/render/render_target.h"

#include <algorithm>
#include <stdexcept>

#include "blendmetric/render/gl_functions.h"

namespace blendmetric::render {

RenderTarget::RenderTarget(int samples) : requested_samples_(std::max(1, samples)) {}

RenderTarget::~RenderTarget() { release(); }

void RenderTarget::release() {
  if (draw_fbo_) glDeleteFramebuffers(1, &draw_fbo_);
  if (resolve_fbo_) glDeleteFramebuffers(1, &resolve_fbo_);
  if (color_rb_) glDeleteRenderbuffers(1, &color_rb_);
  if (depth_rb_) glDeleteRenderbuffers(1, &depth_rb_);
  if (resolve_depth_rb_) glDeleteRenderbuffers(1, &resolve_depth_rb_);
  if (texture_) glDeleteTextures(1, &texture_);
  draw_fbo_ = resolve_fbo_ = color_rb_ = depth_rb_ = resolve_depth_rb_ = texture_ = 0;
}

void RenderTarget::allocate(int width, int height) {
  release();
  width_ = width;
  height_ = height;
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(requested_samples_, 1, std::max(1, static_cast<int>(max_samples)));

  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glGenFramebuffers(1, &resolve_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);

  if (samples_ > 1) {
    glGenRenderbuffers(1, &color_rb_);
    glBindRenderbuffer(GL_RENDERBUFFER, color_rb_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
    glGenRenderbuffers(1, &depth_rb_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width,
                                     height);
    glGenFramebuffers(1, &draw_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  } else {
    // Without MSAA the texture is drawn into directly.
    glGenRenderbuffers(1, &resolve_depth_rb_);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_depth_rb_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              resolve_depth_rb_);
  }
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("OpenGL framebuffer incomplete");
  }
}

void RenderTarget::begin(int width, int height, const std::array<float, 4>& background) {
  if (width < 1 || height < 1) throw std::invalid_argument("render size must be at least 1x1");
  if (width != width_ || height != height_ || texture_ == 0) allocate(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 1 ? draw_fbo_ : resolve_fbo_);
  glViewport(0, 0, width, height);
  glClearColor(background[0], background[1], background[2], background[3]);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void RenderTarget::resolve() {
  if (samples_ > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Image RenderTarget::read_pixels() const {
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgba.resize(static_cast<size_t>(width_) * height_ * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  // OpenGL's rows start at the bottom.
  const size_t row = static_cast<size_t>(width_) * 4;
  for (int y = 0; y < height_ / 2; ++y) {
    std::swap_ranges(img.rgba.begin() + static_cast<long>(y * row),
                     img.rgba.begin() + static_cast<long>((y + 1) * row),
                     img.rgba.begin() + static_cast<long>((height_ - 1 - y) * row));
  }
  return img;
}

}  // namespace blendmetric::render
