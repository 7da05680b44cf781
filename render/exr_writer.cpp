// OpenEXR output: the only file of the project that includes OpenEXR headers (STYLE.md).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <half.h>

#include "render/image_writer.h"

namespace styleerd::render {

Status write_exr(const std::string& path, int width, int height, std::span<const float> rgba,
                 std::span<const float> depth_m) {
  if (width <= 0 || height <= 0) return Error{path + ": invalid image size"};
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  if (rgba.size() != 4 * n || depth_m.size() != n) {
    return Error{path + ": pixel buffers do not match the image size"};
  }
  std::vector<half> colour(4 * n);
  for (size_t i = 0; i < 4 * n; ++i) colour[i] = half(rgba[i]);

  namespace fs = std::filesystem;
  const fs::path target(path);
  std::string temporary_name = target.filename().string();
  temporary_name.append(".partial");
  const fs::path temporary = target.parent_path() / temporary_name;
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const char* name : {"R", "G", "B", "A"})
      header.channels().insert(name, Imf::Channel(Imf::HALF));
    header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(temporary.c_str(), header);
    Imf::FrameBuffer frame;
    const size_t pixel = 4 * sizeof(half);
    const char* names[] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c) {
      frame.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(colour.data() + c),
                                        pixel, pixel * static_cast<size_t>(width)));
    }
    frame.insert("Z",
                 Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(depth_m.data())),
                            sizeof(float), sizeof(float) * static_cast<size_t>(width)));
    file.setFrameBuffer(frame);
    file.writePixels(height);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(temporary, ec);
    return Error{path + ": EXR write failed: " + e.what()};
  }
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    return Error{path + ": cannot rename the finished file into place: " + ec.message()};
  }
  return Status::Ok();
}

}  // namespace styleerd::render
