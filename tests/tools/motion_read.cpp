// motion_read: the motion judges' reading (hand-made features of joint positions, so the
// rig's rotation conventions do not enter) of motion files, each retargeted onto the model
// skeleton as `styleerd stylize` does. For measuring stylized files of other tools' rigs.
//
//   motion_read MODEL JUDGES FILE...
#include <cstdio>
#include <string>

#include "core/io/motion_file.h"
#include "core/judge/motion_judges.h"
#include "core/model/stylizer.h"
#include "core/pipeline/stylize_pipeline.h"

int main(int argc, char** argv) {
  using namespace styleerd;
  if (argc < 4) {
    std::fprintf(stderr, "usage: motion_read MODEL JUDGES FILE...\n");
    return 2;
  }
  Result<std::unique_ptr<Stylizer>> stylizer = Stylizer::load(argv[1]);
  Result<MotionJudges> judges = MotionJudges::load(argv[2]);
  if (!stylizer || !judges) {
    std::fprintf(stderr, "motion_read: %s\n",
                 !stylizer ? stylizer.error().c_str() : judges.error().c_str());
    return 1;
  }
  int failed = 0;
  for (int i = 3; i < argc; ++i) {
    Result<Clip> clip = read_motion(argv[i]);
    StylizePipeline pipeline(**stylizer);
    LabelRequest labels;
    labels.style = (*stylizer)->neutral_style();
    labels.content = 0;
    Status prepared = clip ? pipeline.prepare(*clip, labels) : Status{Error{clip.error()}};
    Result<MotionReading> reading = prepared
                                        ? judges->read_clip(*pipeline.prepared_input()->model_clip)
                                        : Result<MotionReading>{Error{prepared.error()}};
    if (!reading) {
      std::fprintf(stderr, "motion_read: %s: %s\n", argv[i], reading.error().c_str());
      ++failed;
      continue;
    }
    std::printf("%s: style %s %.0f%%%s, content %s %.0f%%, %d windows%s\n", argv[i],
                reading->style.c_str(), 100 * reading->style_confidence,
                reading->style_uncertain ? " (uncertain)" : "", reading->content.c_str(),
                100 * reading->content_confidence, reading->windows,
                reading->out_of_distribution ? ", out of distribution" : "");
  }
  return failed == 0 ? 0 : 1;
}
