// glTF 2.0 writer for .gltf (the buffer embedded as a data URI) and .glb (see issue 2).
//
// Contract:
// - One animation per clip, named after it, keys at t = k / fps from 0 (LINEAR): a rotation
//   channel for every joint, a translation channel for the root and for joints whose
//   translation differs from rest, a scale channel where the scale differs from rest. The
//   clip's frame rate is stored in the animation's extras ("fps") so GltfReader reads it
//   back at that rate.
// - A clip read from glTF (ClipSource::gltf_document with its joints unchanged) is written
//   into a copy of its source document: meshes, materials, textures, images, skins and every
//   other node are kept, the joint nodes get the clip's rest pose, the source's animations are
//   replaced. The root's folded parent transform is taken out again, and lengths are divided
//   by ClipSource::metres_per_unit so they match the meshes.
// - Any other clip gets one node per joint (metres), a scene and a skin over all joints with
//   inverse bind matrices of the rest pose.
// - Exported files pass the Khronos glTF Validator with zero errors (tests check it).
#pragma once

#include <span>
#include <string>

#include "core/motion/clip.h"
#include "core/motion/job_progress.h"
#include "core/motion/result.h"

namespace styleerd {

class GltfWriter {
 public:
  // One animation per clip; all clips share the first clip's skeleton (same names and
  // parents). Binary when path ends in .glb. Written atomically (core/io/atomic_file.h).
  // With `progress`, one unit per frame of every clip is reported as the animations are
  // sampled (a joint at a time); once it is cancelled the write stops with cancelled_error()
  // and no file is made (an existing one is untouched).
  static Status write_file(std::span<const Clip> clips, const std::string& path,
                           JobProgress* progress = nullptr);
  static Status write_file(const Clip& clip, const std::string& path,
                           JobProgress* progress = nullptr) {
    return write_file(std::span<const Clip>(&clip, 1), path, progress);
  }
};

}  // namespace styleerd
