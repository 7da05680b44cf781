// glTF 2.0 reader for .gltf and .glb (owned by the glTF work; see issue 2).
#pragma once

#include <string>
#include <vector>

#include "core/io/motion_file.h"

namespace styleerd {

class GltfReader {
 public:
  static Result<Clip> read_file(const std::string& path, const ReadOptions& options = {});
  static Result<std::vector<std::string>> animation_names(const std::string& path);
};

}  // namespace styleerd
