#include "core/train/detect_labels.h"

#include <filesystem>
#include <memory>
#include <vector>

#include <catch2/catch.hpp>

#include "core/train/eval_data.h"
#include "tests/test_paths.h"

using namespace styleerd;

namespace {

// The committed judges (assets/models/judges.model, trained on bandai2 train/) and one test
// clip per (style, content).
struct JudgesAndClips {
  std::unique_ptr<Judges> judges;
  std::vector<LabeledClip> clips;
};

JudgesAndClips load_judges_and_clips() {
  JudgesAndClips out;
  auto judges =
      Judges::load((styleerd::test::source_dir() / "assets/models/judges.model").string());
  REQUIRE(judges);
  out.judges = std::move(judges).value();
  LoadOptions load;
  load.max_per_group = 1;
  auto clips = load_labeled_clips((test::shared_data() / "bandai2/test").string(), load);
  REQUIRE(clips);
  out.clips = std::move(clips).value();
  return out;
}

}  // namespace

TEST_CASE("detect_labels reads style and content of real test clips", "[detect_labels]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/test");
  const JudgesAndClips data = load_judges_and_clips();
  const Judges& judges = *data.judges;
  const std::vector<LabeledClip>& clips = data.clips;
  REQUIRE(clips.size() >= 60);
  int style_right = 0, content_right = 0;
  for (const LabeledClip& c : clips) {
    auto d = detect_labels(judges, c.features);
    REQUIRE(d);
    CHECK(d->windows >= 1);
    CHECK(d->style_share > 0.0);
    CHECK(d->style_share <= 1.0);
    style_right += d->style == c.style ? 1 : 0;
    content_right += d->content == c.content ? 1 : 0;
  }
  // The judges score 100% (style) and 92% (content) of real test windows (docs/RESULTS.md);
  // a majority over a clip's windows does at least about as well.
  const double n = static_cast<double>(clips.size());
  CHECK(style_right / n >= 0.95);
  CHECK(content_right / n >= 0.85);
}

TEST_CASE("detect_labels refuses clips the judges cannot read", "[detect_labels]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/test");
  const JudgesAndClips data = load_judges_and_clips();
  const Judges& judges = *data.judges;
  const std::vector<LabeledClip>& clips = data.clips;
  REQUIRE_FALSE(clips.empty());

  ClipFeatures short_clip = clips.front().features;
  short_clip.num_frames = Judges::kMinWindowFrames - 1;
  short_clip.frames.resize(static_cast<size_t>(short_clip.num_frames) *
                           short_clip.layout.frame_dim());
  auto too_short = detect_labels(judges, short_clip);
  REQUIRE_FALSE(too_short);
  CHECK(too_short.error().find("at least 10") != std::string::npos);

  // Exactly the minimum: one window of the whole clip.
  short_clip.num_frames = Judges::kMinWindowFrames;
  short_clip.frames.resize(static_cast<size_t>(short_clip.num_frames) *
                           short_clip.layout.frame_dim());
  auto minimum = detect_labels(judges, short_clip);
  REQUIRE(minimum);
  CHECK(minimum->windows == 1);

  ClipFeatures other = clips.front().features;
  other.layout.num_joints += 1;  // a layout the judges were not trained on
  CHECK_FALSE(detect_labels(judges, other));
}
