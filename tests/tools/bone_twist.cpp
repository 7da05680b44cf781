// bone_twist: how far a stylized file's bones turned about themselves against its input's
// (test::mean_bone_twist_deg), the measure of a limb wrung on a skinned rig.
//
//   bone_twist INPUT OUTPUT
#include <cstdio>

#include "core/io/motion_file.h"
#include "tests/core/motion/bone_twist.h"

int main(int argc, char** argv) {
  using namespace styleerd;
  if (argc != 3) {
    std::fprintf(stderr, "usage: bone_twist INPUT OUTPUT\n");
    return 2;
  }
  Result<Clip> input = read_motion(argv[1]), output = read_motion(argv[2]);
  if (!input || !output) {
    std::fprintf(stderr, "bone_twist: %s\n",
                 !input ? input.error().c_str() : output.error().c_str());
    return 1;
  }
  const double twist = test::mean_bone_twist_deg(*input, *output);
  if (twist < 0) {
    std::fprintf(stderr, "bone_twist: %s and %s are not on one skeleton with one frame count\n",
                 argv[1], argv[2]);
    return 1;
  }
  std::printf("%s: bones turned about themselves %.1f degrees on the mean (against %s)\n", argv[2],
              twist, argv[1]);
  return 0;
}
