#include <filesystem>
#include <vector>

#include <stb/stb_image.h>
#include <catch2/catch.hpp>

#include "render/image_writer.h"
#include "tests/test_paths.h"

using namespace styleerd;

TEST_CASE("write_png rejects bad sizes and buffers, naming the file", "[png_writer]") {
  const std::filesystem::path dir = test::temp_dir("png-writer-bad");
  const std::string path = (dir / "a.png").string();
  std::vector<unsigned char> pixels(4 * 4 * 3, 0);
  Status zero = render::write_png(path, 0, 4, 3, pixels);
  REQUIRE_FALSE(zero.ok());
  CHECK(zero.error().find(path) == 0);
  CHECK_FALSE(render::write_png(path, 4, 4, 2, pixels).ok());  // 2 channels
  CHECK_FALSE(render::write_png(path, 4, 5, 3, pixels).ok());  // buffer too small
  CHECK_FALSE(render::write_png((dir / "missing" / "a.png").string(), 4, 4, 3, pixels).ok());
  CHECK_FALSE(std::filesystem::exists(path));
}

TEST_CASE("write_png writes pixels that read back exactly, rows top to bottom", "[png_writer]") {
  const std::filesystem::path dir = test::temp_dir("png-writer");
  const std::string path = (dir / "rgba.png").string();
  const int w = 3, h = 2;
  std::vector<float> rgba(static_cast<size_t>(4 * w * h));
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = static_cast<float>(i % 5) / 4.0f;
  rgba[0] = -1.0f;  // clamped to 0
  rgba[1] = 7.0f;   // clamped to 1
  std::vector<unsigned char> bytes(rgba.size());
  render::rgba_float_to_bytes(rgba, bytes);
  CHECK(bytes[0] == 0);
  CHECK(bytes[1] == 255);
  CHECK(bytes[2] == 128);  // 0.5 -> 127.5 rounds up
  REQUIRE(render::write_png(path, w, h, 4, bytes).ok());
  int rw = 0, rh = 0, channels = 0;
  unsigned char* back = stbi_load(path.c_str(), &rw, &rh, &channels, 4);
  REQUIRE(back != nullptr);
  CHECK(rw == w);
  CHECK(rh == h);
  CHECK(std::vector<unsigned char>(back, back + bytes.size()) == bytes);
  stbi_image_free(back);
}
