// The perturbations every judge must be robust to (DESIGN.md "Measures of quality"): rotation
// noise and blur of a clip's local rotations. The evaluation applies them to real and
// transferred clips; the motion judges train on such copies. Torch-free.
#pragma once

#include <cstdint>

#include "core/motion/clip.h"

namespace styleerd {

// The clip with every local rotation (root included) turned by a random rotation: uniform
// axis, angle ~ N(0, sigma_degrees). Deterministic for a seed.
Clip add_rotation_noise(const Clip& clip, float sigma_degrees, uint32_t seed);

// A centred moving average over `frames` frames (odd, >= 1) of every local rotation (signs
// aligned to the centre frame, renormalized) and of the root translation; windows are cut at
// the clip's ends.
Clip blur_clip(const Clip& clip, int frames);

}  // namespace styleerd
