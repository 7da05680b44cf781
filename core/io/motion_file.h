// Reading and writing motion files by extension: .bvh, .gltf, .glb (case-insensitive).
//
// Every failure is an Error whose message starts with the path ("path:line: problem" where a
// line applies). Writers write to a temporary file beside the target and rename it, so a
// failed write never leaves a partial file over an existing one.
#pragma once

#include <string>
#include <vector>

#include "core/motion/clip.h"
#include "core/motion/job_progress.h"
#include "core/motion/result.h"

namespace styleerd {

struct ReadOptions {
  // Frame rate to sample glTF animations at (BVH keeps its own rate). 0: the rate our writer
  // stores in the animation's extras ("fps"), else 30 fps.
  double sample_fps = 0.0;
  // glTF: which animation to read (index into the file's list); -1: the first.
  int animation_index = -1;
  // Metres per file unit; 0: the reader decides (BVH: from the skeleton's height).
  float metres_per_unit = 0.0f;
  // Where a reader appends what it forgave or left out in the file, one message each naming
  // the file ("walk.bvh:120: Frames: says 100 but the data holds 101 frames; read all 101",
  // "x.gltf: image 0 left out: ..."); nullptr drops them.
  std::vector<std::string>* warnings = nullptr;
};

// What a file holds, without the whole motion: used by `styleerd info`.
struct MotionFileInfo {
  std::vector<std::string> animation_names;  // glTF: every animation; BVH: one, the file stem
};

// Reads a clip from a .bvh, .gltf or .glb file.
Result<Clip> read_motion(const std::string& path, const ReadOptions& options = {});

// Lists the animations a file holds (glTF) or the single clip (BVH).
Result<MotionFileInfo> read_motion_info(const std::string& path);

// Writes a clip as .bvh, .gltf or .glb, chosen by the extension of path.
// With `progress`, one unit per frame is reported as the file is written; once it is cancelled
// the write stops with cancelled_error() and nothing is written (writes are atomic: an
// existing file stays as it was).
Status write_motion(const Clip& clip, const std::string& path, JobProgress* progress = nullptr);

// Lower-case extension with the dot (".bvh"), or "" when there is none.
std::string file_extension(const std::string& path);
// True for the extensions read_motion and write_motion know: .bvh, .gltf, .glb (any case).
bool is_motion_file(const std::string& path);

}  // namespace styleerd
