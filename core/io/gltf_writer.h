// glTF 2.0 writer for .gltf (embedded buffers) and .glb (owned by the glTF work; issue 2).
#pragma once

#include <span>
#include <string>

#include "core/motion/clip.h"
#include "core/motion/result.h"

namespace styleerd {

class GltfWriter {
 public:
  // One animation per clip; all clips share the first clip's skeleton. Binary when path
  // ends in .glb. Written atomically.
  static Status write_file(std::span<const Clip> clips, const std::string& path);
  static Status write_file(const Clip& clip, const std::string& path) {
    return write_file(std::span<const Clip>(&clip, 1), path);
  }
};

}  // namespace styleerd
