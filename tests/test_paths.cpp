// The checkout's paths, from the build (tests/CMakeLists.txt gives only this file the defines).
#include "tests/test_paths.h"

namespace styleerd::test {

std::filesystem::path source_dir() { return STYLEERD_SOURCE_DIR; }

std::string test_data(const std::string& name) {
  return std::string(STYLEERD_TEST_DATA_DIR) + "/" + name;
}

std::filesystem::path shared_data() {
  if (const char* env = std::getenv("STYLEERD_SHARED_DATA"); env && *env) return env;
  return std::filesystem::path(STYLEERD_DEFAULT_SHARED_DIR) / "data";
}

}  // namespace styleerd::test
