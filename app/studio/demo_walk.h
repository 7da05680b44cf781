// The built-in demo: a neutral walk made by a parametric gait (no captured data), so the
// editor shows stylization on its first start.
//
// The skeleton has the model's 21 joint names and order (Hips root, Spine, Chest, Neck, Head,
// Shoulder/UpperArm/LowerArm/Hand _L/_R, UpperLeg/LowerLeg/Foot/Toes _L/_R) in a T-pose rest,
// Y up, facing +Z, left at +X, with proportions of a 1.7 m adult; the Stylizer retargets it
// like any humanoid skeleton. The walk goes along +Z at a constant speed, the body height set
// each frame so the lowest foot point touches y = 0.
#pragma once

#include "core/motion/clip.h"

namespace styleerd::studio {

struct DemoWalkOptions {
  double fps = 30.0;
  double duration_seconds = 6.0;
  double cycle_seconds = 1.1;  // one stride: a step of each foot
  double speed_m_s = 1.25;
};

Skeleton demo_skeleton();
Clip make_demo_walk(const DemoWalkOptions& options = {});

}  // namespace styleerd::studio
