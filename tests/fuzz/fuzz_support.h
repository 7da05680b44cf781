// Helpers shared by the fuzz targets.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace styleerd::fuzz {

// Stops the run with a message: libFuzzer saves the input as a crash.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz property violated: %s\n", what.c_str());
  std::abort();
}

// A scratch folder for this process (the readers take paths), in $TMPDIR (scripts/fuzz sets
// it to /dev/shm, which halves the glTF target's time per input), removed at a normal exit.
class ScratchDir {
 public:
  ScratchDir() {
    const char* base = std::getenv("TMPDIR");
    dir_ = std::filesystem::path(base && *base ? base : "/tmp") /
           ("styleerd-fuzz-" + std::to_string(::getpid()));
    std::error_code error;
    std::filesystem::create_directories(dir_, error);
    if (error) fail("cannot create " + dir_.string() + ": " + error.message());
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

inline std::string scratch(const std::string& name) {
  static const ScratchDir dir;
  return dir.path(name);
}

// A plain write: the input need not survive a crash, and an atomic write's temporary file and
// rename would cost more than the reading does.
inline void write_scratch(const std::string& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) fail("cannot write " + path);
}

}  // namespace styleerd::fuzz
