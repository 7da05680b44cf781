#include "app/studio/settings.h"

#include <filesystem>

#include <catch2/catch.hpp>

#include "app/studio/playback.h"
#include "tests/test_paths.h"

using namespace styleerd;
using namespace styleerd::studio;

TEST_CASE("Settings reject bad JSON and wrong types, naming the file", "[settings]") {
  Result<Settings> broken = Settings::parse("{ not json", "settings.json");
  REQUIRE_FALSE(broken.ok());
  CHECK(broken.error().find("settings.json") != std::string::npos);
  CHECK_FALSE(Settings::parse("[1, 2]", "s.json").ok());
  Result<Settings> wrong = Settings::parse(R"({"recent_files": 3})", "s.json");
  REQUIRE_FALSE(wrong.ok());
  CHECK(wrong.error().find("recent_files") != std::string::npos);
  Result<Settings> missing = Settings::load("/nonexistent/folder/settings.json");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().find("/nonexistent/folder/settings.json") != std::string::npos);
}

TEST_CASE("Settings keep defaults for missing keys and clamp sizes", "[settings]") {
  Result<Settings> s = Settings::parse(R"({"window_width": 10, "unknown": true})", "s.json");
  REQUIRE(s.ok());
  CHECK(s->window_width == 640);
  CHECK(s->window_height == 800);
  CHECK(s->follow_root);
}

TEST_CASE("Settings round-trip through a file and keep recent files in order", "[settings]") {
  Settings s;
  s.reference_folder = "/data/refs";
  for (int i = 0; i < 12; ++i) s.add_recent("/clips/" + std::to_string(i) + ".bvh");
  s.add_recent("/clips/5.bvh");  // moves to the front, once
  REQUIRE(s.recent_files.size() == Settings::kMaxRecentFiles);
  CHECK(s.recent_files[0] == "/clips/5.bvh");
  CHECK(s.recent_files[1] == "/clips/11.bvh");
  CHECK(std::count(s.recent_files.begin(), s.recent_files.end(), "/clips/5.bvh") == 1);
  s.side_panel_width = 400.0f;
  s.overlay = true;

  const std::filesystem::path dir = test::temp_dir("studio-settings") / "nested";
  const std::string path = (dir / "settings.json").string();
  REQUIRE(s.save(path).ok());
  Result<Settings> back = Settings::load(path);
  REQUIRE(back.ok());
  CHECK(back->reference_folder == "/data/refs");
  CHECK(back->recent_files == s.recent_files);
  CHECK(back->side_panel_width == 400.0f);
  CHECK(back->overlay);
}

TEST_CASE("Settings keep the session's look and clamp it to usable values", "[settings]") {
  Settings s;
  s.style_a = "elderly";
  s.style_b = "childish";
  s.alpha = 0.4f;
  s.mix = 0.25f;
  s.speed = 0.5f;
  s.body_display = "mesh+bones";
  s.camera_yaw_rad = 1.0f;
  s.camera_pitch_rad = 0.3f;
  s.camera_zoom = 2.0f;
  Result<Settings> back = Settings::parse(s.to_json(), "s.json");
  REQUIRE(back.ok());
  CHECK(back->style_a == "elderly");
  CHECK(back->style_b == "childish");
  CHECK(back->alpha == 0.4f);
  CHECK(back->mix == 0.25f);
  CHECK(back->speed == 0.5f);
  CHECK(back->body_display == "mesh+bones");
  CHECK(back->camera_yaw_rad == 1.0f);
  CHECK(back->camera_pitch_rad == 0.3f);
  CHECK(back->camera_zoom == 2.0f);

  Result<Settings> wild = Settings::parse(
      R"({"alpha": 7, "mix": -1, "speed": 0, "camera_pitch_rad": 9, "camera_zoom": 1e9,
          "body_display": "wireframe"})",
      "s.json");
  REQUIRE(wild.ok());
  CHECK(wild->alpha == 1.0f);
  CHECK(wild->mix == 0.0f);
  CHECK(wild->speed == Playback::kMinSpeed);
  CHECK(wild->camera_pitch_rad == 1.5f);
  CHECK(wild->camera_zoom == 20.0f);
  CHECK(wild->body_display == "mesh");
  Result<Settings> typed = Settings::parse(R"({"alpha": "high"})", "s.json");
  REQUIRE_FALSE(typed.ok());
  CHECK(typed.error().find("alpha") != std::string::npos);
}

TEST_CASE("Settings keep the taught model and its styles' clips", "[settings]") {
  Settings s;
  s.model_path = "/models/base_angry.model";
  s.taught_clips["/models/base_angry.model"]["angry"] = {"/clips/a 1.bvh", "/clips/a2.glb"};
  const std::string path = (test::temp_dir("studio-settings-taught") / "settings.json").string();
  REQUIRE(s.save(path).ok());
  Result<Settings> back = Settings::load(path);
  REQUIRE(back.ok());
  CHECK(back->model_path == "/models/base_angry.model");
  CHECK(back->taught_clips == s.taught_clips);
  Result<Settings> wrong = Settings::parse(R"({"taught_clips": {"m": ["a"]}})", "s.json");
  REQUIRE_FALSE(wrong.ok());
  CHECK(wrong.error() == "s.json: setting 'taught_clips' has the wrong type");
}
