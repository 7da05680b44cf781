// A user's clip mirrored left for right (core/motion/mirror.h), as `styleerd convert --mirror`
// and the editor's Edit > Mirror take make it: from the clip's rest pose (a rig's T-pose), else,
// for a skeleton with the model's joints (bandai2's, which lies on its side at rest), from the
// pose the model's training data stands in.
#pragma once

#include <string>

#include "core/motion/clip.h"
#include "core/motion/result.h"

namespace styleerd {

struct MirroredClip {
  Clip clip;
  std::string how;  // "mirrored from its rest pose" or "... from the model's standing pose"
};

// The error is the rest pose's (why the rig cannot be mirrored), without the file's name.
Result<MirroredClip> mirror_for_user(const Clip& clip, const std::string& model_path);

// The mirrored clip's file name for `path` (or a take's name): the stem with its "left" and
// "right" swapped and "_mirrored" added, the extension kept ("" for none):
// ".../dataset-2_raise-up-left-hand_normal_008.bvh" ->
// "dataset-2_raise-up-right-hand_normal_008_mirrored.bvh".
std::string mirrored_file_name(const std::string& path);

}  // namespace styleerd
