// Where tests find their files.
// - test_data(): our own small fixtures in tests/data/.
// - shared_data(): ../shared/data beside the checkout, or $STYLEERD_SHARED_DATA. Tests that
//   need it call SKIP_WITHOUT_SHARED_DATA first, so the suite passes without it.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace styleerd::test {

inline std::string test_data(const std::string& name) {
  return std::string(STYLEERD_TEST_DATA_DIR) + "/" + name;
}

inline std::filesystem::path shared_data() {
  if (const char* env = std::getenv("STYLEERD_SHARED_DATA"); env && *env) return env;
  return std::filesystem::path(STYLEERD_DEFAULT_SHARED_DIR) / "data";
}

// A fresh empty folder under the system temp dir for one test's outputs.
inline std::filesystem::path temp_dir(const std::string& tag) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("styleerd-test-" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace styleerd::test

// Skips the current test case (reported as a warning) when a shared data folder is absent.
#define SKIP_WITHOUT_SHARED_DATA(subfolder)                                               \
  do {                                                                                    \
    if (!std::filesystem::is_directory(::styleerd::test::shared_data() / (subfolder))) {  \
      WARN("skipped: shared data folder '"                                                \
           << (::styleerd::test::shared_data() / (subfolder)).string() << "' is absent"); \
      return;                                                                             \
    }                                                                                     \
  } while (0)
