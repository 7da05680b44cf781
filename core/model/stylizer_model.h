// StylizerModel: a loaded Style-ERD model, shared and read-only: the model file's metadata
// (vocabularies, skeleton, feature layout, statistics) and the fast path's weights, laid out
// once at load straight from the file's bytes. No LibTorch. Any number of Stylizer streams
// (stylizer.h) run on one StylizerModel, each with its own small state, from any thread: the
// editor loads the model once for its worker and its online stream.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/fast_generator.h"
#include "core/model/model_file.h"
#include "core/motion/foot_lock.h"
#include "core/motion/result.h"

namespace styleerd {

class StylizerModel {
 public:
  // Reads and checks a model file (model_file.h, model_weights.h). Errors name the file.
  static Result<std::shared_ptr<const StylizerModel>> load(const std::string& path);
  // From a parsed model file; `name` is used in messages.
  static Result<std::shared_ptr<const StylizerModel>> from_file(ModelFile file,
                                                                const std::string& name);

  const ModelFile& file() const { return file_; }
  const FastWeights& weights() const { return weights_; }
  const std::string& name() const { return name_; }

  const std::vector<std::string>& styles() const { return file_.styles; }
  const std::vector<std::string>& contents() const { return file_.contents; }
  int num_styles() const { return static_cast<int>(file_.styles.size()); }
  int neutral_style() const { return neutral_style_; }
  int find_style(std::string_view name) const;    // -1 if absent
  int find_content(std::string_view name) const;  // -1 if absent
  const Skeleton& skeleton() const { return file_.skeleton; }
  const FeatureLayout& layout() const { return file_.layout; }
  double fps() const { return file_.fps; }
  // The model skeleton's legs, for foot lock.
  const LegJoints& left_leg() const { return left_leg_; }
  const LegJoints& right_leg() const { return right_leg_; }

  // Index of style s among the residual branches (-1 for the neutral style) and back.
  int branch_of_style(int s) const {
    return s == neutral_style_ ? -1 : (s < neutral_style_ ? s : s - 1);
  }
  int style_of_branch(int b) const { return b < neutral_style_ ? b : b + 1; }
  int num_branches() const { return num_styles() - 1; }

 private:
  StylizerModel() = default;
  ModelFile file_;
  FastWeights weights_;
  std::string name_;
  int neutral_style_ = 0;
  LegJoints left_leg_, right_leg_;
};

}  // namespace styleerd
