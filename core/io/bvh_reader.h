// BVH reader (issue 2 lists the cases it must handle).
//
// Contract:
// - Any rotation channel order per joint (ZXY, ZYX, YXZ, ...; a channel order names the
//   rotations left to right, R = R_first * R_second * R_third, degrees), 0 to 6 channels per
//   joint. Position channels replace the matching component of the joint's OFFSET; when a
//   non-root joint has position channels the clip gets Clip::local_translations.
// - `End Site` blocks, named or not, go to Skeleton::end_sites (their names to
//   ClipSource::bvh_end_site_names). Joint names are the rest of the line after ROOT/JOINT,
//   kept exactly (':', '.', spaces).
// - LF, CRLF, CR-only and mixed line endings; spaces or tabs. Every frame is one line.
// - Frame Time is snapped to the rate the writer meant (see snap_frame_rate).
// - Lengths: converted to metres with metres_per_unit, either ReadOptions::metres_per_unit or,
//   when that is 0, guess_metres_per_unit of the character's size in file units. The factor
//   used is stored in ClipSource::metres_per_unit so BvhWriter writes back in the same unit.
// - Every problem is an Error "name:line: problem"; nothing is allocated from a count the file
//   states before the data backing it has been read.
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

  // The unit rule. `size_in_file_units` is the character's height in file units: the largest
  // of the vertical extents (along Y, or along Z for Z-up files such as Reallusion's: the larger
  // of the two) of the joint and end-site positions in the rest pose and in the first frame. Both,
  // because some exporters (bandai2) store a rest pose with the spine lying along X, and a first
  // frame may be crouched. Returns the factor among metres (1), the CMU ASF unit (0.0254 / 0.45 m:
  // CMU and its cgspeed and Xia conversions), inches (0.0254), centimetres (0.01) and millimetres
  // (0.001) that makes the height nearest 1.7 m on a log scale, i.e. a height in file units
  // below 7.2 gives metres, 7.2 to 45 the CMU unit, 45 to 107 inches (a 1.7 m actor is 67), 107 to
  // 538 centimetres, above that millimetres. A height of 0 or not finite gives 1 (metres). `--unit`
  // overrides the guess.
  static float guess_metres_per_unit(float size_in_file_units);

  // The frame rate for a BVH `Frame Time` written as `text` (seconds). Rates that writers
  // round (24, 25, 30, 50, 60, 120, ..., and the NTSC 23.976, 29.97, 59.94) are snapped to when
  // 1 / frame_time is within the rounding of the written digits (at least 0.05%); integer
  // rates win over NTSC ones. Other rates are returned as 1 / frame_time.
  static double snap_frame_rate(double frame_time_seconds, std::string_view text);
};

}  // namespace styleerd
