// Where tests find their files (defined in test_paths.cpp, the one test file built with the
// checkout's paths).
// - source_dir(): the checkout's root (assets/, tools/, app/).
// - test_data(): our own small fixtures in tests/data/.
// - shared_data(): ../shared/data beside the checkout, or $STYLEERD_SHARED_DATA. Tests that
//   need it call SKIP_WITHOUT_SHARED_DATA first, so the suite passes without it.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace styleerd::test {

std::filesystem::path source_dir();
std::string test_data(const std::string& name);
std::filesystem::path shared_data();

// A fresh empty folder under the system temp dir for one test's outputs, one per checkout and
// tag, so the suites of two checkouts (worktrees, a CI clone) running at once never share one.
inline std::filesystem::path temp_dir(const std::string& tag) {
  namespace fs = std::filesystem;
  const size_t checkout = std::hash<std::string>{}(source_dir().string()) % 1000000;
  fs::path dir =
      fs::temp_directory_path() / ("styleerd-test-" + std::to_string(checkout) + "-" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A file's whole contents as bytes ("" when it cannot be read).
inline std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The names of every entry in a folder, sorted (a temporary file of an interrupted write
// would show here).
inline std::vector<std::string> file_names(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const std::filesystem::directory_entry& e : std::filesystem::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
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
