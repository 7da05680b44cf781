// The stylize pipeline of the CLI and the editor, on the default model (skipped with a message
// when it is absent): labels, every frame at the input's rate, online against whole clip, the
// editor's stream against the whole-clip poses.
#include "core/pipeline/stylize_pipeline.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/io/motion_file.h"
#include "core/model/features.h"
#include "core/model/stylizer_model.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/joint_map.h"
#include "core/pipeline/label_detector.h"
#include "tests/core/io/joint_distance.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/core/model/network_fixture.h"
#include "tests/core/motion/bone_twist.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/core/motion/humanoid_rigs.h"
#include "tests/test_paths.h"

using namespace styleerd;

namespace {

std::string model_for_tests() {
  if (const char* env = std::getenv("STYLEERD_MODEL"); env && *env) return env;
  return (styleerd::test::source_dir() / "assets/models/styleerd_default.model").string();
}

#define SKIP_WITHOUT_MODEL()                                                           \
  do {                                                                                 \
    if (!std::filesystem::is_regular_file(model_for_tests())) {                        \
      WARN("skipped: no model at '" << model_for_tests() << "' (set STYLEERD_MODEL)"); \
      return;                                                                          \
    }                                                                                  \
  } while (0)

std::unique_ptr<Stylizer> load_model() {
  Result<std::unique_ptr<Stylizer>> s = Stylizer::load(model_for_tests());
  REQUIRE(s.ok());
  return std::move(s).value();
}

Clip walker(int frames, double fps) {
  Clip clip = test::swinging_clip(test::cmu_like_skeleton(), frames, fps);
  clip.name = "walker";
  return clip;
}

PipelineSettings settings_for(const Stylizer& s, const std::string& style, float alpha) {
  StyleControl control;
  control.style_a = s.find_style(style);
  control.alpha = alpha;
  REQUIRE(control.style_a >= 0);
  PipelineSettings settings;
  settings.curve = StyleCurve::constant(control);
  return settings;
}

// The labels of a neutral walk.
LabelRequest normal_walk(const Stylizer& s) {
  LabelRequest labels;
  labels.style = s.find_style("normal");
  labels.content = s.find_content("walk");
  return labels;
}

}  // namespace

TEST_CASE("StylizePipeline: calls out of order, bad labels and unmappable skeletons fail") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  const PipelineSettings settings = settings_for(*stylizer, "elderly", 1.0f);
  Result<Clip> early = pipeline.run(settings);
  REQUIRE_FALSE(early.ok());
  CHECK_THAT(early.error(), Catch::Contains("before prepare"));

  const Clip input = walker(30, 30.0);
  LabelRequest bad;
  bad.style = static_cast<int>(stylizer->styles().size());
  Status s = pipeline.prepare(input, bad);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("out of range"));
  bad = {};
  bad.content = -2;
  CHECK_FALSE(pipeline.prepare(input, bad).ok());

  // Two joints are no humanoid: the message names the clip, nothing stays prepared.
  Clip stick;
  stick.name = "stick";
  stick.skeleton.add_joint("a", kNoParent, glm::vec3(0, 1, 0));
  stick.skeleton.add_joint("b", 0, glm::vec3(0, 0.5f, 0));
  stick.resize(10);
  REQUIRE(pipeline.prepare(input, {}).ok());
  s = pipeline.prepare(stick, {});
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("stick"));
  CHECK_FALSE(pipeline.prepared());
  CHECK_FALSE(pipeline.run(settings).ok());

  // The stream refuses frames outside the clip.
  REQUIRE(pipeline.prepare(input, {}).ok());
  StylizeStream stream(*stylizer, pipeline.prepared_input());
  std::vector<glm::quat> pose(static_cast<size_t>(stylizer->model_skeleton().num_joints()));
  glm::vec3 root;
  REQUIRE(stream.reset().ok());
  Status outside = stream.step(pipeline.prepared_input()->num_model_frames(),
                               settings.curve.at(0.0), pose, root);
  REQUIRE_FALSE(outside.ok());
  CHECK_THAT(outside.error(), Catch::Contains("outside the clip"));
}

TEST_CASE("StylizePipeline: labels come from the request, the file name, the detector, a default") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  const Stylizer& s = *stylizer;
  int detector_calls = 0;
  LabelReading reading{"elderly", 0.75, "run", 0.5, 8, false, false, ""};
  std::string failure;
  StylizePipeline pipeline(*stylizer, [&](const Clip& model_clip) -> Result<LabelReading> {
    ++detector_calls;
    CHECK(model_clip.skeleton.names == s.model_skeleton().names);
    if (!failure.empty()) return Error{failure};
    return reading;
  });
  const Clip input = walker(40, 30.0);

  // Given labels win, and the detector is not asked.
  LabelRequest given;
  given.style = s.find_style("masculine");
  given.content = s.find_content("walk");
  given.file_name = "dataset-2_run_feminine_001.bvh";
  REQUIRE(pipeline.prepare(input, given).ok());
  CHECK(pipeline.labels().style == given.style);
  CHECK(pipeline.labels().content == given.content);
  CHECK(pipeline.labels().style_source_text() == "given");
  CHECK(detector_calls == 0);

  // The file name's labels next.
  LabelRequest named;
  named.file_name = "/some/where/dataset-2_run_feminine_001.bvh";
  REQUIRE(pipeline.prepare(input, named).ok());
  CHECK(pipeline.labels().style == s.find_style("feminine"));
  CHECK(pipeline.labels().content == s.find_content("run"));
  CHECK(pipeline.labels().content_source == LabelSource::kFileName);
  CHECK(detector_calls == 0);

  // Then the detector, for what is still open (here the style only).
  LabelRequest half;
  half.content = s.find_content("walk");
  half.file_name = "walker.bvh";
  REQUIRE(pipeline.prepare(input, half).ok());
  CHECK(detector_calls == 1);
  CHECK(pipeline.labels().style == s.find_style("elderly"));
  CHECK(pipeline.labels().style_source_text() == "detected, 75% confidence over 8 windows");
  CHECK(pipeline.labels().content == s.find_content("walk"));
  CHECK(pipeline.labels().content_source == LabelSource::kGiven);
  CHECK(pipeline.prepared_input()->labels.style == s.find_style("elderly"));

  // A reading outside the vocabulary is ignored; a failing detector leaves the defaults and
  // says why.
  reading = {"dancing", 0.9, "swim", 0.9, 3, false, false, ""};
  REQUIRE(pipeline.prepare(input, {}).ok());
  CHECK(pipeline.labels().style == s.neutral_style());
  CHECK(pipeline.labels().content == s.find_content("walk"));
  CHECK(pipeline.labels().style_source_text() == "default; pass --input-style to set it");
  CHECK(pipeline.labels().detected.style == "dancing");
  failure = "clip too short for the judges";
  REQUIRE(pipeline.prepare(input, {}).ok());
  CHECK(pipeline.labels().detector_error == failure);
  CHECK(pipeline.labels().content_source_text() == "default; pass --content to set it");

  // An uncertain reading is a guess: shown with its reason, the defaults kept.
  failure.clear();
  reading = {"elderly", 0.97, "run", 0.95,
             5,         true, true,  "unlike the training data (distance 3.00, limit 2.00)"};
  REQUIRE(pipeline.prepare(input, {}).ok());
  CHECK(pipeline.labels().style == s.neutral_style());
  CHECK(pipeline.labels().content == s.find_content("walk"));
  CHECK(pipeline.labels().style_source == LabelSource::kDefault);
  CHECK(pipeline.labels().detected.style == "elderly");
  CHECK(pipeline.labels().detected.style_uncertain);
  CHECK(pipeline.labels().style_source_text() ==
        "default (the detector is uncertain: elderly 97%, unlike the training data (distance "
        "3.00, limit 2.00)); pass --input-style to set it");
  // Only the content uncertain: the style is used, the content stays the default.
  reading.style_uncertain = false;
  reading.uncertain_reason = "confidence under 50%";
  reading.content_share = 0.4;
  REQUIRE(pipeline.prepare(input, {}).ok());
  CHECK(pipeline.labels().style == s.find_style("elderly"));
  CHECK(pipeline.labels().style_source == LabelSource::kDetected);
  CHECK(pipeline.labels().content == s.find_content("walk"));
  CHECK(pipeline.labels().content_source_text() ==
        "default (the detector is uncertain: run 40%, confidence under 50%); pass --content to "
        "set it");
  CHECK(pipeline.prepared_input()->labels.style == s.find_style("elderly"));

  // Without a detector: the defaults.
  StylizePipeline plain(*stylizer);
  REQUIRE(plain.prepare(input, {}).ok());
  CHECK(plain.labels().style == s.neutral_style());
  CHECK(plain.labels().detector_error.empty());
}

TEST_CASE("StylizePipeline: every input frame at the input's rate, 24 to 120 fps") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  PipelineSettings settings = settings_for(*stylizer, "elderly", 0.8f);
  for (const double fps : {24.0, 25.0, 30.0, 50.0, 60.0, 100.0, 120.0}) {
    // A duration that is not a whole number of model frames (the last 1-3 were lost before).
    const int frames = static_cast<int>(2.71 * fps) + 1;
    INFO(fps << " fps, " << frames << " frames");
    const Clip input = walker(frames, fps);
    REQUIRE(pipeline.prepare(input, {}).ok());
    for (const bool online : {false, true}) {
      settings.online = online;
      Result<Clip> out = pipeline.run(settings);
      REQUIRE(out.ok());
      CHECK(out->num_frames() == frames);
      CHECK(out->fps == fps);
      CHECK(out->skeleton.names == input.skeleton.names);
      CHECK(out->validate().empty());
      CHECK(out->name == input.name);
    }
    CHECK(pipeline.model_result().fps == stylizer->fps());
  }
}

TEST_CASE(
    "StylizePipeline: the prepared input shares the stylizer's buffers, and release frees them") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  const PipelineSettings settings = settings_for(*stylizer, "elderly", 0.8f);
  // Longer than one decoding piece (2048 model frames), at another rate than the model's.
  const Clip input = walker(2600 * 2, 60.0);
  REQUIRE(pipeline.prepare(input, {}).ok());
  const std::shared_ptr<const PreparedInput> prepared = pipeline.prepared_input();
  CHECK(prepared->features.get() == stylizer->shared_prepared_features().get());
  CHECK(prepared->model_clip.get() == stylizer->shared_prepared_model_clip().get());
  CHECK(prepared->input.get() == stylizer->shared_prepared_input().get());
  Result<Clip> out = pipeline.run(settings);
  REQUIRE(out.ok());
  CHECK(out->num_frames() == input.num_frames());
  // The pieces join without a seam: the same as the online stream frame by frame.
  PipelineSettings online = settings;
  online.online = true;
  Result<Clip> streamed = pipeline.run(online);
  REQUIRE(streamed.ok());
  CHECK(test::max_joint_distance_m(*out, *streamed) < 1e-3f);

  pipeline.release();
  CHECK_FALSE(pipeline.prepared());
  CHECK_FALSE(stylizer->prepared());
  CHECK(pipeline.model_result().num_frames() == 0);
  CHECK_THAT(pipeline.run(settings).error(), Catch::Contains("prepare"));
  // What a holder kept (the editor's online stream) is still whole.
  CHECK(prepared->features->size() ==
        static_cast<size_t>(prepared->num_model_frames()) * stylizer->layout().frame_dim());
}

TEST_CASE(
    "StylizePipeline: the CLI's memory settings (shared input, no branch cache, last run) give "
    "the same clip") {
  SKIP_WITHOUT_MODEL();
  const auto input = std::make_shared<const Clip>(walker(130, 60.0));
  std::unique_ptr<Stylizer> stylizer = load_model();
  PipelineSettings settings = settings_for(*stylizer, "elderly", 0.9f);
  settings.curve.keys = {{0.0, 0.2f}, {1.5, 1.0f}};
  for (const bool canonical : {false, true}) {
    INFO("canonical rest pose: " << canonical);
    StylizeOptions own_options = stylizer->options();
    own_options.canonical_rest = canonical;
    stylizer->set_options(own_options);
    StylizePipeline pipeline(*stylizer);
    REQUIRE(pipeline.prepare(*input, {}).ok());  // a copy, with the cached branches
    CHECK(pipeline.prepared_input()->input.get() != input.get());
    Result<Clip> expected = pipeline.run(settings);
    REQUIRE(expected.ok());
    CHECK(pipeline.model_result().num_frames() > 0);

    std::unique_ptr<Stylizer> lean = load_model();
    StylizeOptions options = lean->options();
    options.cache_branches = false;
    options.canonical_rest = canonical;
    lean->set_options(options);
    StylizePipeline cli(*lean);
    REQUIRE(cli.prepare(input, {}).ok());
    // The input is kept, not copied, by the pipeline and the stylizer.
    CHECK(cli.prepared_input()->input.get() == input.get());
    CHECK(lean->shared_prepared_input().get() == input.get());
    PipelineSettings lean_settings = settings;
    lean_settings.last_run = true;
    const InputLabels& labels = cli.labels();  // the CLI holds it across the run
    Result<Clip> out = cli.run(lean_settings);
    REQUIRE(out.ok());
    CHECK(cli.model_result().num_frames() == 0);
    CHECK(out->local_rotations == expected->local_rotations);
    CHECK(out->root_translations == expected->root_translations);
    CHECK(out->local_translations == expected->local_translations);
    // The feet report is measured on the output either way, and the labels stay.
    CHECK(cli.feet_report().slide_output_cm_s == pipeline.feet_report().slide_output_cm_s);
    CHECK(cli.feet_report().mean_joint_distance_cm ==
          pipeline.feet_report().mean_joint_distance_cm);
    CHECK(labels.style == pipeline.labels().style);
    CHECK(labels.style_source_text() == pipeline.labels().style_source_text());
    CHECK(labels.content_source_text() == pipeline.labels().content_source_text());
    // The preparation is gone: another run needs prepare() again, which works.
    CHECK_FALSE(cli.prepared());
    CHECK(cli.prepared_input() == nullptr);
    CHECK_FALSE(lean->prepared());
    CHECK(lean->prepared_features().empty());
    CHECK_THAT(cli.run(lean_settings).error(), Catch::Contains("prepare"));
    REQUIRE(cli.prepare(input, {}).ok());
    Result<Clip> again = cli.run(lean_settings);
    REQUIRE(again.ok());
    CHECK(again->local_rotations == expected->local_rotations);
  }
}

TEST_CASE("StylizePipeline keeps what it reads of the input for one input only") {
  // Runs after the first read the input's world positions and own retarget from a cache
  // (the editor's slider); a new input of the same length must not reuse it.
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  const Clip first = walker(60, 30.0);
  Clip second = first;
  for (int f = 0; f < second.num_frames(); ++f) {
    second.root_translations[f] += glm::vec3(0.3f, 0.05f, 0.02f * f);
    for (glm::quat& q : second.rotations(f)) {
      q = glm::normalize(q * glm::angleAxis(0.05f, glm::vec3(1, 0, 0)));
    }
  }
  second.name = "second";
  const PipelineSettings settings = settings_for(*stylizer, "elderly", 1.0f);
  PipelineSettings last = settings;
  last.last_run = true;
  auto fresh = [&](const Clip& input) {
    StylizePipeline p(*stylizer);
    REQUIRE(p.prepare(input, {}).ok());
    Result<Clip> out = p.run(last);  // a last run keeps nothing
    REQUIRE(out.ok());
    return std::make_pair(*out, p.feet_report());
  };
  const auto [expected, expected_feet] = fresh(second);
  StylizePipeline pipeline(*stylizer);
  REQUIRE(pipeline.prepare(first, {}).ok());
  REQUIRE(pipeline.run(settings).ok());
  REQUIRE(pipeline.run(settings).ok());
  REQUIRE(pipeline.prepare(second, {}).ok());
  for (int run = 0; run < 2; ++run) {
    INFO(run);
    Result<Clip> out = pipeline.run(settings);
    REQUIRE(out.ok());
    CHECK(out->local_rotations == expected.local_rotations);
    CHECK(out->root_translations == expected.root_translations);
    CHECK(pipeline.feet_report().mean_joint_distance_cm == expected_feet.mean_joint_distance_cm);
    CHECK(pipeline.feet_report().floor_cm == expected_feet.floor_cm);
  }
}

TEST_CASE("StylizePipeline: online equals whole clip, undriven joints keep the input animation") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  const Clip input = walker(75, 60.0);
  REQUIRE(pipeline.prepare(input, {}).ok());
  PipelineSettings settings = settings_for(*stylizer, "exhausted", 1.0f);
  settings.curve.keys = {{0.0, 0.0f}, {1.0, 1.0f}};
  Result<Clip> whole = pipeline.run(settings);
  settings.online = true;
  Result<Clip> online = pipeline.run(settings);
  REQUIRE(whole.ok());
  REQUIRE(online.ok());
  CHECK(test::max_joint_distance_m(*whole, *online) < 1e-3f);
  const int finger = input.skeleton.find("LeftFingerBase");
  REQUIRE(finger >= 0);
  for (int f = 0; f < input.num_frames(); ++f) {
    CHECK(std::abs(glm::dot(whole->rotations(f)[finger], input.rotations(f)[finger])) > 0.99999f);
  }
}

TEST_CASE("StylizeStream: the editor's online poses are the whole-clip path's") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  Result<std::unique_ptr<Stylizer>> second = Stylizer::load(model_for_tests());
  REQUIRE(second.ok());
  StylizePipeline pipeline(*stylizer);
  REQUIRE(pipeline.prepare(walker(50, 30.0), {}).ok());
  PipelineSettings settings = settings_for(*stylizer, "youthful", 1.0f);
  settings.foot_lock = false;
  settings.online = true;
  REQUIRE(pipeline.run(settings).ok());
  const Clip& expected = pipeline.model_result();

  // Another stylizer streams the same prepared input, as the editor's main thread does.
  StylizeStream stream(**second, pipeline.prepared_input());
  REQUIRE(stream.reset().ok());
  std::vector<glm::quat> pose(static_cast<size_t>(expected.num_joints()));
  glm::vec3 root;
  for (int k = 0; k < expected.num_frames(); ++k) {
    REQUIRE(stream.step(k, settings.curve.at(k / expected.fps), pose, root).ok());
    CHECK(root == expected.root_translations[k]);
    for (int j = 0; j < expected.num_joints(); ++j) CHECK(pose[j] == expected.rotations(k)[j]);
  }
}

TEST_CASE(
    "measure_feet: mismatched clips give an empty report, then sinking, slide, knees, timing") {
  const Skeleton skeleton = test::cmu_like_skeleton();
  const LegJoints left{skeleton.find("LeftUpLeg"), skeleton.find("LeftLeg"),
                       skeleton.find("LeftFoot"), skeleton.find("LeftToeBase")};
  const LegJoints right{skeleton.find("RightUpLeg"), skeleton.find("RightLeg"),
                        skeleton.find("RightFoot"), skeleton.find("RightToeBase")};
  const Clip input = walker(60, 30.0);
  std::vector<float> contacts(static_cast<size_t>(input.num_frames()) * 4, 0.0f);
  Clip shorter = input;
  shorter.resize(10);
  FeetReport empty = measure_feet(input, shorter, left, right, contacts);
  CHECK(empty.frames_under_output == 0);
  CHECK(empty.mean_joint_distance_cm == 0.0f);
  CHECK(measure_feet(input, input, LegJoints{}, right, contacts).foot_height_correlation == 0.0f);

  // The output itself: in step, nothing under the floor, same knees.
  FeetReport same = measure_feet(input, input, left, right, contacts);
  CHECK(same.mean_joint_distance_cm == Approx(0.0f).margin(1e-4));
  CHECK(same.foot_height_correlation == Approx(1.0f).margin(1e-4));
  CHECK(same.frames_under_output == same.frames_under_input);
  CHECK(same.lowest_toe_output_cm == same.lowest_toe_input_cm);
  CHECK(same.deepest_knee_output_deg == same.deepest_knee_input_deg);
  CHECK(same.deepest_knee_input_deg > 1.0f);

  // The body 30 cm lower in the second half, the left foot planted and sliding 1 cm a frame.
  Clip sunk = input;
  for (int f = 30; f < sunk.num_frames(); ++f) sunk.root_translations[f].y -= 0.3f;
  for (int f = 0; f < 60; ++f) contacts[static_cast<size_t>(f) * 4] = 1.0f;
  const FeetReport r = measure_feet(input, sunk, left, right, contacts);
  CHECK(r.floor_cm <= std::min(r.lowest_heel_input_cm, r.lowest_toe_input_cm));
  CHECK(r.frames_under_input == 0);
  CHECK(r.frames_under_output > 20);
  CHECK(r.frames_under_output <= 30);
  CHECK(r.lowest_heel_output_cm < r.lowest_heel_input_cm - 20.0f);
  CHECK(r.mean_joint_distance_cm == Approx(15.0f).margin(0.01));
  CHECK(r.slide_input_cm_s > 0.0f);
  // The slide is the foot lock's own measure (taken in the report's single pass), and the
  // held frames those with a planted contact.
  CHECK(r.slide_input_cm_s == 100.0f * mean_contact_slide_m_s(input, left, right, contacts));
  CHECK(r.slide_output_cm_s == 100.0f * mean_contact_slide_m_s(sunk, left, right, contacts));
  CHECK(r.held_frames == 60);
}

TEST_CASE("measure_feet: heights along a Z up, the body below its root, toe ends in the floor") {
  const test::Rig rig = test::build_rig(test::unreal_spec());  // Z up, IK joints under the root
  const Skeleton& s = rig.skeleton;
  const LegJoints left{s.find("thigh_l"), s.find("calf_l"), s.find("foot_l"), s.find("ball_l")};
  const LegJoints right{s.find("thigh_r"), s.find("calf_r"), s.find("foot_r"), s.find("ball_r")};
  REQUIRE(is_leg_chain(s, left));
  REQUIRE(is_leg_chain(s, right));
  const int pelvis = s.find("pelvis");
  REQUIRE(pelvis >= 0);
  const Clip input = test::walk_clip(rig, 20);
  std::vector<float> contacts(static_cast<size_t>(input.num_frames()) * 4, 0.0f);
  // The same body 30 cm lower along Z: under the floor along up, while along Y nothing moved.
  Clip sunk = input;
  for (glm::vec3& t : sunk.root_translations) t -= rig.up * 0.3f;
  const FeetReport z = measure_feet(input, sunk, left, right, contacts, 0, -1, rig.up, pelvis);
  CHECK(z.frames_under_input == 0);
  CHECK(z.frames_under_output == input.num_frames());
  CHECK(z.lowest_heel_output_cm == Approx(z.lowest_heel_input_cm - 30.0f).margin(0.01));
  CHECK(z.floor_cm < 15.0f);  // the foot's height above the ground, not a position along Y
  const FeetReport y = measure_feet(input, sunk, left, right, contacts);
  CHECK(y.lowest_heel_output_cm == Approx(y.lowest_heel_input_cm).margin(0.01));

  // A joint beside the body (an IK helper under the root) far below the feet: not counted
  // with the body's root given, counted without it.
  Clip helper = input;
  const int ik = s.find("ik_foot_l");
  REQUIRE(ik >= 0);
  helper.skeleton.rest_offsets[ik] -= rig.up * 0.5f;
  Clip helper_out = helper;
  const FeetReport body =
      measure_feet(helper, helper_out, left, right, contacts, 0, -1, rig.up, pelvis);
  CHECK(body.frames_under_input == 0);
  const FeetReport every = measure_feet(helper, helper_out, left, right, contacts, 0, -1, rig.up);
  CHECK(every.frames_under_input == input.num_frames());
}

TEST_CASE(
    "StylizePipeline: every rig convention's styled walk goes through neutral, feet held above "
    "the floor") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  LabelRequest elderly_walk;
  elderly_walk.style = stylizer->find_style("elderly");
  elderly_walk.content = stylizer->find_content("walk");
  for (const test::Convention& c : test::conventions()) {
    INFO(c.name);
    const test::Rig rig = test::build_rig(c.spec);
    auto run = [&](bool via) {
      PipelineSettings settings = settings_for(*stylizer, "feminine", 1.0f);
      settings.via_neutral = via;
      StylizePipeline pipeline(*stylizer);
      REQUIRE(pipeline.prepare(test::walk_clip(rig, 45), elderly_walk).ok());
      Result<Clip> out = pipeline.run(settings);
      REQUIRE(out.ok());
      CHECK(pipeline.went_via_neutral() == via);
      const FeetReport& feet = pipeline.feet_report();
      CHECK(feet.on_source_skeleton);
      CHECK(feet.frames_under_output == 0);
      CHECK(feet.lowest_heel_output_cm >= feet.floor_cm - 0.5f);
      return *out;
    };
    CHECK(test::max_joint_distance_m(run(true), run(false)) > 1e-3f);
  }
}

TEST_CASE(
    "StylizePipeline: every rig convention's walk is foot-locked on its own skeleton, its bones "
    "turned about themselves only as the style turns them") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model(), own_rest = load_model();
  StylizeOptions options = own_rest->options();
  options.canonical_rest = false;
  own_rest->set_options(options);
  const PipelineSettings settings = settings_for(*stylizer, "elderly", 1.0f);
  for (const test::Convention& c : test::conventions()) {
    INFO(c.name);
    const test::Rig rig = test::build_rig(c.spec);
    const Clip walk = test::walk_clip(rig, 45);
    StylizePipeline pipeline(*stylizer);
    REQUIRE(pipeline.prepare(walk, normal_walk(*stylizer)).ok());
    // Segmented thighs (Rigify), no toes (cgspeed, Perception Neuron), Z up (Reallusion,
    // Unreal): the legs are found on the rig itself.
    REQUIRE(pipeline.source_left_leg().valid());
    REQUIRE(pipeline.source_right_leg().valid());
    CHECK(glm::length(pipeline.source_up() - rig.up) < 1e-4f);
    Result<Clip> out = pipeline.run(settings);
    REQUIRE(out.ok());
    const FeetReport& feet = pipeline.feet_report();
    CHECK(feet.on_source_skeleton);
    CHECK(feet.frames_under_output == 0);
    CHECK(feet.slide_output_cm_s <= feet.slide_input_cm_s + 0.5f);
    CHECK(feet.lowest_heel_output_cm >= feet.floor_cm - 0.5f);
    // Through the model's own rest pose (bandai2's thighs lie half a turn from how its data
    // stands) the rig's thighs and shins came back turned about themselves by nearly half a
    // turn, its arms by a quarter: no joint moves, a skinned leg is wrung.
    const double twist = test::mean_bone_twist_deg(walk, *out);
    CHECK(twist >= 0.0);
    CHECK(twist < 20.0);
    StylizePipeline through_own_rest(*own_rest);
    REQUIRE(through_own_rest.prepare(walk, normal_walk(*own_rest)).ok());
    Result<Clip> wrung = through_own_rest.run(settings);
    REQUIRE(wrung.ok());
    CHECK(test::mean_bone_twist_deg(walk, *wrung) > twist + 20.0);
  }
}

TEST_CASE(
    "StylizePipeline: the knee limit and the own-stance limit are the foot lock's, on the source "
    "skeleton and not") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  const test::Rig rig = test::build_rig(test::conventions().front().spec);
  auto run = [&](bool lock, float knee, bool own_stance = false) {
    PipelineSettings settings = settings_for(*stylizer, "elderly", 1.0f);
    settings.foot_lock = lock;
    settings.min_knee_bend_deg = knee;
    settings.lock_own_stance = own_stance;
    StylizePipeline pipeline(*stylizer);
    REQUIRE(pipeline.prepare(test::walk_clip(rig, 45), normal_walk(*stylizer)).ok());
    REQUIRE(pipeline.source_left_leg().valid());
    Result<Clip> out = pipeline.run(settings);
    REQUIRE(out.ok());
    return *out;
  };
  // With the lock, keeping the knees bent at least 60 degrees moves the legs (the held feet's
  // 2-frame ramps reach them on this walk within 30); without it the limit is moot.
  CHECK(test::max_joint_distance_m(run(true, 0.0f), run(true, 60.0f)) > 1e-4f);
  CHECK(test::max_joint_distance_m(run(false, 0.0f), run(false, 60.0f)) == 0.0f);
  // Letting go where the output's own stance ends moves the legs with the lock, not without.
  CHECK(test::max_joint_distance_m(run(true, 30.0f, true), run(true, 30.0f)) > 1e-4f);
  CHECK(test::max_joint_distance_m(run(false, 30.0f, true), run(false, 30.0f)) == 0.0f);

  // The stylizer's own lock (Stylizer::stylize, what `eval` runs) takes both from its options
  // (the pipeline's runs above left the last one's there).
  StylizeOptions defaults = stylizer->options();
  defaults.lock_own_stance = false;
  stylizer->set_options(defaults);
  const int normal = stylizer->find_style("normal"), walk = stylizer->find_content("walk");
  REQUIRE(stylizer->prepare(test::walk_clip(rig, 45), normal, walk).ok());
  const StyleControl elderly{stylizer->find_style("elderly"), 1.0f, -1, 0.0f};
  auto model_clip = [&](float knee) {
    StylizeOptions options = stylizer->options();
    options.min_knee_bend_deg = knee;
    stylizer->set_options(options);
    REQUIRE(stylizer->stylize(elderly).ok());
    return stylizer->last_model_clip();
  };
  CHECK(test::max_joint_distance_m(model_clip(0.0f), model_clip(30.0f)) > 1e-4f);
  StylizeOptions options = stylizer->options();
  options.lock_own_stance = true;
  stylizer->set_options(options);
  const Clip let_go = model_clip(30.0f);
  options.lock_own_stance = false;
  stylizer->set_options(options);
  CHECK(test::max_joint_distance_m(let_go, model_clip(30.0f)) > 1e-4f);
}

TEST_CASE(
    "StylizePipeline: style to style goes through neutral, and the lock holds the first "
    "stage's steps") {
  // The tiny random model (network_fixture.h): its transfer to neutral steps otherwise than
  // its input, so the steps held tell which the lock was given.
  Result<std::unique_ptr<Stylizer>> loaded = Stylizer::load(test::tiny_model_path());
  REQUIRE(loaded.ok());
  Stylizer& stylizer = **loaded;  // elderly, normal (neutral), proud
  // Standing for a second (the feet planted), then walking on the spot.
  const Clip input = test::standing_then_stepping_fixture(60);
  LabelRequest elderly;
  elderly.style = stylizer.find_style("elderly");
  REQUIRE(elderly.style >= 0);
  elderly.content = 0;
  PipelineSettings settings = settings_for(stylizer, "proud", 1.0f);
  auto run = [&](bool via, FeetReport& feet) {
    settings.via_neutral = via;
    StylizePipeline pipeline(stylizer);
    REQUIRE(pipeline.prepare(input, elderly).ok());
    REQUIRE(pipeline.source_left_leg().valid());
    Result<Clip> out = pipeline.run(settings);
    REQUIRE(out.ok());
    CHECK(stylizer.goes_via_neutral(settings.curve.target) == via);
    CHECK(pipeline.went_via_neutral() == via);
    feet = pipeline.feet_report();
    return *out;
  };
  FeetReport via_feet, direct_feet;
  const Clip via = run(true, via_feet);
  const Clip direct = run(false, direct_feet);
  CHECK(test::max_joint_distance_m(via, direct) > 1e-3f);
  // The report measures the slide on the steps the lock was given: the input's (here its
  // feet stand still on them, and so do the held ones), or the first stage's (not the
  // input's: the input's feet move on them, the held ones hold their places).
  CHECK(direct_feet.slide_output_cm_s == Approx(direct_feet.slide_input_cm_s).margin(0.05));
  CHECK(std::abs(via_feet.slide_input_cm_s - direct_feet.slide_input_cm_s) > 1.0f);
  CHECK(via_feet.slide_input_cm_s > 10.0f);
  CHECK(via_feet.slide_output_cm_s < 0.1f * via_feet.slide_input_cm_s);
  StylizeOptions options = stylizer.options();
  options.via_neutral = true;  // the pipeline's last run set it off
  stylizer.set_options(options);
  REQUIRE(stylizer.prepare(input, elderly.style, elderly.content).ok());
  Result<std::vector<float>> first_stage = stylizer.lock_contacts(settings.curve);
  Result<std::vector<float>> own =
      stylizer.lock_contacts(settings_for(stylizer, "normal", 1.0f).curve);
  REQUIRE(first_stage.ok());
  REQUIRE(own.ok());
  CHECK(*first_stage != *own);
}

TEST_CASE(
    "StylizePipeline: a planted foot is held where the stylized foot lands, and with "
    "feet_follow_input it follows the input's foot") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  const test::Rig rig = test::build_rig(test::conventions().front().spec);
  const Clip walk = test::walk_clip(rig, 150);
  StylizePipeline pipeline(*stylizer);
  REQUIRE(pipeline.prepare(walk, normal_walk(*stylizer)).ok());
  const LegJoints legs[2] = {pipeline.source_left_leg(), pipeline.source_right_leg()};
  REQUIRE(legs[0].valid());
  REQUIRE(legs[1].valid());
  const std::vector<float>& contacts = pipeline.source_contacts();
  PipelineSettings settings = settings_for(*stylizer, "elderly", 1.0f);
  settings.follow_stride = false;    // the input's root path: its feet are in the body's reach
  settings.lock_own_stance = false;  // the whole of the input's contacts
  REQUIRE_FALSE(settings.feet_follow_input);
  Result<Clip> held = pipeline.run(settings);
  REQUIRE(held.ok());
  settings.feet_follow_input = true;
  Result<Clip> followed = pipeline.run(settings);
  REQUIRE(followed.ok());
  // Followed feet follow the input's whole contacts: the own-stance limit does not apply.
  settings.lock_own_stance = true;
  Result<Clip> followed_own_stance = pipeline.run(settings);
  REQUIRE(followed_own_stance.ok());
  CHECK(followed_own_stance->local_rotations == followed->local_rotations);
  settings.lock_own_stance = false;
  const int n = walk.num_joints(), frames = walk.num_frames();
  const std::vector<glm::vec3> in = world_positions_all_frames(walk);
  const std::vector<glm::vec3> out_held = world_positions_all_frames(*held);
  const std::vector<glm::vec3> out_followed = world_positions_all_frames(*followed);
  auto at = [n](const std::vector<glm::vec3>& p, int f, int j) {
    return p[static_cast<size_t>(f) * n + j];
  };
  // Over the frames a contact point is planted in and in the frame before: how far the held
  // point moves from frame to frame, how far each output's is from the input's.
  float held_step = 0.0f, held_off = 0.0f, followed_off = 0.0f;
  int planted = 0;
  for (int side = 0; side < 2; ++side) {
    const int points[2] = {legs[side].ankle,
                           legs[side].toe >= 0 ? legs[side].toe : legs[side].ankle};
    for (int c = 0; c < 2; ++c) {
      const int k = 2 * side + c, j = points[c];
      for (int f = 1; f < frames; ++f) {
        if (contacts[f * 4 + k] <= 0.5f || contacts[(f - 1) * 4 + k] <= 0.5f) continue;
        ++planted;
        held_step = std::max(held_step, glm::length(at(out_held, f, j) - at(out_held, f - 1, j)));
        held_off = std::max(held_off, glm::length(at(out_held, f, j) - at(in, f, j)));
        followed_off = std::max(followed_off, glm::length(at(out_followed, f, j) - at(in, f, j)));
      }
    }
  }
  INFO("planted point-frames " << planted << ", held step " << held_step << " m, held off "
                               << held_off << " m, followed off " << followed_off << " m");
  REQUIRE(planted >= 10);
  CHECK(held_step < 2e-3f);     // held still
  CHECK(held_off > 0.02f);      // where the stylized foot landed, not the input's
  CHECK(followed_off < 2e-3f);  // the input's foot
  // Holding moves the legs only: the body is where it is without the lock (following may
  // lower it where a followed foot is out of reach).
  settings.feet_follow_input = false;
  settings.foot_lock = false;
  Result<Clip> free = pipeline.run(settings);
  REQUIRE(free.ok());
  CHECK(held->root_translations == free->root_translations);
}

TEST_CASE("StylizePipeline: without legs on the input's skeleton the model-skeleton lock holds") {
  // The tiny random model; a map that swaps the left knee and ankle, so the input's left leg
  // is no chain and the lock runs on the model skeleton, with the same held steps as the
  // source lock: the input's, cut to the output's own stance when asked.
  Result<std::unique_ptr<Stylizer>> loaded = Stylizer::load(test::tiny_model_path());
  REQUIRE(loaded.ok());
  Stylizer& stylizer = **loaded;
  const Clip input = test::standing_then_stepping_fixture(60);
  JointMap swapped;
  swapped.model_to_source["LowerLeg_L"] = "Foot_L";
  swapped.model_to_source["Foot_L"] = "LowerLeg_L";
  LabelRequest neutral_walk;
  neutral_walk.style = stylizer.neutral_style();
  neutral_walk.content = 0;
  auto run = [&](bool lock, bool own_stance, FeetReport* feet) {
    // At alpha 0.5, where the random network's feet lift while the input's stand.
    PipelineSettings settings = settings_for(stylizer, "proud", 0.5f);
    settings.foot_lock = lock;
    settings.lock_own_stance = own_stance;
    StylizePipeline pipeline(stylizer);
    const Status prepared = pipeline.prepare(input, neutral_walk, &swapped);
    INFO(prepared.error());
    REQUIRE(prepared.ok());
    CHECK_FALSE(pipeline.source_left_leg().valid());
    Result<Clip> out = pipeline.run(settings);
    REQUIRE(out.ok());
    if (feet) *feet = pipeline.feet_report();
    return *out;
  };
  FeetReport feet;
  const Clip held = run(true, false, &feet);
  CHECK_FALSE(feet.on_source_skeleton);
  CHECK(test::max_joint_distance_m(held, run(false, false, nullptr)) > 1e-4f);
  CHECK(test::max_joint_distance_m(run(true, true, nullptr), held) > 1e-4f);
}

TEST_CASE("StylizePipeline: at alpha 0 every rig convention's walk is its input (input residual)") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  PipelineSettings settings = settings_for(*stylizer, "elderly", 0.0f);
  REQUIRE(settings.input_residual == InputResidual::kFade);
  float off_distance = 0.0f, fade_distance = 0.0f;
  for (const test::Convention& c : test::conventions()) {
    INFO(c.name);
    const test::Rig rig = test::build_rig(c.spec);
    StylizePipeline pipeline(*stylizer);
    REQUIRE(pipeline.prepare(test::walk_clip(rig, 45), normal_walk(*stylizer)).ok());
    settings.input_residual = InputResidual::kFade;
    settings.online = false;
    Result<Clip> whole = pipeline.run(settings);
    REQUIRE(whole.ok());
    const FeetReport fade = pipeline.feet_report();
    CHECK(fade.mean_joint_distance_cm < 1.0f);
    CHECK(fade.foot_height_correlation > 0.9f);
    fade_distance += fade.mean_joint_distance_cm;
    settings.online = true;
    Result<Clip> online = pipeline.run(settings);
    REQUIRE(online.ok());
    CHECK(test::max_joint_distance_m(*whole, *online) < 1e-3f);
    settings.online = false;
    settings.input_residual = InputResidual::kOff;
    REQUIRE(pipeline.run(settings).ok());
    off_distance += pipeline.feet_report().mean_joint_distance_cm;
  }
  // Without the residual alpha 0 is the network's reconstruction, further from the input.
  CHECK(off_distance > fade_distance + 1.0f);
}

TEST_CASE("StylizePipeline: the root walks at the stride's pace, the input's at alpha 0 or kept") {
  SKIP_WITHOUT_MODEL();
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  Result<Clip> walk =
      read_motion((test::shared_data() / "bandai2/val/dataset-2_walk_normal_008.bvh").string());
  REQUIRE(walk.ok());
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  REQUIRE(pipeline.prepare(*walk, {}).ok());
  // Elderly legs take shorter steps: the body travels less, its feet still planted.
  PipelineSettings settings = settings_for(*stylizer, "elderly", 1.0f);
  Result<Clip> slower = pipeline.run(settings);
  REQUIRE(slower.ok());
  const FeetReport follow = pipeline.feet_report();
  CHECK(follow.pace < 0.9f);
  CHECK(follow.pace > 0.5f);
  CHECK(follow.slide_output_cm_s <= follow.slide_input_cm_s + 0.5f);
  CHECK(follow.frames_under_output == 0);
  settings.follow_stride = false;
  Result<Clip> kept = pipeline.run(settings);
  REQUIRE(kept.ok());
  CHECK(pipeline.feet_report().pace == Approx(1.0f).margin(0.01f));
  // At alpha 0 the pace is the input's to the bit, followed or not.
  PipelineSettings zero = settings_for(*stylizer, "elderly", 0.0f);
  Result<Clip> followed_zero = pipeline.run(zero);
  zero.follow_stride = false;
  Result<Clip> kept_zero = pipeline.run(zero);
  REQUIRE(followed_zero.ok());
  REQUIRE(kept_zero.ok());
  CHECK(followed_zero->root_translations == kept_zero->root_translations);
  CHECK(followed_zero->local_rotations == kept_zero->local_rotations);
}

TEST_CASE("StylizePipeline: smoothing changes the output, online equals whole clip with it") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  REQUIRE(pipeline.prepare(walker(60, 30.0), {}).ok());
  PipelineSettings settings = settings_for(*stylizer, "feminine", 1.0f);
  Result<Clip> plain = pipeline.run(settings);
  settings.smooth_output = true;
  Result<Clip> whole = pipeline.run(settings);
  settings.online = true;
  Result<Clip> online = pipeline.run(settings);
  REQUIRE(plain.ok());
  REQUIRE(whole.ok());
  REQUIRE(online.ok());
  CHECK(test::max_joint_distance_m(*whole, *online) < 1e-3f);
  CHECK(test::max_joint_distance_m(*whole, *plain) > 1e-3f);
  // The first frame passes the filter as it is.
  CHECK(whole->rotations(0)[1] == plain->rotations(0)[1]);
}

TEST_CASE(
    "StylizePipeline: the data's pose is the default rest of a foreign rig, the model's own rest "
    "an option") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> by_default = load_model(), own_rest = load_model();
  REQUIRE(by_default->options().canonical_rest);
  StylizeOptions options = own_rest->options();
  options.canonical_rest = false;
  own_rest->set_options(options);
  const Clip input = walker(45, 30.0);
  const PipelineSettings settings = settings_for(*by_default, "elderly", 0.8f);
  StylizePipeline a_pipeline(*own_rest), c_pipeline(*by_default);
  REQUIRE(a_pipeline.prepare(input, {}).ok());
  REQUIRE(c_pipeline.prepare(input, {}).ok());
  Result<Clip> a = a_pipeline.run(settings), c = c_pipeline.run(settings);
  REQUIRE(a.ok());
  REQUIRE(c.ok());
  CHECK(c->validate().empty());
  CHECK(c->num_frames() == input.num_frames());
  CHECK(test::max_joint_distance_m(*a, *c) > 1e-3f);
  CHECK(canonical_pose(std::string("/no/such.model")).empty());
  const std::vector<glm::quat> pose = canonical_pose(model_for_tests());
  REQUIRE(static_cast<int>(pose.size()) == by_default->model_skeleton().num_joints());
  // A clip on the model's own joints keeps the model's rest (nothing to canonicalize). It
  // stands in the data's mean pose: with identity rotations the bandai2 rest lays the legs
  // along X, which the humanoid check rightly refuses.
  Clip own;
  own.name = "own";
  own.skeleton = by_default->model_skeleton();
  own.fps = 30.0;
  own.resize(40);
  const int own_joints = own.num_joints();
  for (int f = 0; f < 40; ++f) {
    own.root_translations[f] = glm::vec3(0, 0.9f, 0.02f * f);
    for (int j = 0; j < own_joints; ++j)
      own.local_rotations[static_cast<size_t>(f) * own_joints + j] = pose[j];
  }
  REQUIRE(a_pipeline.prepare(own, {}).ok());
  REQUIRE(c_pipeline.prepare(own, {}).ok());
  Result<Clip> d = a_pipeline.run(settings), e = c_pipeline.run(settings);
  REQUIRE(d.ok());
  REQUIRE(e.ok());
  CHECK(test::max_joint_distance_m(*d, *e) == 0.0f);
}

TEST_CASE(
    "StylizePipeline: a rig that walks the data's walk is seen in the data's conventions, at its "
    "own height") {
  // A walk in the data's conventions (the model's canonical pose, the legs swinging about the
  // data's hinge axes) put on each rig convention, its standing rest pose matched to the
  // data's (as a real rig's T-pose stands): the model sees the walk it was made from, to a
  // fraction of a degree per joint the rig has, and the rig gets back its own walk at alpha 0 (hips
  // and every joint where they were, not lowered by the model's foot height).
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  const Skeleton& model = stylizer->model_skeleton();
  const std::vector<glm::quat> pose = canonical_pose(model_for_tests());
  const std::vector<glm::vec3> axes =
      hinge_axes(stylizer->model().file().normalizer, model.num_joints());
  REQUIRE(static_cast<int>(pose.size()) == model.num_joints());
  Skeleton posed = model;
  posed.rest_rotations = pose;
  const int frames = 40;
  Clip data_walk;
  data_walk.name = "data walk";
  data_walk.skeleton = model;
  data_walk.fps = stylizer->fps();
  data_walk.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const float phase = 6.2831853f * static_cast<float>(f) / 30.0f;
    for (int j = 0; j < model.num_joints(); ++j) {
      glm::quat q = pose[j];
      // The knees and toes bend about their hinge axes, the thighs and arms swing a little.
      if (glm::length(axes[j]) > 0.5f) {
        q = glm::normalize(q * glm::angleAxis(0.25f * (1.0f + std::sin(phase)), axes[j]));
      } else if (j > 0) {
        q = glm::normalize(q * glm::angleAxis(0.15f * std::sin(phase + j), glm::vec3(0, 0, 1)));
      }
      data_walk.rotations(f)[j] = q;
    }
    data_walk.root_translations[f] = glm::vec3(0.0f, 0.9f, 0.03f * f);
  }
  const PipelineSettings still = settings_for(*stylizer, "elderly", 0.0f);
  for (const test::Convention& c : test::conventions()) {
    INFO(c.name);
    const test::Rig rig = test::build_rig(c.spec);
    const Clip own = test::walk_clip(rig, frames, data_walk.fps);
    Result<JointMap> map = match_joints(rig.skeleton, model);
    REQUIRE(map.ok());
    Result<Retargeter> onto_rig = Retargeter::create(rig.skeleton, posed, *map, &own);
    REQUIRE(onto_rig.ok());
    Result<Clip> rig_walk = onto_rig->to_source(data_walk, own);
    REQUIRE(rig_walk.ok());
    for (const bool own_rest : {false, true}) {
      INFO("the model's own rest: " << own_rest);
      StylizeOptions options = stylizer->options();
      options.canonical_rest = !own_rest;
      stylizer->set_options(options);
      StylizePipeline pipeline(*stylizer);
      REQUIRE(pipeline.prepare(*rig_walk, normal_walk(*stylizer)).ok());
      const Clip& seen = *pipeline.prepared_input()->model_clip;
      REQUIRE(seen.num_frames() == frames);
      // Joints the rig has, under a joint it has (not the ones synthesized for it: toes, a
      // neck, a spine, clavicles, nor those below them, turned relative to them).
      float worst_deg = 0.0f;
      for (int f = 0; f < frames; ++f) {
        for (int j = 1; j < model.num_joints(); ++j) {
          const Retargeter& r = pipeline.retargeter();
          if (r.source_of(j) < 0 || r.source_of(model.parents[j]) < 0) continue;
          const float d = std::abs(glm::dot(seen.rotations(f)[j], data_walk.rotations(f)[j]));
          worst_deg = std::max(worst_deg, glm::degrees(2.0f * std::acos(std::min(1.0f, d))));
        }
      }
      if (own_rest) {
        CHECK(worst_deg > 30.0f);  // the model's rest lies on its side: other conventions
        continue;
      }
      CHECK(worst_deg < 1.0f);
      PipelineSettings settings = still;
      settings.foot_lock = false;
      Result<Clip> back = pipeline.run(settings);
      REQUIRE(back.ok());
      CHECK(test::max_joint_distance_m(*rig_walk, *back) < 0.005f);
    }
  }
}

TEST_CASE("StylizePipeline: a held foot's leg is changed only near the foot's steps") {
  // Feet held where they land ramp in and out over 2 frames at 30 fps (kHeldBlendSeconds):
  // a leg the lock turns is within 2 frames of one of its foot's contacts, or lifted off the
  // floor. The 0.15 s ramps (5 frames) of followed feet reshaped most of each swing.
  SKIP_WITHOUT_MODEL();
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  Result<Clip> walk =
      read_motion((test::shared_data() / "bandai2/val/dataset-2_walk_normal_008.bvh").string());
  REQUIRE(walk.ok());
  REQUIRE(walk->fps == Approx(30.0));
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  REQUIRE(pipeline.prepare(*walk, {}).ok());
  PipelineSettings settings = settings_for(*stylizer, "elderly", 1.0f);
  Result<Clip> locked = pipeline.run(settings);
  REQUIRE(locked.ok());
  const int held = pipeline.feet_report().held_frames;
  settings.foot_lock = false;
  Result<Clip> free_feet = pipeline.run(settings);
  REQUIRE(free_feet.ok());
  const std::vector<float>& contacts = pipeline.source_contacts();
  const int frames = walk->num_frames();
  int changed = 0, far_changed = 0;
  for (int side = 0; side < 2; ++side) {
    const LegJoints& leg = side == 0 ? pipeline.source_left_leg() : pipeline.source_right_leg();
    for (int f = 0; f < frames; ++f) {
      if (locked->rotations(f)[leg.knee] == free_feet->rotations(f)[leg.knee]) continue;
      ++changed;
      bool near = false;
      for (int g = std::max(0, f - 2); g <= std::min(frames - 1, f + 2) && !near; ++g) {
        near = contacts[g * 4 + 2 * side] > 0.5f || contacts[g * 4 + 2 * side + 1] > 0.5f;
      }
      if (!near) ++far_changed;
    }
  }
  INFO("held " << held << ", knee frames changed " << changed << ", far from a step "
               << far_changed);
  CHECK(held > frames / 4);
  CHECK(changed > held / 2);
  CHECK(far_changed <= frames / 20);
}

TEST_CASE("StylizePipeline holds the CMU walk's stylized steps and keeps it above the floor") {
  // On CMU 131_01 the stylized feet never slow down enough for the contact detector, so the
  // let-go alone held 0 of 994 frames to active (the feet slid 73 cm/s unlocked); the fallback
  // of limit_to_own_stance holds each step where the foot is lowest. Active and youthful put
  // both feet under the floor in 16 and 7 frames before the body was raised to it.
  SKIP_WITHOUT_MODEL();
  SKIP_WITHOUT_SHARED_DATA("interchange");
  Result<Clip> input = read_motion((test::shared_data() / "interchange/131_01.bvh").string());
  REQUIRE(input);
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  REQUIRE(pipeline.prepare(*input, {}).ok());
  for (const char* style : {"active", "youthful"}) {
    INFO(style);
    REQUIRE(pipeline.run(settings_for(*stylizer, style, 1.0f)).ok());
    const FeetReport& r = pipeline.feet_report();
    CHECK(r.held_frames > input->num_frames() / 3);
    CHECK(r.slide_output_cm_s < r.slide_input_cm_s);
    CHECK(r.frames_under_output == 0);
  }
}

TEST_CASE("The stylizer's own path holds the CMU walk's stylized steps as the pipeline does") {
  // Stylizer::stylize (eval --stylizer-path) passes the output's contact heights to the
  // let-go too: without them it held nothing of this walk to active, and the feet slid where
  // they were lowest.
  SKIP_WITHOUT_MODEL();
  SKIP_WITHOUT_SHARED_DATA("interchange");
  Result<Clip> input = read_motion((test::shared_data() / "interchange/131_01.bvh").string());
  REQUIRE(input);
  std::unique_ptr<Stylizer> stylizer = load_model();
  REQUIRE(stylizer->options().foot_lock);
  REQUIRE(stylizer->options().lock_own_stance);
  const LabelRequest labels = normal_walk(*stylizer);
  REQUIRE(stylizer->prepare(*input, labels.style, labels.content).ok());
  StyleControl control;
  control.style_a = stylizer->find_style("active");
  control.alpha = 1.0f;
  REQUIRE(stylizer->stylize(control).ok());
  const Clip& out = stylizer->last_model_clip();
  // Frames where a heel or a toe stands still (under 2 cm/s): held by the lock (155 of 996
  // point-frames at 30 fps; without the heights, 0).
  const Skeleton& skeleton = out.skeleton;
  const std::vector<glm::vec3> w = world_positions_all_frames(out);
  const int n = out.num_joints();
  int still = 0;
  for (const char* name : {"Foot_L", "Toes_L", "Foot_R", "Toes_R"}) {
    const int j = skeleton.find(name);
    REQUIRE(j >= 0);
    for (int f = 1; f < out.num_frames(); ++f) {
      still += glm::length(w[f * n + j] - w[(f - 1) * n + j]) * out.fps < 0.02f ? 1 : 0;
    }
  }
  INFO("heel and toe frames standing still: " << still << " of " << 4 * out.num_frames());
  CHECK(still > out.num_frames() / 3);
}

TEST_CASE("StylizePipeline with the committed label detector on other tools' neutral walks") {
  // Issue 13 item 4: on the interchange neutral walks (Xia, CMU, m21, CesiumMan; their names
  // are not read) the detector asserts no wrong label above 80% confidence: a label it gets
  // wrong is at most a guess, and the input stays a normal walk. Prints, per walk, how far the
  // elderly result with the detected labels is from the one with the given labels (normal,
  // walk), and how far it would be had the guesses been used.
  SKIP_WITHOUT_MODEL();
  SKIP_WITHOUT_SHARED_DATA("interchange");
  std::unique_ptr<Stylizer> stylizer = load_model();
  const Stylizer& s = *stylizer;
  Result<LabelDetector> detector = load_label_detector(label_detector_path(model_for_tests()));
  REQUIRE(detector);
  StylizePipeline detected(*stylizer, *detector);
  StylizePipeline given(*stylizer);
  const PipelineSettings settings = settings_for(s, "elderly", 1.0f);
  auto mean_distance_cm = [](const Clip& a, const Clip& b) {
    REQUIRE(a.num_frames() == b.num_frames());
    const std::vector<glm::vec3> pa = world_positions_all_frames(a);
    const std::vector<glm::vec3> pb = world_positions_all_frames(b);
    REQUIRE(pa.size() == pb.size());
    double sum = 0.0;
    for (size_t i = 0; i < pa.size(); ++i) sum += glm::length(pa[i] - pb[i]);
    return 100.0 * sum / static_cast<double>(pa.size());
  };
  for (const char* name : {"neutral_01_000.bvh", "131_01.bvh", "m21_walk.bvh", "CesiumMan.gltf"}) {
    INFO(name);
    Result<Clip> input = read_motion((test::shared_data() / "interchange" / name).string());
    REQUIRE(input);
    REQUIRE(detected.prepare(*input, {}).ok());
    const InputLabels& l = detected.labels();
    CHECK(l.detector_error.empty());
    CHECK_FALSE(l.detected.style.empty());
    // Every label used is right; a wrong one was only a guess.
    CHECK(s.styles()[static_cast<size_t>(l.style)] == "normal");
    CHECK(s.contents()[static_cast<size_t>(l.content)] == "walk");
    if (l.detected.style != "normal") CHECK(l.detected.style_uncertain);
    if (l.detected.content != "walk") CHECK(l.detected.content_uncertain);
    if (l.style_source == LabelSource::kDetected) CHECK(l.detected.style == "normal");
    if (l.content_source == LabelSource::kDetected) CHECK(l.detected.content == "walk");
    REQUIRE(detected.run(settings).ok());
    const Clip with_detected = detected.model_result();
    LabelRequest normal_walk{s.neutral_style(), s.find_content("walk"), ""};
    REQUIRE(given.prepare(*input, normal_walk).ok());
    REQUIRE(given.run(settings).ok());
    const double change_cm = mean_distance_cm(with_detected, given.model_result());
    CHECK(change_cm == 0.0);  // the labels used are the given ones
    // Had the guesses been taken:
    LabelRequest guessed{std::max(0, s.find_style(l.detected.style)),
                         std::max(0, s.find_content(l.detected.content)), ""};
    REQUIRE(given.prepare(*input, guessed).ok());
    REQUIRE(given.run(settings).ok());
    const double guess_cm = mean_distance_cm(given.model_result(), with_detected);
    std::printf(
        "%s: detected style %s %.0f%%%s, content %s %.0f%%%s (%s); elderly result with the "
        "detected vs the given labels: %.2f cm mean joint distance; with the guesses: %.2f cm\n",
        name, l.detected.style.c_str(), 100.0 * l.detected.style_share,
        l.detected.style_uncertain ? " (guess)" : "", l.detected.content.c_str(),
        100.0 * l.detected.content_share, l.detected.content_uncertain ? " (guess)" : "",
        l.detected.uncertain_reason.c_str(), change_cm, guess_cm);
  }
}

// ---- Progress and cancel (job_progress.h) -------------------------------------------------

namespace {

// Records every report and checks that they rise; cancels once `cancel_at` units are done.
struct Watcher {
  JobProgress job;
  std::vector<int64_t> seen;
  int64_t cancel_at = -1;
  Watcher() {
    job.on_report = [this](int64_t done) {
      seen.push_back(done);
      if (cancel_at >= 0 && done >= cancel_at) job.cancel();
    };
  }
  bool rising() const {
    for (size_t i = 1; i < seen.size(); ++i)
      if (seen[i] <= seen[i - 1]) return false;
    return true;
  }
};

bool same_motion(const Clip& a, const Clip& b) {
  return a.local_rotations == b.local_rotations && a.root_translations == b.root_translations;
}

}  // namespace

TEST_CASE(
    "StylizePipeline: progress rises to prepare_units + run_units, the same clip as without") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  Result<LabelDetector> detector = load_label_detector(label_detector_path(model_for_tests()));
  const Clip input = walker(400, 60.0);  // 200 model frames
  const int n = input.num_frames();
  for (const bool uncached : {false, true}) {
    StylizeOptions options = stylizer->options();
    options.cache_branches = !uncached;
    stylizer->set_options(options);
    for (const bool with_detector : {false, true}) {
      if (with_detector && !detector.ok()) continue;
      StylizePipeline pipeline(*stylizer, with_detector ? *detector : LabelDetector{});
      for (const bool online : {false, true}) {
        INFO("uncached " << uncached << ", detector " << with_detector << ", online " << online);
        PipelineSettings settings = settings_for(*stylizer, "elderly", 0.8f);
        settings.online = online;
        REQUIRE(pipeline.prepare(input, {}).ok());
        Result<Clip> plain = pipeline.run(settings);
        REQUIRE(plain.ok());

        Watcher w;
        w.job.add_total(StylizePipeline::prepare_units(n) + StylizePipeline::run_units(n));
        REQUIRE(pipeline.prepare(input, {}, nullptr, &w.job).ok());
        CHECK(w.job.done() == StylizePipeline::prepare_units(n));
        Result<Clip> watched = pipeline.run(settings, &w.job);
        REQUIRE(watched.ok());
        CHECK(w.job.done() == w.job.total());
        CHECK(w.job.fraction() == 1.0);
        CHECK(w.seen.size() > 20);  // frame by frame, not a jump per step
        CHECK(w.rising());
        CHECK(same_motion(*watched, *plain));
      }
    }
  }
}

TEST_CASE(
    "StylizePipeline: cancelled at unit k, prepare and run stop before the end and keep nothing") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  const Clip input = walker(600, 30.0);
  const int n = input.num_frames();
  const PipelineSettings settings = settings_for(*stylizer, "exhausted", 1.0f);

  // In prepare's encoder and branches: cancelled, nothing prepared.
  {
    Watcher w;
    w.cancel_at = StylizePipeline::prepare_units(n) * 3 / 4;
    Status s = pipeline.prepare(input, {}, nullptr, &w.job);
    REQUIRE_FALSE(s.ok());
    CHECK(is_cancelled(s));
    CHECK(w.job.done() < StylizePipeline::prepare_units(n));
    CHECK(w.rising());
    CHECK_FALSE(pipeline.prepared());
    CHECK_FALSE(pipeline.run(settings).ok());
  }

  REQUIRE(pipeline.prepare(input, {}).ok());
  Result<Clip> plain = pipeline.run(settings);
  REQUIRE(plain.ok());
  const Clip model_before = pipeline.model_result();
  const FeetReport feet_before = pipeline.feet_report();
  // In the decode (whole clip and online), in the foot lock, and at the very first check.
  struct Case {
    const char* where;
    bool online;
    int64_t at;
  };
  for (const Case c : {Case{"decode", false, n / 3}, Case{"online decode", true, n / 3},
                       Case{"foot lock", false, n + n / 2}, Case{"start", true, 0}}) {
    INFO(c.where);
    PipelineSettings s = settings;
    s.online = c.online;
    Watcher w;
    w.cancel_at = c.at;
    w.job.add_total(StylizePipeline::run_units(n));
    if (c.at == 0) w.job.cancel();
    Result<Clip> out = pipeline.run(s, &w.job);
    REQUIRE_FALSE(out.ok());
    CHECK(is_cancelled(out));
    CHECK(out.error() == kCancelledMessage);
    // Stopped within a few dozen frames of the cancel, well before the end.
    CHECK(w.job.done() <= c.at + 2 * ProgressSteps::kCheckEvery);
    CHECK(w.job.done() < w.job.total());
    CHECK(w.rising());
    CHECK(same_motion(pipeline.model_result(), model_before));
    CHECK(pipeline.feet_report().slide_output_cm_s == feet_before.slide_output_cm_s);
  }
  // Still prepared, and the next run is the first one's.
  REQUIRE(pipeline.prepared());
  Result<Clip> again = pipeline.run(settings);
  REQUIRE(again.ok());
  CHECK(same_motion(*again, *plain));
}

TEST_CASE("A take's export (prepare, run, write) cancelled in the write makes no file") {
  SKIP_WITHOUT_MODEL();
  std::unique_ptr<Stylizer> stylizer = load_model();
  StylizePipeline pipeline(*stylizer);
  const Clip input = walker(900, 30.0);
  const int n = input.num_frames();
  const PipelineSettings settings = settings_for(*stylizer, "youthful", 1.0f);
  const std::filesystem::path dir = test::temp_dir("pipeline-export-cancel");
  const std::string path = (dir / "walker.bvh").string();
  auto export_take = [&](JobProgress& job) -> Status {
    job.add_total(StylizePipeline::export_units(n));
    if (Status s = pipeline.prepare(input, {}, nullptr, &job); !s) return s;
    Result<Clip> out = pipeline.run(settings, &job);
    if (!out) return Error{out.error()};
    return write_motion(*out, path, &job);
  };
  // Cancelled two thirds into the write (the last export_units - run - prepare units).
  Watcher stopped;
  stopped.cancel_at = StylizePipeline::prepare_units(n) + StylizePipeline::run_units(n) + 2 * n / 3;
  Status s = export_take(stopped.job);
  CHECK(is_cancelled(s));
  CHECK(stopped.job.done() < stopped.job.total());
  CHECK(stopped.rising());
  CHECK(test::file_names(dir).empty());
  // Not cancelled: every unit, and the file.
  Watcher whole;
  REQUIRE(export_take(whole.job).ok());
  CHECK(whole.job.done() == StylizePipeline::export_units(n));
  CHECK(whole.rising());
  CHECK(test::file_names(dir) == std::vector<std::string>{"walker.bvh"});
}
