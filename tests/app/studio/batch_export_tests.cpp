// Export all without a window: every take written with its own settings (the same bytes as
// `styleerd stylize` with those settings), refusals before any work, a take that cannot be
// stylized reported while the others are written, and a cancel leaving no partial file.
// Cases that stylize need the default model (or $STYLEERD_MODEL) and skip without it.
#include "app/studio/batch_export.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "app/studio/stylize_settings.h"
#include "core/io/joint_map_file.h"
#include "core/io/motion_file.h"
#include "tests/app/cli/run_cli.h"
#include "tests/app/cli/test_model.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/test_paths.h"

using namespace styleerd;
using namespace styleerd::studio;
namespace fs = std::filesystem;

namespace {

// Waits for the export's thread; fails the test after a minute.
std::vector<std::string> wait_for(BatchExport& e) {
  std::vector<std::string> lines;
  const auto t0 = std::chrono::steady_clock::now();
  while (e.progress().running) {
    REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  e.join();
  for (std::string& l : e.messages()) lines.push_back(std::move(l));
  return lines;
}

int index_of(const std::vector<std::string>& names, const std::string& name) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  FAIL("no '" << name << "' in the vocabulary");
  return -1;
}

// A take of `frames` frames of the swinging walk, stylized to style index 1.
ExportTake swinging_take(const std::string& name, int frames) {
  StyleSettings s;
  s.style_a = 1;
  ExportTake t;
  t.clip = test::swinging_clip(test::cmu_like_skeleton(), frames);
  t.name = name;
  t.extension = ".bvh";
  t.labels = label_request(s, false, false, t.name);
  t.settings = pipeline_settings(s);
  return t;
}

}  // namespace

TEST_CASE("BatchExport: refusals before any work") {
  SKIP_WITHOUT_MODEL();
  Result<std::shared_ptr<const StylizerModel>> model = StylizerModel::load(test::model_for_tests());
  REQUIRE(model);
  const fs::path dir = test::temp_dir("studio-export-all-refusals");
  BatchExport e;
  CHECK_THAT(e.start(nullptr, {}, {}, dir.string(), "", 1).error(), Catch::Contains("no model"));
  CHECK_THAT(e.start(*model, {}, {}, dir.string(), "", 1).error(), Catch::Contains("no take"));
  ExportTake a;
  a.clip = test::swinging_clip(test::cmu_like_skeleton(), 30);
  a.name = "walk";
  a.extension = ".bvh";
  ExportTake b = a;
  std::vector<ExportTake> same = {a, b};
  Status s = e.start(*model, {}, same, (dir / "out").string(), "", 1);
  REQUIRE_FALSE(s);
  CHECK_THAT(s.error(), Catch::Contains("would both write"));
  std::ofstream(dir / "file.bvh") << "x";
  s = e.start(*model, {}, {a}, (dir / "file.bvh").string(), "", 1);
  REQUIRE_FALSE(s);
  CHECK_THAT(s.error(), Catch::Contains("not a folder"));
  CHECK_FALSE(fs::exists(dir / "out"));
  CHECK_FALSE(e.progress().running);
}

TEST_CASE("BatchExport: each take with its own settings, as styleerd stylize writes it") {
  SKIP_WITHOUT_MODEL();
  Result<std::shared_ptr<const StylizerModel>> model = StylizerModel::load(test::model_for_tests());
  REQUIRE(model);
  Stylizer names(*model);
  const fs::path dir = test::temp_dir("studio-export-all");
  // Two takes from files, each with other settings, and one that cannot be stylized (a clip
  // with no humanoid in it).
  Clip walk = test::swinging_clip(test::cmu_like_skeleton(), 40);
  walk.name = "walk_a";
  const fs::path walk_path = dir / "walk_a.bvh";
  REQUIRE(write_motion(walk, walk_path.string()).ok());
  Clip mover = test::swinging_clip(test::gltf_like_skeleton(), 36, 24.0);
  mover.name = "mover";
  const fs::path mover_path = dir / "mover.glb";
  REQUIRE(write_motion(mover, mover_path.string()).ok());

  StyleSettings base;
  base.styles = names.styles();
  base.contents = names.contents();
  StyleSettings sa = base, sb = base;
  sa.style_a = index_of(base.styles, "elderly");
  sa.alpha = 0.6f;
  sa.input_style = index_of(base.styles, "normal");
  sa.content = index_of(base.contents, "walk");
  sb.style_a = index_of(base.styles, "youthful");
  sb.style_b = index_of(base.styles, "elderly");
  sb.mix = 0.3f;
  sb.foot_lock = false;
  std::vector<ExportTake> takes(3);
  takes[0] = {*read_motion(walk_path.string()),
              walk_path.string(),
              "walk_a",
              ".bvh",
              label_request(sa, true, true, walk_path.string()),
              pipeline_settings(sa),
              {}};
  takes[1] = {*read_motion(mover_path.string()),
              mover_path.string(),
              "mover",
              ".glb",
              label_request(sb, false, false, mover_path.string()),
              pipeline_settings(sb),
              {}};
  Clip stick;
  stick.name = "stick";
  stick.skeleton.add_joint("root", -1, glm::vec3(0.0f));
  stick.fps = 30.0;
  stick.resize(10);
  takes[2] = {
      stick, "", "stick", ".bvh", label_request(base, false, false, "stick"), pipeline_settings(sa),
      {}};

  BatchExport e;
  const fs::path out = dir / "out";
  REQUIRE(e.start(*model, {}, takes, out.string(), "", 2).ok());
  const std::vector<std::string> lines = wait_for(e);
  const BatchExport::Progress p = e.progress();
  CHECK(p.total == 3);
  CHECK(p.done == 3);
  CHECK(p.written == 2);
  CHECK(p.failed == 1);
  std::string all;
  for (const std::string& l : lines) all += l + "\n";
  INFO(all);
  CHECK_THAT(all, Catch::Contains("Export all: stick failed: ") &&
                      Catch::Contains("Export all: 2 written, 1 failed"));
  CHECK(test::file_names(out) == std::vector<std::string>{"mover.glb", "walk_a.bvh"});

  // The same settings through the CLI give the same bytes.
  const fs::path cli_a = dir / "cli_a.bvh", cli_b = dir / "cli_b.glb";
  auto run = test::run_styleerd({"stylize", walk_path.string(), "-o", cli_a.string(), "--style",
                                 "elderly", "--alpha", "0.6", "--input-style", "normal",
                                 "--content", "walk", "--model", test::model_for_tests()});
  REQUIRE(run.exit_code == 0);
  run = test::run_styleerd({"stylize", mover_path.string(), "-o", cli_b.string(), "--style",
                            "youthful", "--mix", "elderly:0.3", "--no-foot-lock", "--model",
                            test::model_for_tests()});
  REQUIRE(run.exit_code == 0);
  CHECK(test::file_bytes(out / "walk_a.bvh") == test::file_bytes(cli_a));
  CHECK(test::file_bytes(out / "mover.glb") == test::file_bytes(cli_b));
}

TEST_CASE("BatchExport: cancel stops inside a long take, writes no part of it, keeps the rest") {
  SKIP_WITHOUT_MODEL();
  Result<std::shared_ptr<const StylizerModel>> model = StylizerModel::load(test::model_for_tests());
  REQUIRE(model);
  const fs::path dir = test::temp_dir("studio-export-all-cancel");
  // A short take, a long one (minutes of motion) and one more after it.
  const std::vector<ExportTake> takes = {swinging_take("short", 200), swinging_take("long", 12000),
                                         swinging_take("after", 200)};
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "long.bvh") << "an earlier export";  // replaced only by a whole file
  BatchExport e;
  REQUIRE(e.start(*model, {}, takes, out.string(), "", 1).ok());
  // The bar moves inside the long take: cancel a fifth of the way into it.
  const double total = 6.0 * (200 + 12000 + 200);
  const double into_long = 6.0 * (200 + 12000 / 5) / total;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> fractions;
  while (e.progress().running && e.progress().fraction < into_long) {
    REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(300));
    fractions.push_back(e.progress().fraction);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const BatchExport::Progress at_cancel = e.progress();
  REQUIRE(at_cancel.running);
  CHECK(at_cancel.done == 1);  // in the long take
  e.cancel();
  const std::vector<std::string> lines = wait_for(e);
  const BatchExport::Progress p = e.progress();
  CHECK(p.cancelled);
  CHECK(p.written == 1);
  CHECK(p.failed == 0);
  CHECK(p.done == 2);  // the long take ended cancelled; the last never started
  CHECK(p.fraction < 6.0 * (200 + 12000 / 2) / total);  // stopped soon, not at the take's end
  for (size_t i = 1; i < fractions.size(); ++i) CHECK(fractions[i] >= fractions[i - 1]);
  // The short take whole, the earlier file untouched, nothing else (no temporary file).
  CHECK(test::file_names(out) == std::vector<std::string>{"long.bvh", "short.bvh"});
  CHECK(read_motion((out / "short.bvh").string()).ok());
  CHECK(test::file_bytes(out / "long.bvh") == "an earlier export");
  const std::string all = [&] {
    std::string text;
    for (const std::string& l : lines) text += l + "\n";
    return text;
  }();
  CHECK_THAT(all,
             Catch::Contains("long cancelled: " + (out / "long.bvh").string() + " not written"));
  CHECK_THAT(lines.back(), Catch::Contains("Export all cancelled: 1 written") &&
                               Catch::Contains("written: short") &&
                               Catch::Contains("stopped mid-take, not written: long") &&
                               Catch::Contains("not started: after"));
  CHECK_THAT(all, !Catch::Contains("failed:"));
}

TEST_CASE("BatchExport: not cancelled, the progress reaches the end") {
  SKIP_WITHOUT_MODEL();
  Result<std::shared_ptr<const StylizerModel>> model = StylizerModel::load(test::model_for_tests());
  REQUIRE(model);
  const fs::path dir = test::temp_dir("studio-export-all-progress");
  std::vector<ExportTake> takes;
  for (int i = 0; i < 3; ++i)
    takes.push_back(swinging_take("take_" + std::to_string(i), 100 + 50 * i));
  // A take that cannot be stylized (two joints) still counts its share.
  ExportTake bad = swinging_take("stick", 40);
  bad.clip = Clip{};
  bad.clip.name = "stick";
  bad.clip.skeleton.names = {"a", "b"};
  bad.clip.skeleton.parents = {-1, 0};
  bad.clip.skeleton.rest_offsets = {glm::vec3(0), glm::vec3(0, 1, 0)};
  bad.clip.skeleton.rest_rotations = {glm::quat(1, 0, 0, 0), glm::quat(1, 0, 0, 0)};
  bad.clip.skeleton.rest_scales = {glm::vec3(1), glm::vec3(1)};
  bad.clip.fps = 30.0;
  bad.clip.resize(40);
  takes.insert(takes.begin() + 1, bad);
  BatchExport e;
  REQUIRE(e.start(*model, {}, takes, (dir / "out").string(), "", 2).ok());
  const std::vector<std::string> lines = wait_for(e);
  const BatchExport::Progress p = e.progress();
  CHECK_FALSE(p.cancelled);
  CHECK(p.written == 3);
  CHECK(p.failed == 1);
  CHECK(p.fraction == 1.0);
  CHECK_THAT(lines.back(), Catch::StartsWith("Export all: 3 written, 1 failed"));
}

TEST_CASE("BatchExport: a take's joint map is used, as styleerd stylize --map writes it") {
  SKIP_WITHOUT_MODEL();
  Result<std::shared_ptr<const StylizerModel>> model = StylizerModel::load(test::model_for_tests());
  REQUIRE(model);
  const fs::path dir = test::temp_dir("studio-export-all-map");
  Clip walk = test::swinging_clip(test::mixamo_like_skeleton(), 40);
  walk.name = "mapped";
  const fs::path walk_path = dir / "mapped.bvh";
  REQUIRE(write_motion(walk, walk_path.string()).ok());
  Result<Clip> read = read_motion(walk_path.string());
  REQUIRE(read.ok());
  StyleSettings s;
  s.style_a = 1;
  ExportTake automatic;
  automatic.clip = *read;
  automatic.path = walk_path.string();
  automatic.name = "mapped";
  automatic.extension = ".bvh";
  automatic.labels = label_request(s, false, false, walk_path.string());
  automatic.settings = pipeline_settings(s);
  ExportTake mapped = automatic;
  mapped.joint_map.model_to_source["Chest"] = "mixamorig:Spine1";
  mapped.joint_map.model_to_source["Neck"] = "";

  BatchExport e;
  REQUIRE(e.start(*model, {}, {mapped}, (dir / "map").string(), "", 1).ok());
  wait_for(e);
  CHECK(e.progress().written == 1);
  REQUIRE(e.start(*model, {}, {automatic}, (dir / "auto").string(), "", 1).ok());
  wait_for(e);
  CHECK(e.progress().written == 1);
  // The map changes the result, and it is the CLI's with the same map file.
  CHECK(test::file_bytes(dir / "map" / "mapped.bvh") !=
        test::file_bytes(dir / "auto" / "mapped.bvh"));
  const fs::path map_file = dir / "m.json";
  REQUIRE(write_joint_map(mapped.joint_map, map_file.string()).ok());
  const fs::path cli = dir / "cli.bvh";
  const std::string style = Stylizer(*model).styles()[1];
  auto run =
      test::run_styleerd({"stylize", walk_path.string(), "-o", cli.string(), "--style", style,
                          "--map", map_file.string(), "--model", test::model_for_tests()});
  REQUIRE(run.exit_code == 0);
  CHECK(test::file_bytes(dir / "map" / "mapped.bvh") == test::file_bytes(cli));
}
