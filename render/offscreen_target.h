// OffscreenTarget: a framebuffer with a half-float RGBA colour and a 24-bit depth + 8-bit
// stencil attachment (the stencil keeps bones drawn over meshes),
// for exporting rendered frames at full precision. Needs a current OpenGL 3.3 context.
#pragma once

#include <vector>

#include "core/motion/result.h"

namespace styleerd::render {

class OffscreenTarget {
 public:
  OffscreenTarget() = default;
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  // (Re)creates the attachments; width and height in pixels, both > 0.
  Status resize(int width_px, int height_px);
  int width() const { return width_; }
  int height() const { return height_; }

  void bind() const;     // draws go here until unbind()
  static void unbind();  // back to the window's framebuffer

  // Pixels of the bound target, rows top to bottom (image order, not GL's bottom-up):
  // rgba has 4 floats per pixel, depth one window-space depth in [0, 1] per pixel.
  void read(std::vector<float>& rgba, std::vector<float>& depth) const;

 private:
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
};

// Reads the window framebuffer (after drawing, before swapping) as 8-bit RGB rows top to
// bottom, for screenshots.
void read_window_rgb(int width_px, int height_px, std::vector<unsigned char>& rgb);

}  // namespace styleerd::render
