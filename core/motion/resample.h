// Resampling a clip to another frame rate: linear interpolation of translations and scales,
// slerp of rotations (shortest path). The resampled clip covers the same duration; its last
// frame is at or before the source's last frame time.
#pragma once

#include "core/motion/clip.h"

namespace styleerd {

// fps_out must be positive. A clip with fewer than two frames is returned unchanged apart
// from its rate.
Clip resample(const Clip& clip, double fps_out);

// The same with exactly num_frames frames (>= 0) at fps_out: frame k samples time k / fps_out,
// and times past the source's last frame hold it. The stylize pipeline uses it to give back
// every frame of an input whose duration is not a whole number of model frames.
Clip resample(const Clip& clip, double fps_out, int num_frames);

}  // namespace styleerd
