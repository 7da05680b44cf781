#include "core/model/stylizer_model.h"

#include <algorithm>

#include "core/model/model_weights.h"

namespace styleerd {

namespace {

// The stylizer's forward kinematics keeps joints in fixed arrays of this size.
constexpr int kMaxModelJoints = 64;

}  // namespace

Result<std::shared_ptr<const StylizerModel>> StylizerModel::load(const std::string& path) {
  Result<ModelFile> file = read_model_file(path);
  if (!file) return Error{file.error()};
  return from_file(std::move(file).value(), path);
}

Result<std::shared_ptr<const StylizerModel>> StylizerModel::from_file(ModelFile file,
                                                                      const std::string& name) {
  Result<FastWeights> weights = fast_weights_from(file, name);
  if (!weights) return Error{weights.error()};
  if (file.skeleton.num_joints() > kMaxModelJoints) {
    return Error{name + ": more than " + std::to_string(kMaxModelJoints) + " model joints"};
  }
  const FootJoints feet = find_foot_joints(file.skeleton);
  if (!feet.valid()) return Error{name + ": the model skeleton has no Foot/Toes joints"};
  std::shared_ptr<StylizerModel> model(new StylizerModel());
  auto leg = [&](int ankle, int toe) {
    LegJoints l;
    l.ankle = ankle;
    l.toe = toe;
    l.knee = file.skeleton.parents[ankle];
    l.hip = l.knee >= 0 ? file.skeleton.parents[l.knee] : -1;
    return l;
  };
  model->left_leg_ = leg(feet.left_heel, feet.left_toe);
  model->right_leg_ = leg(feet.right_heel, feet.right_toe);
  model->neutral_style_ = file.neutral_index();
  model->weights_ = std::move(weights).value();
  model->file_ = std::move(file);
  model->name_ = name;
  return std::shared_ptr<const StylizerModel>(std::move(model));
}

int StylizerModel::find_style(std::string_view name) const {
  return file_.style_index(std::string(name));
}

int StylizerModel::find_content(std::string_view name) const {
  return file_.content_index(std::string(name));
}

}  // namespace styleerd
