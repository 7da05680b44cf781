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

TEST_CASE(
    "Taught eval: the style judge leaves the teaching contents out, an identity transfer "
    "scores as its inputs",
    "[evaluation]") {
  SKIP_WITHOUT_SHARED_DATA("bandai1/styles");
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  auto takes = load_labeled_clips((test::shared_data() / "bandai1/styles").string());
  REQUIRE(takes.ok());
  LoadOptions one;
  one.max_per_group = 1;
  auto inputs = load_labeled_clips((test::shared_data() / "bandai2/val").string(), one);
  REQUIRE(inputs.ok());
  const std::unique_ptr<Judges> judges = committed_judges();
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
  CHECK(calls == 2 * 2);       // two alphas
  REQUIRE(report->alphas.size() == 2);
  for (const TaughtAlpha& a : report->alphas) {
    CHECK(a.style_share == report->input_style_share);
    CHECK(a.content_kept == report->input_content_kept);
    CHECK(a.fmd == Approx(report->fmd_inputs).margin(1e-9));
  }
  REQUIRE(report->contents.size() == 2);
  CHECK(report->contents[0].content == "run");
  CHECK(report->contents[1].content == "walk");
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
  CHECK_THAT(failed.error(), Catch::Contains("dataset-2_") && Catch::Contains("out of cheese"));
  CHECK_FALSE(evaluate_taught_style(*takes, *inputs, *judges, {}, options).ok());
}

}  // namespace
}  // namespace styleerd
