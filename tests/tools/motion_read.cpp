// motion_read: the motion judges' reading (hand-made features of joint positions, so the
// rig's rotation conventions do not enter) of motion files, each retargeted onto the model
// skeleton as `styleerd stylize` does. For measuring stylized files of other tools' rigs.
//
//   motion_read MODEL JUDGES [--style S] FILE...
//
// With --style S each line also gives the judges' mean probability of S over the windows.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/judge/motion_features.h"
#include "core/judge/motion_judges.h"
#include "core/model/stylizer.h"
#include "tests/tools/on_model.h"

int main(int argc, char** argv) {
  using namespace styleerd;
  if (argc < 4) {
    std::fprintf(stderr, "usage: motion_read MODEL JUDGES [--style S] FILE...\n");
    return 2;
  }
  Result<std::unique_ptr<Stylizer>> stylizer = Stylizer::load(argv[1]);
  Result<MotionJudges> judges = MotionJudges::load(argv[2]);
  if (!stylizer || !judges) {
    std::fprintf(stderr, "motion_read: %s\n",
                 !stylizer ? stylizer.error().c_str() : judges.error().c_str());
    return 1;
  }
  int first = 3, style = -1;
  if (argc > 4 && std::strcmp(argv[3], "--style") == 0) {
    style = judges->find_style(argv[4]);
    if (style < 0) {
      std::fprintf(stderr, "motion_read: the judges know no style '%s'\n", argv[4]);
      return 2;
    }
    first = 5;
  }
  int failed = 0;
  for (int i = first; i < argc; ++i) {
    Result<std::shared_ptr<const PreparedInput>> prepared =
        tools::prepare_on_model(**stylizer, argv[i]);
    Result<MotionReading> reading = prepared ? judges->read_clip(*(*prepared)->model_clip)
                                             : Result<MotionReading>{Error{prepared.error()}};
    if (!reading) {
      std::fprintf(stderr, "motion_read: %s: %s\n", argv[i], reading.error().c_str());
      ++failed;
      continue;
    }
    std::string probability;
    if (style >= 0) {
      // The judges' own windows, as read_clip takes them.
      Result<ClipFeatures> features = extract_features(*(*prepared)->model_clip);
      if (features) {
        const int length = motion_window_length(features->num_frames, judges->window_frames());
        const std::vector<int> starts = motion_window_starts(features->num_frames, length, 15);
        Result<std::vector<WindowReading>> windows =
            judges->read_windows(*features, starts, length);
        if (windows && !windows->empty()) {
          double sum = 0.0;
          for (const WindowReading& w : *windows) sum += w.style[static_cast<size_t>(style)];
          probability = ", P(" + std::string(argv[4]) + ") " +
                        std::to_string(sum / static_cast<double>(windows->size())).substr(0, 5);
        }
      }
    }
    std::printf("%s: style %s %.0f%%%s, content %s %.0f%%, %d windows%s%s\n", argv[i],
                reading->style.c_str(), 100 * reading->style_confidence,
                reading->style_uncertain ? " (uncertain)" : "", reading->content.c_str(),
                100 * reading->content_confidence, reading->windows,
                reading->out_of_distribution ? ", out of distribution" : "", probability.c_str());
  }
  return failed == 0 ? 0 : 1;
}
