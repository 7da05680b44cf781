#include "core/pipeline/mirror_take.h"

#include <filesystem>
#include <vector>

#include "core/model/features.h"
#include "core/model/model_file.h"
#include "core/motion/mirror.h"

namespace styleerd {

Result<MirroredClip> mirror_for_user(const Clip& clip, const std::string& model_path) {
  Result<MirrorMap> map = mirror_map(clip.skeleton, clip.skeleton.rest_rotations);
  if (map) return MirroredClip{mirror_clip(clip, *map), "mirrored from its rest pose"};
  if (Result<ModelFile> model = read_model_file(model_path)) {
    const Skeleton& model_skeleton = model->skeleton;
    const std::vector<glm::quat> canonical =
        canonical_pose(model->normalizer.mean, model_skeleton.num_joints());
    std::vector<glm::quat> reference(static_cast<size_t>(clip.num_joints()), glm::quat(1, 0, 0, 0));
    bool every_joint = true;
    for (int j = 0; j < model_skeleton.num_joints() && every_joint; ++j) {
      const int k = clip.skeleton.find(model_skeleton.names[j]);
      if (k >= 0) reference[k] = canonical[j];
      every_joint = k >= 0;
    }
    if (every_joint) {
      if (Result<MirrorMap> m = mirror_map(clip.skeleton, reference)) {
        return MirroredClip{mirror_clip(clip, *m), "mirrored from the model's standing pose"};
      }
    }
  }
  return Error{map.error()};
}

std::string mirrored_file_name(const std::string& path) {
  const std::filesystem::path p(path);
  return mirrored_label(p.stem().string()) + "_mirrored" + p.extension().string();
}

}  // namespace styleerd
