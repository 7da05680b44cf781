// feature_distance: how far a clip, as the model sees it, is from the training data.
//
//   feature_distance MODEL CLIP [--model-rest] [--no-hinges]
//
// Retargets CLIP onto the model skeleton as `styleerd stylize` does, extracts the model's
// frame vectors and prints, per feature group and per joint, the mean |z| against the model
// file's normalization statistics (the training data's mean and standard deviation), with the
// worst dimensions. A bandai2 take sits near 0.6; a clip far off the data shows which joints'
// conventions differ (docs/RESULTS.md, "The input's timing").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/model/model_file.h"
#include "core/model/stylizer.h"
#include "core/model/stylizer_model.h"
#include "tests/tools/on_model.h"

int main(int argc, char** argv) {
  using namespace styleerd;
  if (argc < 3) {
    std::fprintf(stderr, "usage: feature_distance MODEL CLIP [--model-rest] [--no-hinges]\n");
    return 2;
  }
  bool model_rest = false, hinges = true;
  for (int i = 3; i < argc; ++i) {
    model_rest |= std::strcmp(argv[i], "--model-rest") == 0;
    hinges &= std::strcmp(argv[i], "--no-hinges") != 0;
  }
  Result<std::unique_ptr<Stylizer>> stylizer = Stylizer::load(argv[1]);
  if (!stylizer) {
    std::fprintf(stderr, "feature_distance: %s\n", stylizer.error().c_str());
    return 1;
  }
  StylizeOptions options = (*stylizer)->options();
  options.hinges = hinges;
  options.canonical_rest = !model_rest;
  (*stylizer)->set_options(options);
  Result<std::shared_ptr<const PreparedInput>> prepared =
      tools::prepare_on_model(**stylizer, argv[2]);
  if (!prepared) {
    std::fprintf(stderr, "feature_distance: %s\n", prepared.error().c_str());
    return 1;
  }
  const ModelFile* file = &(*stylizer)->model().file();
  const PreparedInput& p = **prepared;
  const FeatureLayout& l = p.layout;
  const int dim = l.frame_dim(), frames = p.num_model_frames();
  std::vector<double> z(static_cast<size_t>(dim), 0.0);
  for (int k = 0; k < frames; ++k) {
    std::span<const float> row = p.frame(k);
    for (int d = 0; d < dim; ++d) {
      z[d] += std::abs((row[d] - file->normalizer.mean[d]) / file->normalizer.std[d]);
    }
  }
  for (double& v : z) v /= frames;
  // The clip's mean rotation features beside the training data's, per joint.
  std::vector<double> mean(static_cast<size_t>(dim), 0.0);
  for (int k = 0; k < frames; ++k) {
    for (int d = 0; d < dim; ++d) mean[d] += p.frame(k)[d] / frames;
  }
  for (int j = 0; j < l.num_joints; ++j) {
    const int o = l.rotation_offset() + 4 * j;
    std::printf(
        "  mean rotation %-12s clip (%6.3f %6.3f %6.3f %6.3f) data (%6.3f %6.3f %6.3f %6.3f)\n",
        (*stylizer)->model_skeleton().names[j].c_str(), mean[o], mean[o + 1], mean[o + 2],
        mean[o + 3], file->normalizer.mean[o], file->normalizer.mean[o + 1],
        file->normalizer.mean[o + 2], file->normalizer.mean[o + 3]);
  }
  const Skeleton& sk = (*stylizer)->model_skeleton();
  auto group = [&](const char* name, int offset, int per) {
    double total = 0;
    for (int d = offset; d < offset + per * l.num_joints; ++d) total += z[d];
    std::printf("%s: mean |z| %.2f\n", name, total / (per * l.num_joints));
    for (int j = 0; j < l.num_joints; ++j) {
      double jt = 0, worst = 0;
      int wd = 0;
      for (int c = 0; c < per; ++c) {
        jt += z[offset + per * j + c];
        if (z[offset + per * j + c] > worst) worst = z[offset + per * j + c], wd = c;
      }
      std::printf("  %-16s %6.2f  (worst component %d: %.2f)\n", sk.names[j].c_str(), jt / per, wd,
                  worst);
    }
  };
  group("rotations", l.rotation_offset(), 4);
  group("positions", l.position_offset(), 3);
  group("velocities", l.velocity_offset(), 3);
  return 0;
}
