// Helpers shared by the fuzz targets.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/io/atomic_file.h"
#include "core/motion/clip.h"

namespace styleerd::fuzz {

// Stops the run with a message: libFuzzer saves the input as a crash.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz property violated: %s\n", what.c_str());
  std::abort();
}

// A scratch folder for this process (the readers take paths).
inline std::string scratch(const std::string& name) {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string d =
        std::string(base && *base ? base : "/tmp") + "/styleerd-fuzz-" + std::to_string(::getpid());
    std::string command = "mkdir -p '" + d + "'";
    if (std::system(command.c_str()) != 0) fail("cannot create " + d);
    return d;
  }();
  return dir + "/" + name;
}

inline void write_scratch(const std::string& path, std::string_view bytes) {
  if (!write_file_atomically(path, bytes).ok()) fail("cannot write " + path);
}

// What a write -> read round trip keeps exactly.
inline void check_same_shape(const Clip& a, const Clip& b, const std::string& what) {
  if (a.num_joints() != b.num_joints() || a.num_frames() != b.num_frames() ||
      a.skeleton.parents != b.skeleton.parents) {
    fail(what + ": the clip read back has another shape (" + std::to_string(a.num_joints()) +
         " joints x " + std::to_string(a.num_frames()) + " frames before, " +
         std::to_string(b.num_joints()) + " x " + std::to_string(b.num_frames()) + " after)");
  }
}

}  // namespace styleerd::fuzz
