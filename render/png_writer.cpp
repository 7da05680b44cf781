// PNG through stb_image_write (Debian's libstb ships the implementation compiled).
#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include <stb/stb_image_write.h>

#include "core/io/atomic_file.h"
#include "render/image_writer.h"

namespace styleerd::render {

namespace {

void append_bytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                             static_cast<size_t>(size));
}

}  // namespace

Status write_png(const std::string& path, int width, int height, int channels,
                 std::span<const unsigned char> pixels) {
  if (width <= 0 || height <= 0 || (channels != 3 && channels != 4)) {
    return Error{path + ": invalid image " + std::to_string(width) + "x" + std::to_string(height) +
                 "x" + std::to_string(channels)};
  }
  if (pixels.size() !=
      static_cast<size_t>(width) * static_cast<size_t>(height) * static_cast<size_t>(channels)) {
    return Error{path + ": pixel buffer does not match the image size"};
  }
  std::string bytes;
  if (!stbi_write_png_to_func(append_bytes, &bytes, width, height, channels, pixels.data(),
                              width * channels)) {
    return Error{path + ": PNG encoding failed"};
  }
  return write_file_atomically(path, bytes);
}

void rgba_float_to_bytes(std::span<const float> rgba, std::span<unsigned char> bytes) {
  const size_t n = std::min(rgba.size(), bytes.size());
  for (size_t i = 0; i < n; ++i) {
    bytes[i] = static_cast<unsigned char>(std::lround(std::clamp(rgba[i], 0.0f, 1.0f) * 255.0f));
  }
}

}  // namespace styleerd::render
