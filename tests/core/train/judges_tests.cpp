#include "core/train/judges.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

using namespace styleerd;

namespace {

// A toy clip on the fixture skeleton: the style is a posture (spine bent back or forward),
// the content a rhythm (legs stepping or the right arm waving), with a random phase.
LabeledClip toy_clip(bool bent_back, bool waving, float phase, int frames = 48) {
  Clip clip;
  clip.name = "toy";
  clip.skeleton = test::model_skeleton_fixture();
  clip.fps = 30;
  clip.resize(frames);
  const Skeleton& s = clip.skeleton;
  for (int f = 0; f < frames; ++f) {
    const float t = f / 30.0f + phase;
    clip.root_translations[f] = {0, 0.93f, waving ? 0.0f : 1.0f * f / 30.0f};
    std::span<glm::quat> q = clip.rotations(f);
    q[s.find("Spine")] = glm::angleAxis(bent_back ? -0.3f : 0.4f, glm::vec3(1, 0, 0));
    if (waving) {
      q[s.find("UpperArm_R")] =
          glm::angleAxis(1.2f + 0.6f * std::sin(t * 8.0f), glm::vec3(0, 0, 1));
    } else {
      const float swing = 0.5f * std::sin(t * 6.0f);
      q[s.find("UpperLeg_L")] = glm::angleAxis(swing, glm::vec3(1, 0, 0));
      q[s.find("UpperLeg_R")] = glm::angleAxis(-swing, glm::vec3(1, 0, 0));
    }
  }
  LabeledClip out;
  out.path = "toy";
  out.style = bent_back ? "proud" : "sad";
  out.content = waving ? "wave" : "walk";
  out.model_clip = clip;
  auto features = extract_features(clip);
  REQUIRE(features);
  out.features = std::move(*features);
  return out;
}

std::vector<LabeledClip> toy_set(int per_class, float phase_offset) {
  std::vector<LabeledClip> clips;
  for (int k = 0; k < per_class; ++k) {
    for (bool back : {false, true}) {
      for (bool wave : {false, true})
        clips.push_back(toy_clip(back, wave, phase_offset + 0.37f * k));
    }
  }
  return clips;
}

JudgeOptions quick_options() {
  JudgeOptions options;
  options.epochs = 12;
  options.batch_size = 16;
  options.stride_frames = 6;
  options.max_train_seconds = 0;
  return options;
}

}  // namespace

TEST_CASE("Window starts cover a clip", "[judges]") {
  CHECK(window_starts(9, 24, 12).empty());  // below the 10-frame minimum
  CHECK(window_starts(15, 24, 12) == std::vector<int>{0});
  CHECK(window_length(15, 24) == 15);
  CHECK(window_starts(48, 24, 12) == std::vector<int>{0, 12, 24});
  CHECK(window_starts(50, 24, 12) == std::vector<int>{0, 12, 24});
}

TEST_CASE("Judges reject bad training input and bad files", "[judges]") {
  CHECK_FALSE(Judges::train({}, quick_options(), {}));
  auto one_style = toy_set(1, 0.0f);
  for (auto& c : one_style) c.style = "proud";
  auto trained = Judges::train(one_style, quick_options(), {});
  REQUIRE_FALSE(trained);
  CHECK(trained.error().find("2 styles") != std::string::npos);

  auto dir = test::temp_dir("judges-bad");
  auto missing = Judges::load((dir / "missing.model").string());
  REQUIRE_FALSE(missing);
  CHECK(missing.error().find("missing.model") != std::string::npos);
  const std::string garbage = (dir / "garbage.model").string();
  std::ofstream(garbage) << "not a torch archive";
  auto bad = Judges::load(garbage);
  REQUIRE_FALSE(bad);
  CHECK(bad.error().find(garbage) == 0);
}

TEST_CASE("Judges separate a tiny toy set and survive save and load", "[judges]") {
  auto train = toy_set(3, 0.0f);
  std::vector<std::string> lines;
  auto judges =
      Judges::train(train, quick_options(), [&](const std::string& l) { lines.push_back(l); });
  REQUIRE(judges);
  CHECK(lines.size() == 12);
  CHECK((*judges)->styles() == std::vector<std::string>{"proud", "sad"});
  CHECK((*judges)->contents() == std::vector<std::string>{"walk", "wave"});

  // Fresh clips (other phases): every window, full and first 10 frames, classified right.
  auto test_clips = toy_set(2, 5.0f);
  for (const LabeledClip& c : test_clips) {
    const std::vector<int> starts = window_starts(c.features.num_frames, 24, 12);
    auto styles = (*judges)->classify(JudgeKind::kStyle, c.features, starts, 24);
    auto contents = (*judges)->classify(JudgeKind::kContent, c.features, starts, 24);
    auto first = (*judges)->classify(JudgeKind::kStyle, c.features, {0}, 10);
    REQUIRE(styles);
    REQUIRE(contents);
    REQUIRE(first);
    INFO(c.style << " " << c.content);
    for (int p : *styles) CHECK(p == (*judges)->find_style(c.style));
    for (int p : *contents) CHECK(p == (*judges)->find_content(c.content));
    CHECK(first->front() == (*judges)->find_style(c.style));
  }

  // Out-of-range windows and short windows are errors, not crashes.
  const ClipFeatures& f = test_clips.front().features;
  CHECK_FALSE((*judges)->classify(JudgeKind::kStyle, f, {40}, 24));
  CHECK_FALSE((*judges)->classify(JudgeKind::kStyle, f, {0}, 9));
  CHECK_FALSE((*judges)->classify(JudgeKind::kStyle, f, {}, 24));

  auto rows = (*judges)->fmd_features(f, {0, 12, 24}, 24);
  REQUIRE(rows);
  CHECK(rows->num_rows() == 3);

  // Save and load give the same answers (features within 1e-6).
  auto dir = test::temp_dir("judges-roundtrip");
  const std::string path = (dir / "judges.model").string();
  REQUIRE((*judges)->save(path));
  auto loaded = Judges::load(path);
  REQUIRE(loaded);
  CHECK((*loaded)->styles() == (*judges)->styles());
  CHECK((*loaded)->training_summary() == (*judges)->training_summary());
  auto rows2 = (*loaded)->fmd_features(f, {0, 12, 24}, 24);
  REQUIRE(rows2);
  REQUIRE(rows2->rows.size() == rows->rows.size());
  for (size_t i = 0; i < rows->rows.size(); ++i)
    CHECK(rows2->rows[i] == Approx(rows->rows[i]).margin(1e-6));
  CHECK(*(*loaded)->classify(JudgeKind::kContent, f, {0, 24}, 24) ==
        *(*judges)->classify(JudgeKind::kContent, f, {0, 24}, 24));
}
