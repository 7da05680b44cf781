#include "render/offscreen_target.h"

#include <algorithm>
#include <string>

#include "render/gl.h"

namespace styleerd::render {

namespace {

template <typename T>
void flip_rows(std::vector<T>& pixels, int width, int height, int channels) {
  const size_t row = static_cast<size_t>(width) * static_cast<size_t>(channels);
  for (int y = 0; y < height / 2; ++y) {
    std::swap_ranges(pixels.begin() + static_cast<std::ptrdiff_t>(y * row),
                     pixels.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                     pixels.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * row));
  }
}

}  // namespace

OffscreenTarget::~OffscreenTarget() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_) glDeleteRenderbuffers(1, &color_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
}

Status OffscreenTarget::resize(int width_px, int height_px) {
  if (width_px <= 0 || height_px <= 0) {
    return Error{"offscreen target: invalid size " + std::to_string(width_px) + "x" +
                 std::to_string(height_px)};
  }
  if (width_px == width_ && height_px == height_ && fbo_) return Status::Ok();
  if (!fbo_) glGenFramebuffers(1, &fbo_);
  if (!color_) glGenRenderbuffers(1, &color_);
  if (!depth_) glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA16F, width_px, height_px);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width_px, height_px);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    return Error{"offscreen target: framebuffer incomplete (status " + std::to_string(status) +
                 ")"};
  }
  width_ = width_px;
  height_ = height_px;
  return Status::Ok();
}

void OffscreenTarget::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }
void OffscreenTarget::unbind() { glBindFramebuffer(GL_FRAMEBUFFER, 0); }

void OffscreenTarget::read(std::vector<float>& rgba, std::vector<float>& depth) const {
  const size_t n = static_cast<size_t>(width_) * static_cast<size_t>(height_);
  rgba.resize(4 * n);
  depth.resize(n);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, rgba.data());
  glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  flip_rows(rgba, width_, height_, 4);
  flip_rows(depth, width_, height_, 1);
}

void read_window_rgb(int width_px, int height_px, std::vector<unsigned char>& rgb) {
  rgb.resize(static_cast<size_t>(width_px) * static_cast<size_t>(height_px) * 3);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_px, height_px, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  flip_rows(rgb, width_px, height_px, 3);
}

}  // namespace styleerd::render
