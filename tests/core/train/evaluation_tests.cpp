#include "core/train/evaluation.h"

#include <algorithm>
#include <map>

#include <catch2/catch.hpp>

#include "tests/test_paths.h"

using namespace styleerd;

namespace {

// The committed judges of both families and one bandai2 val/ clip per (style, content).
struct CommittedJudges {
  std::unique_ptr<Judges> judges;
  MotionJudges motion;
  std::vector<LabeledClip> clips;
};

CommittedJudges load_committed_judges() {
  auto judges = Judges::load((test::source_dir() / "assets/models/judges.model").string());
  REQUIRE(judges);
  auto motion =
      MotionJudges::load((test::source_dir() / "assets/models/motion_judges.txt").string());
  REQUIRE(motion);
  LoadOptions load;
  load.max_per_group = 1;
  auto clips = load_labeled_clips((test::shared_data() / "bandai2/val").string(), load);
  REQUIRE(clips);
  return {std::move(*judges), std::move(*motion), std::move(*clips)};
}

}  // namespace

TEST_CASE("Content families group a hand's raise and wave, and walks with turns", "[evaluation]") {
  CHECK(content_family("raise-up-left-hand") == "left-hand");
  CHECK(content_family("wave-left-hand") == "left-hand");
  CHECK(content_family("wave-both-hands") == "both-hands");
  CHECK(content_family("walk-turn-right") == "walk");
  CHECK(content_family("walk") == "walk");
  CHECK(content_family("run") == "run");
  CHECK(content_family("wave-") == "wave-");  // nothing after the prefix: its own family
  CHECK(content_family("-turn-left") == "-turn-left");
}

TEST_CASE("Evaluation rejects unusable input", "[evaluation]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/train");
  LoadOptions load;
  load.max_per_group = 1;
  auto train = load_labeled_clips((test::shared_data() / "bandai2/train").string(), load);
  REQUIRE(train);
  JudgeOptions options;
  options.epochs = 1;
  auto judges = Judges::train(*train, options, {});
  REQUIRE(judges);
  CHECK_FALSE(evaluate(**judges, {}, {}, {}));
  std::vector<LabeledClip> odd = {train->front()};
  odd.front().style = "unheard-of";
  auto unknown = evaluate(**judges, odd, {}, {});
  REQUIRE_FALSE(unknown);
  CHECK(unknown.error().find("unheard-of") != std::string::npos);
}

TEST_CASE("Evaluation runs end to end on a handful of shared clips", "[evaluation]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/test");
  LoadOptions load;
  load.max_per_group = 1;  // one clip per (style, content): 70 of 1,754 / 171
  auto train = load_labeled_clips((test::shared_data() / "bandai2/train").string(), load);
  REQUIRE(train);
  auto test_clips = load_labeled_clips((test::shared_data() / "bandai2/test").string(), load);
  REQUIRE(test_clips);
  JudgeOptions options;
  options.epochs = 2;
  auto judges = Judges::train(*train, options, {});
  REQUIRE(judges);

  // The identity as the generator: its FMD must equal the identity floor and its foot slide
  // the input's, exactly (same features, same frames).
  int calls = 0;
  TransferFn identity = [&](const LabeledClip& input, const std::string&, float) -> Result<Clip> {
    ++calls;
    return input.model_clip;
  };
  EvalOptions eval_options;
  auto report = evaluate(**judges, *test_clips, identity, eval_options);
  REQUIRE(report);
  CHECK(report->test_clips == static_cast<int>(test_clips->size()));
  REQUIRE(report->styles.size() == 7);
  int neutral = 0;
  for (const LabeledClip& c : *test_clips) neutral += c.style == "normal" ? 1 : 0;
  const int styled = static_cast<int>(test_clips->size()) - neutral;
  // Three alphas (1, 0.5, 0), and style to style at the first: five other styled targets.
  CHECK(calls == 3 * (6 * neutral + styled) + 5 * styled);
  for (const StyleResult& r : report->styles) {
    INFO(r.style);
    REQUIRE(r.alphas.size() == 3);
    CHECK(r.alphas[0].fmd == Approx(r.fmd_identity).margin(1e-6));
    CHECK(r.alphas[1].fmd == Approx(r.fmd_identity).margin(1e-6));
    // The identity at alpha 0 is its input; without motion judges no intensity is judged.
    CHECK(r.alpha0_joint_distance_cm == Approx(0.0).margin(1e-9));
    CHECK(r.inputs_judged_over_alphas == 0);
    CHECK(r.foot_slide_output_cm_s == Approx(r.foot_slide_input_cm_s).margin(1e-9));
    // Smoothness: the identity's spikes are the inputs'. Every (style, content) has a real
    // clip here, so every output is compared with a real peak.
    CHECK(r.spike_share_output == r.spike_share_input);
    CHECK(r.outputs_with_real_peak == r.inputs);
    CHECK(r.outputs_above_real_peak >= 0);
    CHECK(r.outputs_above_real_peak <= r.outputs_with_real_peak);
    CHECK(r.median_peak_accel_output > 0.0);
    CHECK(r.real_peak_accel_max > 0.0);
    CHECK(r.fmd_real_vs_real >= 0.0);
    CHECK(r.inputs == (r.style == "normal" ? styled : neutral));
    // Windows not judged the target have a most frequent wrong style, never the target.
    CHECK(r.most_confused_style != r.style);
    if (r.alphas[0].style_accuracy < 1.0) CHECK_FALSE(r.most_confused_style.empty());
    CHECK(r.perturbed_style_accuracy >= 0.0);
    CHECK(r.perturbed_style_accuracy <= 1.0);
    // Judged, not left at zero: the untouched inputs keep some content under noise and blur.
    if (r.alphas[0].content_accuracy > 0.5) CHECK(r.perturbed_content_accuracy > 0.0);
  }
  // The transfers judged under noise and blur: each input's noise is the same for all its
  // outputs, so the identity's six styled targets (the same neutral inputs) agree exactly.
  for (const StyleResult& r : report->styles) {
    if (r.style == "normal" || r.style == report->styles.front().style) continue;
    INFO(r.style);
    CHECK(r.perturbed_content_accuracy == report->styles.front().perturbed_content_accuracy);
  }
  // Per input content: every content of the test clips, each judged on real and transferred
  // windows; with the identity as generator a content all of whose windows the judge reads
  // right on real clips is kept in every transferred window too.
  REQUIRE(report->contents.size() == 10);
  for (const ContentResult& c : report->contents) {
    INFO(c.content);
    CHECK(c.real_windows > 0);
    CHECK(c.transferred_windows > c.real_windows);  // neutral inputs go to six targets
    CHECK(c.most_confused != c.content);
    if (c.real_accuracy == 1.0) {
      CHECK(c.transferred_accuracy == 1.0);
      CHECK(c.most_confused.empty());
    }
    if (c.transferred_accuracy < 1.0) CHECK_FALSE(c.most_confused.empty());
    CHECK(c.family_accuracy >= c.transferred_accuracy);
    CHECK(c.family_accuracy <= 1.0);
  }
  // Real mocap has (almost) no single-frame spikes by the rule's definition (goal for the
  // model's outputs: at most 0.1% of frames).
  CHECK(report->real_spike_share < 0.001);
  REQUIRE(report->judges.size() == 6);
  CHECK(report->judges[0].condition == "clean");
  CHECK(report->judges[0].windows > 0);

  const std::string md = format_markdown(*report);
  CHECK(md.find("| clean |") != std::string::npos);
  CHECK(md.find("| **mean** |") != std::string::npos);
  CHECK(md.find("| elderly |") != std::string::npos);
  CHECK(md.find("### Content kept, per input content") != std::string::npos);
  CHECK(md.find("### Transfers judged under noise and blur") != std::string::npos);
  CHECK(md.find("### Smoothness (alpha 1.0)") != std::string::npos);
  CHECK(md.find("Most frequent wrong style judgement per target") != std::string::npos);
  CHECK(md.find("| wave-left-hand |") != std::string::npos);

  // Without a generator: judges and floors only.
  auto floors = evaluate(**judges, *test_clips, {}, eval_options);
  REQUIRE(floors);
  CHECK_FALSE(floors->has_transfer);
  CHECK(floors->styles[0].alphas.empty());
  CHECK(floors->contents.empty());
  CHECK(floors->styles[0].fmd_identity == Approx(report->styles[0].fmd_identity).margin(1e-9));
}

TEST_CASE("Evaluation reports both judge families, the cells and the label detector",
          "[evaluation]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  const CommittedJudges committed = load_committed_judges();
  const Judges& judges = *committed.judges;
  const MotionJudges* motion = &committed.motion;
  const std::vector<LabeledClip>* clips = &committed.clips;
  TransferFn identity = [](const LabeledClip& input, const std::string&, float) -> Result<Clip> {
    return input.model_clip;
  };
  EvalOptions options;
  options.alphas = {1.0f};
  options.motion_judges = motion;
  auto report = evaluate(judges, *clips, identity, options);
  REQUIRE(report);
  CHECK(report->has_motion);
  REQUIRE(report->judges.size() == 6);
  CHECK(report->judges[0].motion_windows > 0);
  // The motion judges read real held-out clips (docs/RESULTS.md: 100% style, 96% content).
  CHECK(report->judges[0].motion_style_accuracy > 0.95);
  CHECK(report->judges[0].motion_content_accuracy > 0.85);
  CHECK(report->motion_neutral_read_as_style < 0.05);
  // The identity keeps the input's style: judged the target only when it is the input's.
  for (const StyleResult& r : report->styles) {
    INFO(r.style);
    const AlphaResult& a = r.alphas.front();
    CHECK(a.motion_windows > 0);
    if (r.style != "normal") CHECK(a.motion_style_accuracy < 0.1);
    CHECK(a.motion_content_accuracy > 0.8);
    CHECK(a.headline_style_accuracy() == std::min(a.style_accuracy, a.motion_style_accuracy));
    CHECK(a.headline_content_accuracy() == std::min(a.content_accuracy, a.motion_content_accuracy));
  }
  // A cell per (target, input content): 6 styled targets x 10 contents of the normal inputs,
  // and normal x 10 contents of the styled ones.
  CHECK(report->cells.size() == 70);
  for (const CellResult& c : report->cells) {
    INFO(c.target << " " << c.content);
    CHECK(c.windows > 0);
    CHECK(c.motion_windows > 0);
    CHECK(c.motion_style_accuracy >= 0.0);
    CHECK(c.motion_style_accuracy <= 1.0);
  }
  // The label detector on whole clips, clean and under noise + blur.
  REQUIRE(report->detector.size() == 2);
  CHECK(report->detector[0].condition == "clean");
  CHECK(report->detector[1].condition == "noise 2 deg + 5-frame blur");
  for (const DetectorAccuracy& d : report->detector) {
    INFO(d.condition);
    CHECK(d.clips == static_cast<int>(clips->size()));
    CHECK(d.style_right > 0.95);
    CHECK(d.wrong_and_confident <= 2);
    CHECK(d.neutral_read_as_style == 0.0);
  }
  const std::string md = format_markdown(*report);
  CHECK_THAT(md, Catch::Contains("### Headline (alpha 1.0, mean over target styles)") &&
                     Catch::Contains("| motion judges |") &&
                     Catch::Contains("| motion style a=1.0 |") &&
                     Catch::Contains("### Target style x input content (alpha 1.0)") &&
                     Catch::Contains("| elderly | wave-left-hand |") &&
                     Catch::Contains("### The motion judges as the label detector"));
}

TEST_CASE("Evaluation's intensity: the target's probability over alpha, monotone or not",
          "[evaluation]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  const CommittedJudges committed = load_committed_judges();
  const Judges& judges = *committed.judges;
  const MotionJudges* motion = &committed.motion;
  const std::vector<LabeledClip>* clips = &committed.clips;
  // A real clip of each style stands in for a full transfer to it.
  std::map<std::string, Clip> real;
  for (const LabeledClip& c : *clips) real.emplace(c.style, c.model_clip);
  EvalOptions options;
  options.alphas = {1.0f, 0.5f, 0.0f};
  options.motion_judges = motion;
  // Rising: the input up to alpha 0.5, the target's real clip at 1. Falling: the target's
  // real clip at 0.5 only, the input at 0 and 1.
  for (const bool rising : {true, false}) {
    INFO((rising ? "rising" : "falling"));
    TransferFn transfer = [&](const LabeledClip& input, const std::string& target,
                              float alpha) -> Result<Clip> {
      const bool styled = rising ? alpha == 1.0f : alpha == 0.5f;
      return styled ? real.at(target) : input.model_clip;
    };
    auto report = evaluate(judges, *clips, transfer, options);
    REQUIRE(report);
    for (const StyleResult& r : report->styles) {
      if (r.style == "normal") continue;  // its inputs are styled clips read as their own
      INFO(r.style);
      REQUIRE(r.alphas.size() == 3);
      CHECK(r.inputs_judged_over_alphas == r.inputs);
      CHECK(r.alpha0_joint_distance_cm == Approx(0.0).margin(1e-9));
      const double p_high = r.alphas[rising ? 0 : 1].motion_target_probability;
      CHECK(p_high > 0.5);
      CHECK(r.alphas[2].motion_target_probability < 0.2);
      if (rising) {
        CHECK(r.inputs_monotone == r.inputs);
      } else {
        CHECK(r.inputs_monotone < r.inputs / 4);
      }
    }
    const std::string md = format_markdown(*report);
    CHECK_THAT(md, Catch::Contains("### Intensity: the target's probability over alpha") &&
                       Catch::Contains("| P(target) a=0.5 |"));
  }
}

TEST_CASE("Evaluation's style to style: every styled input to every other styled target",
          "[evaluation]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  const CommittedJudges committed = load_committed_judges();
  std::map<std::string, int> inputs;
  for (const LabeledClip& c : committed.clips) {
    if (c.style != "normal") ++inputs[c.style];
  }
  // The input itself for every target: its content is kept, the target's style is not made.
  std::vector<std::pair<std::string, std::string>> asked;
  TransferFn identity = [&](const LabeledClip& input, const std::string& target,
                            float) -> Result<Clip> {
    if (input.style != "normal" && target != "normal") asked.emplace_back(input.style, target);
    return input.model_clip;
  };
  EvalOptions options;
  options.alphas = {1.0f};
  options.motion_judges = &committed.motion;
  auto report = evaluate(*committed.judges, committed.clips, identity, options);
  REQUIRE(report);
  REQUIRE(report->style_to_style.size() == inputs.size());  // the six styled input styles
  for (const auto& [style, target] : asked) CHECK(style != target);
  for (const StyleToStyleResult& r : report->style_to_style) {
    INFO(r.input_style);
    CHECK(r.inputs == inputs[r.input_style]);
    CHECK(r.transfers == 5 * r.inputs);  // the other five styled targets
    CHECK(r.windows > 0);
    CHECK(r.motion_windows > 0);
    CHECK(r.content_accuracy > 0.7);
    CHECK(r.motion_content_accuracy > 0.7);
    CHECK(r.style_accuracy < 0.2);
    CHECK(r.motion_style_accuracy < 0.2);
  }
  CHECK_THAT(format_markdown(*report),
             Catch::Contains("### Style to style") && Catch::Contains("| lowest content |"));
  // Switched off, and without a generator, nothing is transferred style to style.
  options.style_to_style = false;
  asked.clear();
  auto off = evaluate(*committed.judges, committed.clips, identity, options);
  REQUIRE(off);
  CHECK(off->style_to_style.empty());
  CHECK(asked.empty());
  auto judges_only = evaluate(*committed.judges, committed.clips, TransferFn{}, EvalOptions{});
  REQUIRE(judges_only);
  CHECK(judges_only->style_to_style.empty());
}

TEST_CASE("Evaluation's mixing: every pair of styles on every neutral input, by the motion judges",
          "[evaluation]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  const CommittedJudges committed = load_committed_judges();
  std::map<std::string, Clip> real;
  int neutral = 0;
  for (const LabeledClip& c : committed.clips) {
    real.emplace(c.style, c.model_clip);
    neutral += c.style == "normal" ? 1 : 0;
  }
  TransferFn identity = [](const LabeledClip& input, const std::string&, float) -> Result<Clip> {
    return input.model_clip;
  };
  EvalOptions options;
  options.alphas = {1.0f};
  options.motion_judges = &committed.motion;
  // A real clip of style A stands in for every mix: read as A, not B.
  std::vector<float> shares;
  options.mix_transfer = [&](const LabeledClip&, const std::string& a, const std::string&,
                             float share) -> Result<Clip> {
    shares.push_back(share);
    return real.at(a);
  };
  auto report = evaluate(*committed.judges, committed.clips, identity, options);
  REQUIRE(report);
  REQUIRE(report->mixes.size() == 15);  // the pairs of six styled targets
  CHECK(shares.size() == 15 * static_cast<size_t>(neutral));
  CHECK(std::all_of(shares.begin(), shares.end(), [](float s) { return s == 0.5f; }));
  for (const MixResult& m : report->mixes) {
    INFO(m.style_a << " + " << m.style_b);
    CHECK(m.style_a != m.style_b);
    CHECK(m.inputs == neutral);
    CHECK(m.windows > 0);
    CHECK(m.read_a > 0.8);
    CHECK(m.read_b < 0.2);
    CHECK(m.read_either == Approx(m.read_a + m.read_b));
    CHECK(m.both_probable <= m.read_either + 1e-9);
    CHECK(m.most_read_other != m.style_a);
    CHECK(m.most_read_other != m.style_b);
    CHECK(m.most_read_other_share <= 1.0 - m.read_either + 1e-9);
  }
  CHECK_THAT(format_markdown(*report),
             Catch::Contains("### Mixing two styles") && Catch::Contains("| active + elderly |"));
  // Without a mix transfer nothing is mixed.
  options.mix_transfer = nullptr;
  auto plain = evaluate(*committed.judges, committed.clips, identity, options);
  REQUIRE(plain);
  CHECK(plain->mixes.empty());
}
