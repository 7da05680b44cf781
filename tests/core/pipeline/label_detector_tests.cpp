// The runtime label detector: the committed motion judges (assets/models/motion_judges.txt,
// trained on bandai2 train/) read through the pipeline's LabelDetector, on real takes (skipped
// without the shared data) and on a clip unlike any of them.
#include "core/pipeline/label_detector.h"

#include <filesystem>
#include <fstream>
#include <random>

#include <catch2/catch.hpp>

#include "core/io/motion_file.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

using namespace styleerd;

namespace {

std::string committed_detector() {
  return (test::source_dir() / "assets/models" / kLabelDetectorFileName).string();
}

LabelDetector load_committed() {
  Result<LabelDetector> d = load_label_detector(committed_detector());
  REQUIRE(d);
  return std::move(d).value();
}

Clip bandai_take(const std::string& name) {
  Result<Clip> clip = read_motion((test::shared_data() / "bandai2/val" / name).string());
  REQUIRE(clip);
  Result<Clip> model = to_model_skeleton(*clip);
  REQUIRE(model);
  return std::move(model).value();
}

}  // namespace

TEST_CASE("Label detector: its file beside the model, and files it cannot read",
          "[label_detector]") {
  CHECK(label_detector_path("/models/m.model") == "/models/motion_judges.txt");
  const auto dir = test::temp_dir("label-detector");
  Result<LabelDetector> missing = load_label_detector((dir / "none.txt").string());
  REQUIRE_FALSE(missing);
  CHECK_THAT(missing.error(), Catch::Contains("none.txt"));
  const std::string bad = (dir / "bad.txt").string();
  std::ofstream(bad) << "styleerd-motion-judges 1\njoints 2 Hips Spine\n";
  Result<LabelDetector> broken = load_label_detector(bad);
  REQUIRE_FALSE(broken);
  CHECK_THAT(broken.error(), Catch::StartsWith(bad + ":2: ") &&
                                 Catch::Contains("the skeleton has no joint 'Chest'"));
}

TEST_CASE("Label detector: the committed judges say a tumbling clip is a guess",
          "[label_detector]") {
  const LabelDetector detect = load_committed();
  Clip odd = test::walking_fixture(90);
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (glm::quat& q : odd.local_rotations)
    q = glm::normalize(glm::quat(1.0f + n(rng), n(rng), n(rng), n(rng)));
  Result<LabelReading> r = detect(odd);
  REQUIRE(r);
  CHECK(r->windows >= 1);
  CHECK(r->style_uncertain);
  CHECK(r->content_uncertain);
  CHECK_THAT(r->uncertain_reason, Catch::Contains("unlike the training data"));
  CHECK_FALSE(r->style.empty());
  // Too short to read.
  Result<LabelReading> short_clip = detect(test::walking_fixture(5));
  REQUIRE_FALSE(short_clip);
  CHECK_THAT(short_clip.error(), Catch::Contains("at least 10"));
}

TEST_CASE("Label detector: the committed judges read real held-out takes", "[label_detector]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/val");
  const LabelDetector detect = load_committed();
  for (const char* name : {"dataset-2_walk_normal_008.bvh", "dataset-2_run_elderly_008.bvh",
                           "dataset-2_wave-left-hand_feminine_008.bvh"}) {
    INFO(name);
    const std::string stem = name;
    Result<LabelReading> r = detect(bandai_take(name));
    REQUIRE(r);
    CHECK_FALSE(r->style_uncertain);
    CHECK_FALSE(r->content_uncertain);
    CHECK(r->uncertain_reason.empty());
    CHECK(stem.find("_" + r->content + "_") != std::string::npos);
    CHECK(stem.find("_" + r->style + "_") != std::string::npos);
    CHECK(r->style_share > 0.8);
    CHECK(r->style_share <= 1.0);
  }
}
