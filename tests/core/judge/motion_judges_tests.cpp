#include "core/judge/motion_judges.h"

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <catch2/catch.hpp>
#include <glm/gtc/constants.hpp>

#include "core/judge/perturbation.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

using namespace styleerd;

namespace {

// A synthetic take on the fixture skeleton. Contents: "walk" (the fixture's walk) or "wave"
// (standing, left arm waving at 2 Hz). Styles: "calm" (small swings, upright) or "lively"
// (large swings, leaning forward). The seed varies speed, phase and amplitude a little.
Clip synthetic_take(const std::string& style, const std::string& content, uint32_t seed,
                    int frames = 90) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> jitter(0.9f, 1.1f), phase(0.0f, 6.28f);
  const bool lively = style == "lively";
  const float amplitude = (lively ? 0.7f : 0.3f) * jitter(rng);
  const float lean = lively ? 0.25f : 0.0f;
  const float rate = 6.0f * jitter(rng), start = phase(rng);
  Clip clip = test::walking_fixture(frames, 0.0f);
  clip.name = content + "_" + style + "_" + std::to_string(seed);
  const Skeleton& s = clip.skeleton;
  const int spine = s.find("Spine"), arm_l = s.find("UpperArm_L"), arm_r = s.find("UpperArm_R");
  const int leg_l = s.find("UpperLeg_L"), leg_r = s.find("UpperLeg_R");
  const int knee_l = s.find("LowerLeg_L"), knee_r = s.find("LowerLeg_R");
  const float speed = (lively ? 1.6f : 1.0f) * jitter(rng);
  for (int f = 0; f < frames; ++f) {
    const float t = f / 30.0f;
    std::span<glm::quat> q = clip.rotations(f);
    for (glm::quat& r : q) r = glm::quat(1, 0, 0, 0);
    q[spine] = glm::angleAxis(lean, glm::vec3(1, 0, 0));
    // Arms hang down (rest: straight out sideways).
    const glm::quat down_l = glm::angleAxis(-1.4f, glm::vec3(0, 0, 1));
    const glm::quat down_r = glm::angleAxis(1.4f, glm::vec3(0, 0, 1));
    if (content == "walk") {
      clip.root_translations[f] = {0.0f, 0.93f, speed * t};
      const float swing = amplitude * std::sin(rate * t + start);
      q[leg_l] = glm::angleAxis(swing, glm::vec3(1, 0, 0));
      q[leg_r] = glm::angleAxis(-swing, glm::vec3(1, 0, 0));
      q[knee_l] = glm::angleAxis(0.3f + 0.3f * std::cos(rate * t + start), glm::vec3(1, 0, 0));
      q[knee_r] = glm::angleAxis(0.3f - 0.3f * std::cos(rate * t + start), glm::vec3(1, 0, 0));
      q[arm_l] = glm::angleAxis(-swing, glm::vec3(1, 0, 0)) * down_l;
      q[arm_r] = glm::angleAxis(swing, glm::vec3(1, 0, 0)) * down_r;
    } else {
      clip.root_translations[f] = {0.0f, 0.93f, 0.0f};
      const float wave = amplitude * std::sin(glm::two_pi<float>() * 2.0f * t + start);
      q[arm_l] = glm::angleAxis(1.2f + wave, glm::vec3(0, 0, 1));
      q[arm_r] = down_r;
    }
  }
  return clip;
}

struct TakeSet {
  std::vector<Clip> clips;
  std::vector<JudgeTake> takes;
};

TakeSet make_takes(uint32_t first_seed, int per_group) {
  TakeSet set;
  for (const char* style : {"calm", "lively"})
    for (const char* content : {"walk", "wave"})
      for (int i = 0; i < per_group; ++i)
        set.clips.push_back(synthetic_take(style, content, first_seed + set.clips.size()));
  for (const Clip& c : set.clips) {
    const size_t at = c.name.find('_');
    set.takes.push_back(
        {&c, c.name.substr(at + 1, c.name.rfind('_') - at - 1), c.name.substr(0, at)});
  }
  return set;
}

MotionJudgeOptions small_options() {
  MotionJudgeOptions o;
  o.logistic.iterations = 200;
  return o;
}

// Trained once for the tests that read them.
const MotionJudges& trained() {
  static const MotionJudges judges = [] {
    const TakeSet train = make_takes(100, 6), held = make_takes(500, 2);
    Result<MotionJudges> j = MotionJudges::train(train.takes, held.takes, small_options());
    REQUIRE(j);
    return std::move(j).value();
  }();
  return judges;
}

}  // namespace

TEST_CASE("Motion judges refuse what they cannot train on", "[motion_judges]") {
  const TakeSet set = make_takes(1, 1);
  const MotionJudgeOptions o = small_options();
  CHECK_THAT(MotionJudges::train({}, set.takes, o).error(), Catch::Contains("no training takes"));
  CHECK_THAT(MotionJudges::train(set.takes, {}, o).error(), Catch::Contains("no held-out takes"));
  std::vector<JudgeTake> unknown = set.takes;
  unknown[0].style = "proud";
  CHECK_THAT(MotionJudges::train(set.takes, unknown, o).error(),
             Catch::Contains("label 'proud' / 'walk' is not among the training takes"));
  std::vector<JudgeTake> one_style = set.takes;
  for (JudgeTake& t : one_style) t.style = "calm";
  CHECK_THAT(MotionJudges::train(one_style, set.takes, o).error(),
             Catch::Contains("need 2 or more styles"));
  Clip other = set.clips[0];
  other.skeleton.names[5] = "Clavicle_L";
  std::vector<JudgeTake> mixed = set.takes;
  mixed[1].model_clip = &other;
  CHECK_THAT(MotionJudges::train(mixed, set.takes, o).error(),
             Catch::Contains("not on the same skeleton"));
  MotionJudgeOptions bad = o;
  bad.window_frames = 5;
  CHECK_THAT(MotionJudges::train(set.takes, set.takes, bad).error(),
             Catch::Contains("bad window options"));
}

TEST_CASE("Motion judges trained on synthetic takes read fresh ones, also perturbed",
          "[motion_judges]") {
  const MotionJudges& j = trained();
  CHECK(j.styles() == std::vector<std::string>{"calm", "lively"});
  CHECK(j.contents() == std::vector<std::string>{"walk", "wave"});
  CHECK(j.window_frames() == 60);
  CHECK(j.ood_threshold() > 0.0);
  CHECK_THAT(j.training_summary(), Catch::Contains("temperature"));
  int right = 0, total = 0;
  for (const char* style : {"calm", "lively"}) {
    for (const char* content : {"walk", "wave"}) {
      for (uint32_t seed = 900; seed < 903; ++seed) {
        const Clip clip = synthetic_take(style, content, seed);
        for (const Clip& c : {clip, blur_clip(add_rotation_noise(clip, 2.0f, seed), 5)}) {
          Result<MotionReading> r = j.read_clip(c);
          REQUIRE(r);
          INFO(c.name << ": " << r->style << " " << r->style_confidence << ", " << r->content << " "
                      << r->content_confidence << ", ood " << r->ood_score);
          CHECK(r->windows == 3);  // 90 frames: starts 0, 15, 30
          CHECK_FALSE(r->out_of_distribution);
          right += r->style == style && r->content == content ? 1 : 0;
          ++total;
          CHECK(r->style_confidence > 0.5);
          CHECK(r->style_confidence <= 1.0);
        }
      }
    }
  }
  CHECK(right == total);
}

TEST_CASE("Motion judges: the content judge ignores held posture", "[motion_judges]") {
  const LogisticModel& content = trained().classifier(MotionLabel::kContent).model;
  const LogisticModel& style = trained().classifier(MotionLabel::kStyle).model;
  int held = 0, style_uses_held = 0;
  for (int d = 0; d < motion_feature_dim(); ++d) {
    if (!is_held_posture_feature(d)) continue;
    ++held;
    for (int k = 0; k < content.num_classes; ++k)
      CHECK(content.weights[k * content.dim + d] == 0.0f);
    style_uses_held += style.weights[d] != 0.0f ? 1 : 0;
  }
  CHECK(held > 20);
  CHECK(style_uses_held == held);  // the style judge reads them
}

TEST_CASE("Motion judges call a turn that does not turn, or a walk that does, uncertain",
          "[motion_judges]") {
  const MotionJudges& j = trained();
  // The synthetic walks go straight: a walk turning 1 rad in 2 s is not one of them.
  Clip turning = synthetic_take("calm", "walk", 40);
  for (int f = 0; f < turning.num_frames(); ++f) {
    const glm::quat yaw = glm::angleAxis(0.5f * f / 30.0f, glm::vec3(0, 1, 0));
    turning.rotations(f)[0] = yaw * turning.rotations(f)[0];
  }
  Result<MotionReading> r = j.read_clip(turning);
  REQUIRE(r);
  CHECK(r->turn_degrees == Approx(57.3).epsilon(0.05));
  // Walk or wave, no synthetic take of either turned.
  CHECK(r->content_uncertain);
  CHECK_THAT(r->uncertain_reason,
             Catch::Contains("the clip turns 57 degrees, " + r->content + " takes 0 to 0"));
  Result<MotionReading> straight = j.read_clip(synthetic_take("calm", "walk", 41));
  REQUIRE(straight);
  CHECK(straight->turn_degrees < 1.0);
  CHECK_FALSE(straight->content_uncertain);
}

TEST_CASE("Motion judges are deterministic for a seed", "[motion_judges]") {
  const TakeSet train = make_takes(100, 6), held = make_takes(500, 2);
  Result<MotionJudges> again = MotionJudges::train(train.takes, held.takes, small_options());
  REQUIRE(again);
  // Everything but the summary line, which states how many seconds training took.
  auto without_summary = [](const std::string& text) {
    std::string out;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("summary ", 0) != 0) out += line + "\n";
    }
    return out;
  };
  CHECK(without_summary(again->serialize()) == without_summary(trained().serialize()));
  CHECK(without_summary(again->serialize()).size() > 1000);
}

TEST_CASE("Motion judges call a clip unlike their training data uncertain", "[motion_judges]") {
  const MotionJudges& j = trained();
  // Every joint tumbling: nothing like a walk or a wave.
  Clip odd = synthetic_take("calm", "walk", 7);
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int f = 0; f < odd.num_frames(); ++f) {
    for (glm::quat& q : odd.rotations(f)) {
      q = glm::normalize(glm::quat(1.0f + n(rng), n(rng), n(rng), n(rng)));
    }
  }
  Result<MotionReading> r = j.read_clip(odd);
  REQUIRE(r);
  CHECK(r->out_of_distribution);
  CHECK(r->ood_score > j.ood_threshold());
  CHECK(r->style_uncertain);
  CHECK(r->content_uncertain);
  CHECK_THAT(r->uncertain_reason, Catch::Contains("unlike the training data (distance "));
  // A guess is still given.
  CHECK_FALSE(r->style.empty());
  // A familiar clip is neither.
  Result<MotionReading> usual = j.read_clip(synthetic_take("calm", "wave", 77));
  REQUIRE(usual);
  CHECK_FALSE(usual->out_of_distribution);
  CHECK_FALSE(usual->style_uncertain);
  CHECK(usual->uncertain_reason.empty());
}

TEST_CASE("Motion judges read short clips and refuse what they cannot read", "[motion_judges]") {
  const MotionJudges& j = trained();
  Result<MotionReading> short_clip = j.read_clip(synthetic_take("lively", "walk", 8, 40));
  REQUIRE(short_clip);
  CHECK(short_clip->windows == 1);
  CHECK(short_clip->style == "lively");
  Result<MotionReading> too_short = j.read_clip(synthetic_take("lively", "walk", 8, 9));
  REQUIRE_FALSE(too_short);
  CHECK_THAT(too_short.error(), Catch::Contains("9 frames; the motion judges need at least 10"));
  Clip renamed = synthetic_take("lively", "walk", 8);
  renamed.skeleton.names[0] = "pelvis";
  Result<MotionReading> foreign = j.read_clip(renamed);
  REQUIRE_FALSE(foreign);
  CHECK_THAT(foreign.error(), Catch::Contains("not on the motion judges' skeleton"));
}

TEST_CASE("Motion judges files round-trip", "[motion_judges]") {
  const MotionJudges& j = trained();
  const auto dir = test::temp_dir("motion-judges");
  const std::string path = (dir / "judges.txt").string();
  REQUIRE(j.save(path));
  Result<MotionJudges> loaded = MotionJudges::load(path);
  REQUIRE(loaded);
  CHECK(loaded->serialize() == j.serialize());
  CHECK(loaded->styles() == j.styles());
  CHECK(loaded->joint_names() == j.joint_names());
  const Clip clip = synthetic_take("lively", "wave", 31);
  Result<MotionReading> a = j.read_clip(clip), b = loaded->read_clip(clip);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->style_confidence == b->style_confidence);
  CHECK(a->content_confidence == b->content_confidence);
  CHECK(a->ood_score == b->ood_score);
  Result<MotionJudges> missing = MotionJudges::load((dir / "none.txt").string());
  REQUIRE_FALSE(missing);
  CHECK_THAT(missing.error(), Catch::Contains("none.txt"));
}

TEST_CASE("Motion judges files: every malformed case names the file, line and problem",
          "[motion_judges]") {
  const std::string good = trained().serialize();
  REQUIRE(MotionJudges::parse(good, "j.txt"));
  // The line of `key` (1-based) and the text with that line replaced.
  auto lines = [&] {
    std::vector<std::string> out;
    std::istringstream in(good);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }();
  auto line_of = [&](const std::string& key) {
    for (size_t i = 0; i < lines.size(); ++i)
      if (lines[i].rfind(key + " ", 0) == 0 || lines[i] == key) return static_cast<int>(i);
    FAIL("no line " << key);
    return -1;
  };
  auto with = [&](const std::string& key, const std::string& replacement) {
    std::string text;
    const int at = line_of(key);
    for (int i = 0; i < static_cast<int>(lines.size()); ++i)
      text += (i == at ? replacement : lines[static_cast<size_t>(i)]) + "\n";
    return text;
  };
  auto replace_token = [&](const std::string& key, int token, const std::string& value) {
    std::istringstream in(lines[static_cast<size_t>(line_of(key))]);
    std::vector<std::string> tokens;
    for (std::string w; in >> w;) tokens.push_back(w);
    tokens[static_cast<size_t>(token)] = value;
    std::string l;
    for (const std::string& t : tokens) l += (l.empty() ? "" : " ") + t;
    return with(key, l);
  };
  struct Case {
    std::string text, message;
    int line;
  };
  const std::vector<Case> cases = {
      {"", "j.txt:1: expected 'styleerd-motion-judges', the file ends", 1},
      {with("styleerd-motion-judges", "hello 1"), "expected 'styleerd-motion-judges', got 'hello'",
       1},
      {with("styleerd-motion-judges", "styleerd-motion-judges 2"), "version 2, this build reads 1",
       1},
      {replace_token("joints", 1, "22"), "22 names announced, 21 given", 2},
      {replace_token("joints", 1, "-3"), "joint count must be a whole number in [1, 1000]", 2},
      {replace_token("joints", 10, "Hand_X"), "the skeleton has no joint 'Hand_L'", 2},
      {replace_token("joints", 3, "Hips"), "joints: 'Hips' appears twice", 2},
      {replace_token("joints", 3, "Sp\x1bine"), "a name with control or invalid bytes", 2},
      {replace_token("window_frames", 1, "5"), "window_frames must be a whole number in [10, 3600]",
       3},
      {replace_token("stride_frames", 1, "2.5"), "stride_frames must be a whole number", 4},
      {replace_token("features", 1, "3"), "the file has 3 features per window; this build computes",
       5},
      {replace_token("feature_mean", 4, "nan"), "feature_mean: nan is not a finite number", 6},
      {replace_token("feature_mean", 4, "1e999"), "feature_mean: 1e999 is not a finite number", 6},
      {replace_token("feature_mean", 4, "abc"), "feature_mean: 'abc' is not a number", 6},
      {replace_token("feature_mean", 4, "2e6"), "feature_mean: 2e6 is out of range", 6},
      {replace_token("feature_std", 2, "1e-9"), "feature_std: value 2 must be at least 1e-6", 7},
      {replace_token("feature_std", 2, "0"), "feature_std: value 2 must be at least 1e-6", 7},
      {replace_token("min_confidence", 1, "1.5"), "min_confidence must be in [0, 1]", 8},
      {replace_token("ood_threshold", 1, "-1"), "ood_threshold must be above 0", 9},
      {replace_token("classifier", 1, "content"), "expected the style classifier, got 'content'",
       10},
      {replace_token("classifier", 2, "1"), "style classes must be a whole number in [2, 1000]",
       10},
      {replace_token("classes", 3, "calm"), "style classes: 'calm' appears twice", 11},
      {replace_token("temperature", 1, "0"), "temperature must be in [0.01, 1000]", 12},
      {replace_token("bias", 1, "inf"), "style bias: inf is not a finite number", 13},
      {replace_token("weights", 1, "lively"), "weights for 'lively', expected 'calm'", 14},
      {with("weights", "weights calm 1 2 3"),
       "'weights' needs " + std::to_string(motion_feature_dim() + 1) + " values, has 4", 14},
      {replace_token("ood_group", 1, "run"), "ood_group 'run', expected 'walk'", 0},
      {replace_token("ood_std", 3, "-0.5"), "ood_std: value 2 must be at least 1e-6", 0},
      {replace_token("turn_degrees", 1, "wave"), "turn_degrees 'wave', expected 'walk'", 0},
      {replace_token("turn_degrees", 2, "50"), "turn_degrees: needs 0 <= MIN <= MAX <= 36000", 0},
      {with("turn_degrees", "turn_degrees walk 1"), "'turn_degrees' needs 3 values, has 2", 0},
      {good + "more\n", "nothing may follow 'end'", static_cast<int>(lines.size()) + 1},
      {good.substr(0, good.rfind("end")), "expected 'end', the file ends", 0},
      {good.substr(0, good.find("classifier content")), "expected 'classifier', the file ends", 0},
  };
  for (const Case& c : cases) {
    INFO(c.message);
    Result<MotionJudges> r = MotionJudges::parse(c.text, "j.txt");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error(), Catch::Contains(c.message));
    CHECK_THAT(r.error(), Catch::StartsWith("j.txt:"));
    if (c.line > 0)
      CHECK_THAT(r.error(), Catch::StartsWith("j.txt:" + std::to_string(c.line) + ":"));
  }
}
