// BVH reader (owned by the BVH work; see issue 2 for the cases it must handle).
#pragma once

#include <string>
#include <string_view>

#include "core/io/motion_file.h"

namespace styleerd {

class BvhReader {
 public:
  // Parses BVH text. `name` is used in error messages ("name:line: problem") and as the
  // clip's name stem.
  static Result<Clip> read_string(std::string_view text, const std::string& name,
                                  const ReadOptions& options = {});
  static Result<Clip> read_file(const std::string& path, const ReadOptions& options = {});
};

}  // namespace styleerd
