#include "core/train/taught_eval.h"

#include <catch2/catch.hpp>

#include "tests/test_paths.h"

namespace styleerd {
namespace {

std::unique_ptr<Judges> committed_judges() {
  auto judges = Judges::load((test::source_dir() / "assets/models/judges.model").string());
  REQUIRE(judges.ok());
  return std::move(judges).value();
}

// The bandai1 takes of the taught styles, one take of each style and content of bandai2 val/
// (the inputs) and the committed judges.
struct TaughtData {
  std::vector<LabeledClip> takes, inputs;
  std::unique_ptr<Judges> judges;
};

TaughtData taught_data() {
  TaughtData d;
  auto takes = load_labeled_clips((test::shared_data() / "bandai1/styles").string());
  REQUIRE(takes.ok());
  d.takes = std::move(takes).value();
  LoadOptions one;
  one.max_per_group = 1;
  auto inputs = load_labeled_clips((test::shared_data() / "bandai2/val").string(), one);
  REQUIRE(inputs.ok());
  d.inputs = std::move(inputs).value();
  d.judges = committed_judges();
  return d;
}

TEST_CASE(
    "Taught eval: the style judge leaves the teaching contents out, an identity transfer "
    "scores as its inputs",
    "[evaluation]") {
  SKIP_WITHOUT_SHARED_DATA("bandai1/styles");
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  const TaughtData data = taught_data();
  const std::vector<LabeledClip>* takes = &data.takes;
  const std::vector<LabeledClip>* inputs = &data.inputs;
  const Judges* judges = data.judges.get();
  int calls = 0;
  TransferFn identity = [&](const LabeledClip& input, const std::string& style,
                            float) -> Result<Clip> {
    CHECK(style == "proud");
    ++calls;
    return input.model_clip;
  };
  TaughtEvalOptions options;
  options.style = "proud";
  Result<TaughtEvalReport> report =
      evaluate_taught_style(*takes, *inputs, *judges, identity, options);
  REQUIRE(report.ok());
  // bandai1: every proud content but walk and run, and the neutral takes of those contents
  // (not the contents only neutral takes have: call, dance-short, kick, punch, respond, slash).
  CHECK(report->judge_style_takes == 8);
  CHECK(report->judge_neutral_takes == 8);
  CHECK(report->judge_contents == std::vector<std::string>{"bow", "bye", "byebye", "dash", "guide",
                                                           "walk-back", "walk-left", "walk-right"});
  CHECK(report->judge_held_out_windows > 0);
  CHECK(report->teaching_style_windows > 0);
  CHECK(report->teaching_neutral_windows > 0);
  CHECK(report->inputs == 2);  // one neutral walk and one neutral run
  // Two alphas per input, and alpha 0 and 1 for each real proud walk and run (through the
  // model: here the identity, so they read as the real takes do).
  CHECK(report->through_model_windows == report->teaching_style_windows);
  CHECK(calls == 2 * 2 + 2 * 3);
  CHECK(report->through_model_share[0] == report->teaching_style_share);
  CHECK(report->through_model_share[1] == report->teaching_style_share);
  CHECK(report->through_model_log_odds[1] == Approx(report->teaching_style_log_odds));
  CHECK(report->teaching_style_log_odds > 0.0);
  CHECK(report->teaching_neutral_log_odds < 0.0);
  REQUIRE(report->alphas.size() == 2);
  for (const TaughtAlpha& a : report->alphas) {
    CHECK(a.style_share == report->input_style_share);
    CHECK(a.style_probability == Approx(report->input_style_probability).margin(1e-12));
    CHECK(a.content_kept == report->input_content_kept);
    CHECK(a.fmd == Approx(report->fmd_inputs).margin(1e-9));
  }
  REQUIRE(report->contents.size() == 2);
  CHECK(report->contents[0].content == "run");
  CHECK(report->contents[1].content == "walk");
  // The judge's probabilities: real takes of the style read as it, neutral ones not.
  CHECK(report->teaching_style_probability > report->teaching_neutral_probability);
  CHECK(report->teaching_style_probability > 0.0);
  CHECK(report->teaching_style_probability <= 1.0);
  CHECK(report->mixes.empty());  // no mixing asked for
  const std::string md = format_taught_markdown(*report);
  CHECK_THAT(md, Catch::Contains("Style judge for **proud**") && Catch::Contains("| alpha 1 |"));

  // Failures name the problem.
  TaughtEvalOptions unknown = options;
  unknown.style = "sneaky";
  CHECK_THAT(evaluate_taught_style(*takes, *inputs, *judges, identity, unknown).error(),
             Catch::Contains("'sneaky'"));
  TaughtEvalOptions no_inputs = options;
  no_inputs.input_contents = {"cartwheel"};
  CHECK_THAT(evaluate_taught_style(*takes, *inputs, *judges, identity, no_inputs).error(),
             Catch::Contains("no neutral input"));
  TransferFn failing = [](const LabeledClip&, const std::string&, float) -> Result<Clip> {
    return Error{"out of cheese"};
  };
  Result<TaughtEvalReport> failed =
      evaluate_taught_style(*takes, *inputs, *judges, failing, options);
  REQUIRE_FALSE(failed.ok());
  // The real takes go through the model first: the failure names the take.
  CHECK_THAT(failed.error(), Catch::Contains("dataset-1_") &&
                                 Catch::Contains("(as a neutral input)") &&
                                 Catch::Contains("out of cheese"));
  TaughtEvalOptions inputs_only = options;
  inputs_only.through_model = false;
  Result<TaughtEvalReport> failed_input =
      evaluate_taught_style(*takes, *inputs, *judges, failing, inputs_only);
  REQUIRE_FALSE(failed_input.ok());
  CHECK_THAT(failed_input.error(),
             Catch::Contains("dataset-2_") && Catch::Contains("out of cheese"));
  CHECK_FALSE(evaluate_taught_style(*takes, *inputs, *judges, {}, options).ok());
}

TEST_CASE("Taught eval: mixing with a built-in style is judged by both judges", "[evaluation]") {
  SKIP_WITHOUT_SHARED_DATA("bandai1/styles");
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  const TaughtData data = taught_data();
  const std::vector<LabeledClip>* takes = &data.takes;
  const std::vector<LabeledClip>* inputs = &data.inputs;
  const Judges* judges = data.judges.get();
  auto motion =
      MotionJudges::load((test::source_dir() / "assets/models/motion_judges.txt").string());
  REQUIRE(motion.ok());
  // A real proud walk (the judge reads those as proud) and a real elderly take of val/ (the
  // motion judges know elderly).
  const LabeledClip* proud_walk = nullptr;
  for (const LabeledClip& t : *takes) {
    if (t.style == "proud" && t.content == "walk") proud_walk = &t;
  }
  const LabeledClip* elderly = nullptr;
  for (const LabeledClip& t : *inputs) {
    if (t.style == "elderly" && t.content == "walk") elderly = &t;
  }
  REQUIRE(proud_walk != nullptr);
  REQUIRE(elderly != nullptr);
  // The taught style and the built-in one each leave the input as it is; the mix is a real
  // proud walk.
  TransferFn identity = [&](const LabeledClip& input, const std::string& style,
                            float) -> Result<Clip> {
    return style == "elderly" ? elderly->model_clip : input.model_clip;
  };
  int mix_calls = 0;
  MixTransferFn mix = [&](const LabeledClip&, const std::string& a, const std::string& b,
                          float share) -> Result<Clip> {
    CHECK(a == "proud");
    CHECK(b == "elderly");
    CHECK(share == 0.25f);
    ++mix_calls;
    return proud_walk->model_clip;
  };
  TaughtEvalOptions options;
  options.style = "proud";
  options.mix_with = {"elderly"};
  options.mix = 0.25f;
  options.mix_transfer = mix;
  options.builtin_judges = &*motion;
  Result<TaughtEvalReport> report =
      evaluate_taught_style(*takes, *inputs, *judges, identity, options);
  REQUIRE(report.ok());
  CHECK(mix_calls == report->inputs);
  REQUIRE(report->mixes.size() == 1);
  const TaughtMix& m = report->mixes[0];
  CHECK(m.with == "elderly");
  CHECK(m.taught_share_pure_taught == report->input_style_share);
  CHECK(m.taught_share > 0.5);  // the real proud walk
  CHECK(m.taught_probability > 0.5);
  CHECK(m.taught_share > m.taught_share_pure_taught);
  CHECK(m.builtin_share_pure_b > m.builtin_share_pure_taught);  // elderly's take vs inputs
  CHECK(m.windows > 0);
  CHECK(m.builtin_windows > 0);
  const std::string md = format_taught_markdown(*report);
  CHECK_THAT(md, Catch::Contains("Mixing proud with built-in styles") &&
                     Catch::Contains("| elderly | 0.25 |"));

  // Failures name the problem.
  auto error_of = [&](const TaughtEvalOptions& o) {
    Result<TaughtEvalReport> r = evaluate_taught_style(*takes, *inputs, *judges, identity, o);
    REQUIRE_FALSE(r.ok());
    return r.error();
  };
  TaughtEvalOptions unknown = options;
  unknown.mix_with = {"sneaky"};
  CHECK_THAT(error_of(unknown), Catch::Contains("'sneaky'") && Catch::Contains("built-in"));
  TaughtEvalOptions with_itself = options;
  with_itself.mix_with = {"normal"};
  CHECK_THAT(error_of(with_itself), Catch::Contains("'normal'"));
  TaughtEvalOptions no_judges = options;
  no_judges.builtin_judges = nullptr;
  CHECK_THAT(error_of(no_judges), Catch::Contains("motion judges"));
  TaughtEvalOptions no_mixer = options;
  no_mixer.mix_transfer = {};
  CHECK_THAT(error_of(no_mixer), Catch::Contains("a model that mixes"));
  TaughtEvalOptions out_of_range = options;
  out_of_range.mix = 1.5f;
  CHECK_THAT(error_of(out_of_range), Catch::Contains("[0, 1]"));
  TaughtEvalOptions failing = options;
  failing.mix_transfer = [](const LabeledClip&, const std::string&, const std::string&,
                            float) -> Result<Clip> { return Error{"no mixing today"}; };
  CHECK_THAT(error_of(failing),
             Catch::Contains("dataset-2_") && Catch::Contains("no mixing today"));
}

}  // namespace
}  // namespace styleerd
