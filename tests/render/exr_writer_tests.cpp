#include <filesystem>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "core/io/atomic_file.h"
#include "render/image_writer.h"
#include "tests/test_paths.h"

using namespace styleerd;

TEST_CASE("write_exr rejects bad sizes and leaves nothing behind", "[exr_writer]") {
  const std::filesystem::path dir = test::temp_dir("exr-writer-bad");
  const std::string path = (dir / "a.exr").string();
  std::vector<float> rgba(4 * 4 * 4, 0.5f), depth(4 * 4, 1.0f);
  Status zero = render::write_exr(path, 0, 4, rgba, depth);
  REQUIRE_FALSE(zero.ok());
  CHECK(zero.error().find(path) == 0);
  CHECK_FALSE(render::write_exr(path, 4, 4, rgba, std::vector<float>(3)).ok());
  Status no_folder = render::write_exr((dir / "missing" / "a.exr").string(), 4, 4, rgba, depth);
  CHECK_FALSE(no_folder.ok());
  CHECK(std::filesystem::is_empty(dir));
}

TEST_CASE("write_exr writes a complete OpenEXR file with RGBA and Z", "[exr_writer]") {
  const std::filesystem::path dir = test::temp_dir("exr-writer");
  const std::string path = (dir / "frame.exr").string();
  const int w = 8, h = 4;
  std::vector<float> rgba(static_cast<size_t>(4 * w * h), 0.25f);
  std::vector<float> depth(static_cast<size_t>(w * h), 3.0f);
  depth[0] = std::numeric_limits<float>::infinity();  // background
  REQUIRE(render::write_exr(path, w, h, rgba, depth).ok());
  Result<std::string> bytes = read_file_bytes(path);
  REQUIRE(bytes.ok());
  // Magic number 20000630, little endian, then the channel list names R, G, B, A and Z.
  REQUIRE(bytes->size() > 100);
  CHECK(static_cast<unsigned char>((*bytes)[0]) == 0x76);
  CHECK(static_cast<unsigned char>((*bytes)[1]) == 0x2f);
  CHECK(static_cast<unsigned char>((*bytes)[2]) == 0x31);
  CHECK(static_cast<unsigned char>((*bytes)[3]) == 0x01);
  CHECK(bytes->find("channels") != std::string::npos);
  for (const char* name : {"A", "B", "G", "R", "Z"}) {
    CHECK(bytes->find(std::string(name) + '\0') != std::string::npos);
  }
  // Only the finished file is left: no temporary beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  CHECK(files == 1);
}
