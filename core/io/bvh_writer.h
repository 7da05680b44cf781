// BVH writer (owned by the BVH work; see issue 2).
#pragma once

#include <string>

#include "core/motion/clip.h"
#include "core/motion/result.h"

namespace styleerd {

class BvhWriter {
 public:
  // BVH text for the clip, in the clip's source unit and channel orders (ZXY otherwise).
  static Result<std::string> write_string(const Clip& clip);
  // Writes atomically (core/io/atomic_file.h).
  static Status write_file(const Clip& clip, const std::string& path);
};

}  // namespace styleerd
