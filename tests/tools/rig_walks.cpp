// rig_walks: a real walk on every rig convention of tests/core/motion/humanoid_rigs.h, for
// measuring the stylize pipeline on rigs the shared data does not have (docs/RESULTS.md, "Feet,
// frames and timing on other skeletons").
//
//   rig_walks WALK.bvh OUT_DIR [MODEL]
//
// WALK.bvh is a take on a humanoid skeleton (a bandai2 walk); it is retargeted onto the model
// skeleton (MODEL, default the installed default model) as the stylizer does, then onto each
// convention's made-up body (its names, hierarchy, axes and size), whose rest pose (standing)
// is matched to the pose the model's training data stands in (canonical_pose, as
// `styleerd stylize` retargets a foreign rig), and written as
// OUT_DIR/<convention>.bvh at the model's rate (30 fps). Nothing of the take is committed: the
// files are made where they are measured.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/io/motion_file.h"
#include "core/model/stylizer.h"
#include "core/motion/lower_case.h"
#include "core/motion/retarget.h"
#include "core/pipeline/stylize_pipeline.h"
#include "tests/core/motion/humanoid_rigs.h"

namespace {

std::string file_name(const std::string& convention) {
  std::string out = styleerd::lower_case(convention);
  std::replace(out.begin(), out.end(), ' ', '_');
  return out + ".bvh";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace styleerd;
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: rig_walks WALK.bvh OUT_DIR [MODEL]\n");
    return 2;
  }
  Result<Clip> input = read_motion(argv[1]);
  const std::string model_path = argc == 4 ? argv[3] : default_model_path();
  Result<std::unique_ptr<Stylizer>> stylizer = Stylizer::load(model_path);
  Status prepared = !input      ? Status{Error{input.error()}}
                    : !stylizer ? Status{Error{stylizer.error()}}
                                : (*stylizer)->prepare(*input, (*stylizer)->neutral_style(), 0);
  if (!prepared) {
    std::fprintf(stderr, "rig_walks: %s\n", prepared.error().c_str());
    return 1;
  }
  const Clip* take = &(*stylizer)->prepared_model_clip();
  Skeleton posed = take->skeleton;
  if (std::vector<glm::quat> pose = canonical_pose(model_path);
      static_cast<int>(pose.size()) == posed.num_joints()) {
    posed.rest_rotations = std::move(pose);
  }
  std::error_code ec;
  std::filesystem::create_directories(argv[2], ec);
  int failed = 0;
  for (const test::Convention& c : test::conventions()) {
    const test::Rig rig = test::build_rig(c.spec);
    // The rig's own walk gives the undriven joints their motion and the rig's floor.
    const Clip own = test::walk_clip(rig, take->num_frames(), take->fps);
    Result<JointMap> map = match_joints(rig.skeleton, take->skeleton);
    Result<Retargeter> rt =
        map ? Retargeter::create(rig.skeleton, posed, *map, &own) : Error{map.error()};
    Result<Clip> walk = rt ? rt->to_source(*take, own) : Error{rt.error()};
    const std::string path = (std::filesystem::path(argv[2]) / file_name(c.name)).string();
    Status written = walk ? write_motion(*walk, path) : Status{Error{walk.error()}};
    if (!written) {
      std::fprintf(stderr, "rig_walks: %s: %s\n", c.name, written.error().c_str());
      ++failed;
      continue;
    }
    std::printf("%s: %s (%d joints, %d frames at %g fps)\n", c.name, path.c_str(),
                rig.skeleton.num_joints(), walk->num_frames(), walk->fps);
  }
  return failed == 0 ? 0 : 1;
}
