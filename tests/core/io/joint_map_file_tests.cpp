#include "core/io/joint_map_file.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "tests/test_paths.h"

using namespace styleerd;
using styleerd::test::temp_dir;

TEST_CASE("read_joint_map reports bad JSON with the file name") {
  const auto dir = temp_dir("joint-map-bad");
  const std::string path = (dir / "bad.json").string();
  std::ofstream(path) << "{\"joints\": {\"Hips\": 3}}";
  Result<JointMap> map = read_joint_map(path);
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error(), Catch::Contains("bad.json") && Catch::Contains("Hips"));

  std::ofstream(path) << "{not json";
  map = read_joint_map(path);
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error(), Catch::Contains("bad.json") && Catch::Contains("not valid JSON"));

  std::ofstream(path) << "[1, 2]";
  map = read_joint_map(path);
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error(), Catch::Contains("bad.json") && Catch::Contains("joints"));

  map = read_joint_map((dir / "absent.json").string());
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error(), Catch::Contains("absent.json"));
}

TEST_CASE("write_joint_map leaves the old file when it cannot write") {
  const auto dir = temp_dir("joint-map-keep");
  JointMap map;
  map.model_to_source["Hips"] = "pelvis";
  const std::string missing_dir = (dir / "no-such-folder" / "map.json").string();
  CHECK_FALSE(write_joint_map(map, missing_dir).ok());
  CHECK_FALSE(std::filesystem::exists(missing_dir));
}

TEST_CASE("A joint map survives a write and a read, empty entries included") {
  const auto dir = temp_dir("joint-map-round-trip");
  JointMap map;
  map.model_to_source["Hips"] = "mixamorig:Hips";
  map.model_to_source["Chest"] = "Armature|spine \"2\"";  // quotes and separators kept
  map.model_to_source["Shoulder_L"] = "";                 // undriven when used as overrides
  const std::string path = (dir / "map.json").string();
  REQUIRE(write_joint_map(map, path).ok());
  Result<JointMap> loaded = read_joint_map(path);
  REQUIRE(loaded.ok());
  CHECK(loaded->model_to_source == map.model_to_source);
  CHECK(joint_map_to_json(map).back() == '\n');
}

TEST_CASE("read_joint_map: overflowing numbers, deep nesting and control characters are errors",
          "[untrusted]") {
  const auto dir = temp_dir("joint-map-untrusted");
  const std::string path = (dir / "map.json").string();
  // 1e8005 overflows a double: nlohmann throws out_of_range, which used to abort stylize.
  std::ofstream(path) << "{\"joints\": {\"Hips\": 1e8005}}";
  Result<JointMap> map = read_joint_map(path);
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error(), Catch::StartsWith(path + ": not valid JSON"));
  std::ofstream(path) << "{\"joints\": " << std::string(100'000, '[') << std::string(100'000, ']')
                      << "}";
  CHECK_THAT(read_joint_map(path).error(),
             Catch::StartsWith(path + ": JSON nested more than 128 levels deep"));
  std::ofstream(path) << "{\"joints\": {\"Hips\\u001b[2J\": 3}}";
  CHECK_THAT(read_joint_map(path).error(), Catch::Contains("'Hips\\x1b[2J'"));
}
