// The editor's stylize settings and its export path, without a window, against the real
// `styleerd stylize`: the same settings give byte-identical files (issue: one pipeline for the
// CLI and the editor). Cases that stylize need the default model (or $STYLEERD_MODEL) and skip
// with a message without it.
#include "app/studio/stylize_settings.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/motion_file.h"
#include "tests/app/cli/run_cli.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/test_paths.h"

using namespace styleerd;
using namespace styleerd::studio;

namespace {

std::string model_for_tests() {
  if (const char* env = std::getenv("STYLEERD_MODEL"); env && *env) return env;
  return (styleerd::test::source_dir() / "assets/models/styleerd_default.model").string();
}

int index_of(const std::vector<std::string>& names, const std::string& name) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  FAIL("no '" << name << "' in the vocabulary");
  return -1;
}

// The editor's export of the current settings: the worker's prepare and run, then Export.
std::string editor_export(Stylizer& stylizer, const std::string& input_path, const StyleSettings& s,
                          bool labels_given, const std::string& out) {
  Result<Clip> input = read_motion(input_path);
  REQUIRE(input.ok());
  StylizePipeline pipeline(stylizer);
  REQUIRE(pipeline.prepare(*input, label_request(s, labels_given, labels_given, input_path)).ok());
  Result<Clip> result = pipeline.run(pipeline_settings(s));
  REQUIRE(result.ok());
  REQUIRE(write_motion(*result, out).ok());
  return test::file_bytes(out);
}

}  // namespace

TEST_CASE("Editor stylize settings: the curve, the mode and the labels the user gave") {
  StyleSettings s;
  s.style_a = 2;
  s.alpha = 0.4f;
  s.style_b = -1;
  s.mix = 0.7f;
  s.input_style = 1;
  s.content = 3;
  // No mix without a second style; one key from the slider while the curve is off.
  PipelineSettings p = pipeline_settings(s);
  CHECK(p.curve.target.style_a == 2);
  CHECK(p.curve.target.mix == 0.0f);
  REQUIRE(p.curve.keys.size() == 1);
  CHECK(p.curve.alpha_at(5.0) == 0.4f);
  CHECK_FALSE(p.online);
  CHECK(p.foot_lock);
  CHECK(p.follow_stride);
  CHECK_FALSE(p.smooth_output);
  CHECK(p.input_residual == StylizeOptions{}.input_residual);
  CHECK(p.via_neutral);
  CHECK(p.lock_own_stance);
  CHECK_FALSE(p.feet_follow_input);
  // Curve keys only when the curve is on and has keys.
  s.curve_keys = {{0.0, 0.0f}, {2.0, 1.0f}};
  CHECK(pipeline_settings(s).curve.alpha_at(1.0) == 0.4f);
  s.use_curve = true;
  CHECK(pipeline_settings(s).curve.alpha_at(1.0) == Approx(0.5f));
  s.style_b = 0;
  s.online = true;
  s.foot_lock = false;
  s.follow_stride = false;
  s.smooth_output = true;
  s.input_residual = InputResidual::kOff;
  s.via_neutral = false;
  s.lock_own_stance = false;
  s.feet_follow_input = true;
  p = pipeline_settings(s);
  CHECK_FALSE(p.via_neutral);
  CHECK_FALSE(p.lock_own_stance);
  CHECK(p.feet_follow_input);
  CHECK_FALSE(p.follow_stride);
  CHECK(p.smooth_output);
  CHECK(p.input_residual == InputResidual::kOff);
  CHECK(p.curve.target.style_b == 0);
  CHECK(p.curve.target.mix == 0.7f);
  CHECK(p.online);
  CHECK_FALSE(p.foot_lock);
  // Labels not given are left to the pipeline.
  LabelRequest r = label_request(s, false, true, "a/b.bvh");
  CHECK(r.style == -1);
  CHECK(r.content == 3);
  CHECK(r.file_name == "a/b.bvh");
  r = label_request(s, true, false, "");
  CHECK(r.style == 1);
  CHECK(r.content == -1);
}

TEST_CASE("Editor exports equal styleerd stylize byte for byte, 120 fps input included") {
  if (!std::filesystem::is_regular_file(model_for_tests())) {
    WARN("skipped: no model at '" << model_for_tests() << "' (set STYLEERD_MODEL)");
    return;
  }
  Result<std::unique_ptr<Stylizer>> loaded = Stylizer::load(model_for_tests());
  REQUIRE(loaded.ok());
  Stylizer& stylizer = **loaded;
  const auto dir = test::temp_dir("studio-export-equality");
  StyleSettings base;
  base.styles = stylizer.styles();
  base.contents = stylizer.contents();

  SECTION("120 fps BVH, given labels, an alpha curve, whole clip") {
    Clip clip = test::swinging_clip(test::cmu_like_skeleton(), 327, 120.0);
    clip.name = "walker120";
    const std::string in = (dir / "walker120.bvh").string();
    REQUIRE(write_motion(clip, in).ok());
    const std::string curve = (dir / "curve.txt").string();
    std::ofstream(curve) << "0 0\n1.5 1\n";
    const std::string cli_out = (dir / "cli.bvh").string();
    auto run = test::run_styleerd({"stylize", in, "-o", cli_out, "--style", "elderly",
                                   "--alpha-curve", curve, "--input-style", "normal", "--content",
                                   "walk", "--model", model_for_tests()});
    REQUIRE(run.exit_code == 0);
    StyleSettings s = base;
    s.style_a = index_of(s.styles, "elderly");
    s.input_style = index_of(s.styles, "normal");
    s.content = index_of(s.contents, "walk");
    s.use_curve = true;
    s.curve_keys = {{0.0, 0.0f}, {1.5, 1.0f}};
    const std::string editor = editor_export(stylizer, in, s, true, (dir / "ed.bvh").string());
    CHECK(editor == test::file_bytes(cli_out));
    Result<Clip> back = read_motion(cli_out);
    REQUIRE(back.ok());
    CHECK(back->num_frames() == 327);
    CHECK(back->fps == Approx(120.0));
  }
  SECTION("24 fps GLB, labels from the file name, a mix, online, foot lock off") {
    Clip clip = test::swinging_clip(test::gltf_like_skeleton(), 65, 24.0);
    clip.name = "mover";
    const std::string in = (dir / "dataset-2_walk_normal_001.glb").string();
    REQUIRE(write_motion(clip, in).ok());
    const std::string cli_out = (dir / "cli.glb").string();
    auto run = test::run_styleerd({"stylize", in, "-o", cli_out, "--style", "active", "--alpha",
                                   "0.6", "--mix", "feminine:0.25", "--online", "--no-foot-lock",
                                   "--model", model_for_tests()});
    REQUIRE(run.exit_code == 0);
    StyleSettings s = base;
    s.style_a = index_of(s.styles, "active");
    s.alpha = 0.6f;
    s.style_b = index_of(s.styles, "feminine");
    s.mix = 0.25f;
    s.online = true;
    s.foot_lock = false;
    const std::string editor = editor_export(stylizer, in, s, false, (dir / "ed.glb").string());
    CHECK(editor == test::file_bytes(cli_out));
    Result<Clip> back = read_motion(cli_out);
    REQUIRE(back.ok());
    CHECK(back->num_frames() == 65);
    CHECK(back->fps == Approx(24.0));
  }
}
