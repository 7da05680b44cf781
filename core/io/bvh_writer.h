// BVH writer (issue 2).
//
// Contract:
// - Lengths are written in the clip's source unit (ClipSource::metres_per_unit; metres when
//   it is not positive), numbers in fixed point with six decimals (1e-6 of the unit, 1e-6
//   degree), so read -> write -> read keeps world joint positions within 1e-3 of the unit.
// - Channel layout per joint: a clip read from BVH keeps each joint's rotation order and
//   position channels (a joint gains channels only where the clip now needs them: rotations on
//   a CHANNELS 0 joint, translations that leave the rest offset). Any other clip gets 6
//   channels on the root and 3 (ZXY) elsewhere, plus position channels on joints whose
//   local_translations move. Scales, which BVH cannot hold, are baked into the children's
//   translations so that world positions are kept.
// - Euler angles are unwrapped frame to frame (core/io/euler_angles.h): a spinning joint
//   winds past 180 degrees instead of jumping by 360.
// - Joint and End Site names are written as BvhReader reads them back: without blanks at
//   either end, line ends as '_', an empty name as "joint<index>"; a name ending in '{' gets
//   its block's '{' on the same line.
// - Joints are written depth first; End Site blocks come back from Skeleton::end_sites (and
//   their names from ClipSource::bvh_end_site_names); a leaf without one gets a zero End Site.
// - Frame Time has seven decimals when BvhReader snaps that back to the clip's rate, twelve
//   otherwise.
#pragma once

#include <string>

#include "core/motion/clip.h"
#include "core/motion/job_progress.h"
#include "core/motion/result.h"

namespace styleerd {

class BvhWriter {
 public:
  // BVH text for the clip. Errors ("clip 'name': problem") for clips that fail
  // Clip::validate() or hold non-finite translations.
  static Result<std::string> write_string(const Clip& clip);
  // Writes atomically (core/io/atomic_file.h): on any error an existing file is untouched.
  // Errors start with the path (or, for a problem of the clip, its source file). The clip is
  // checked first, then its text streamed into the temporary file 64 KiB at a time, so a long
  // clip's text is never held whole; the bytes are write_string's. With `progress`, one unit
  // per frame is reported as the frames are written; once it is cancelled the write stops with
  // cancelled_error() and no file is made (an existing one is untouched).
  static Status write_file(const Clip& clip, const std::string& path,
                           JobProgress* progress = nullptr);
};

}  // namespace styleerd
