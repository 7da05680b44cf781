// conv_read: the conv judges' reading (assets/models/judges.model: 1D convolutions over local
// rotations and root-relative positions, the other judge family of `styleerd eval`) of motion
// files, each retarget onto the model skeleton as `styleerd stylize` maps it. For measuring
// stylized files of other tools' rigs by both judge families (docs/RESULTS.md).
//
//   conv_read MODEL JUDGES STYLE FILE...
//
// Per file: the share of windows (the judges' window length, every 12 frames) read as STYLE,
// and the style most windows are read as.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

#include "core/model/stylizer.h"
#include "core/train/judges.h"
#include "tests/tools/on_model.h"

int main(int argc, char** argv) {
  using namespace styleerd;
  if (argc < 5) {
    std::fprintf(stderr, "usage: conv_read MODEL JUDGES STYLE FILE...\n");
    return 2;
  }
  Result<std::unique_ptr<Stylizer>> stylizer = Stylizer::load(argv[1]);
  Result<std::unique_ptr<Judges>> judges = Judges::load(argv[2]);
  if (!stylizer || !judges) {
    std::fprintf(stderr, "conv_read: %s\n",
                 !stylizer ? stylizer.error().c_str() : judges.error().c_str());
    return 1;
  }
  const int target = (*judges)->find_style(argv[3]);
  if (target < 0) {
    std::fprintf(stderr, "conv_read: the judges know no style '%s'\n", argv[3]);
    return 2;
  }
  int failed = 0;
  for (int i = 4; i < argc; ++i) {
    Result<std::shared_ptr<const PreparedInput>> prepared =
        tools::prepare_on_model(**stylizer, argv[i]);
    Result<ClipFeatures> features = prepared ? extract_features(*(*prepared)->model_clip)
                                             : Result<ClipFeatures>{Error{prepared.error()}};
    Result<std::vector<int>> read = Error{features ? "" : features.error()};
    if (features) {
      const int length = window_length(features->num_frames, (*judges)->window_frames());
      read = (*judges)->classify(JudgeKind::kStyle, *features,
                                 window_starts(features->num_frames, length, 12), length);
    }
    if (!read || read->empty()) {
      std::fprintf(stderr, "conv_read: %s: %s\n", argv[i],
                   read ? "no window" : read.error().c_str());
      ++failed;
      continue;
    }
    std::map<int, int> counts;
    for (int k : *read) ++counts[k];
    const auto most =
        std::max_element(counts.begin(), counts.end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; });
    std::printf("%s: %s in %.0f%% of %zu windows, most read as %s\n", argv[i], argv[3],
                100.0 * counts[target] / static_cast<double>(read->size()), read->size(),
                (*judges)->styles()[static_cast<size_t>(most->first)].c_str());
  }
  return failed == 0 ? 0 : 1;
}
