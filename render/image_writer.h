// Writing rendered images. Both writers go through a temporary file renamed over the target,
// so a failed write never leaves a partial image. Rows are top to bottom.
#pragma once

#include <span>
#include <string>

#include "core/motion/result.h"

namespace styleerd::render {

// 8-bit PNG; channels 3 (RGB) or 4 (RGBA). pixels.size() == width * height * channels.
Status write_png(const std::string& path, int width, int height, int channels,
                 std::span<const unsigned char> pixels);

// OpenEXR with half-float R, G, B, A and a 32-bit float Z (depth in metres from the camera,
// infinity for background), ZIP compressed. rgba: 4 floats per pixel; depth_m: 1 per pixel.
Status write_exr(const std::string& path, int width, int height, std::span<const float> rgba,
                 std::span<const float> depth_m);

// Converts linear RGBA floats (4 per pixel) to 8-bit sRGB-ish bytes (clamped, gamma 1 since the
// shaders already output display values).
void rgba_float_to_bytes(std::span<const float> rgba, std::span<unsigned char> bytes);

}  // namespace styleerd::render
