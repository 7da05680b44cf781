#include "core/io/bvh_writer.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/io/bvh_reader.h"
#include "core/io/euler_angles.h"
#include "core/io/motion_file.h"
#include "core/motion/forward_kinematics.h"
#include "tests/core/io/joint_distance.h"
#include "tests/core/io/round_trip.h"
#include "tests/test_paths.h"

using namespace styleerd;
using styleerd::test::shared_data;
using styleerd::test::temp_dir;
using styleerd::test::test_data;

namespace {

// read -> write -> read keeps every world joint position within this, in file units.
constexpr float kRoundTripUnits = 1e-3f;

using test::max_joint_distance_units;

// Writes and reads back, with the clip's own unit or (guess) letting the reader decide.
Clip round_trip(const Clip& clip, bool guess = false) {
  Result<std::string> text = BvhWriter::write_string(clip);
  REQUIRE(text.ok());
  ReadOptions options;
  options.metres_per_unit = guess ? 0.0f : clip.source.metres_per_unit;
  Result<Clip> again = BvhReader::read_string(*text, "again.bvh", options);
  REQUIRE(again.ok());
  return std::move(again).value();
}

Clip read_fixture(const std::string& name) {
  ReadOptions options;
  options.metres_per_unit = 0.01f;
  Result<Clip> clip = BvhReader::read_file(test_data("bvh/" + name), options);
  REQUIRE(clip.ok());
  return std::move(clip).value();
}

// A clip that did not come from a BVH file: a root spinning about Y, 10 degrees a frame for
// three full turns, and one child.
Clip spinning_clip() {
  Clip clip;
  clip.name = "spin";
  clip.skeleton.add_joint("root", kNoParent, {0, 1, 0});
  clip.skeleton.add_joint("arm", 0, {0.5f, 0, 0});
  clip.resize(109);
  for (int f = 0; f < clip.num_frames(); ++f) {
    clip.root_translations[f] = {0.01f * f, 1, 0};
    clip.rotations(f)[0] = glm::angleAxis(glm::radians(10.0f * f), glm::vec3(0, 1, 0)) *
                           glm::angleAxis(glm::radians(5.0f), glm::vec3(1, 0, 0));
    clip.rotations(f)[1] = glm::angleAxis(glm::radians(-7.0f * f), glm::vec3(0, 0, 1));
  }
  return clip;
}

std::vector<std::vector<double>> motion_rows(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line) && line.rfind("Frame Time", 0) != 0) {
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::istringstream values(line);
    std::vector<double> row;
    double v;
    while (values >> v) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

// ---- Invalid input ----------------------------------------------------------------------

TEST_CASE("BVH writer: an invalid clip is an error naming it", "[bvh]") {
  Clip clip = spinning_clip();
  clip.local_rotations[5] = glm::quat(0, 0, 0, 0);
  Result<std::string> text = BvhWriter::write_string(clip);
  REQUIRE_FALSE(text.ok());
  CHECK_THAT(text.error(), Catch::StartsWith("clip 'spin': rotation of joint"));
  Clip empty;
  CHECK_FALSE(BvhWriter::write_string(empty).ok());
  Clip nan_offset = spinning_clip();
  nan_offset.skeleton.rest_offsets[1].x = std::nanf("");
  CHECK_THAT(BvhWriter::write_string(nan_offset).error(), Catch::Contains("not finite"));
}

TEST_CASE("BVH writer: values BVH cannot hold are refused before writing, naming the source",
          "[bvh][untrusted]") {
  const std::filesystem::path dir = temp_dir("bvh-writer-huge");
  const std::string out = (dir / "out.bvh").string();
  Clip huge = spinning_clip();
  huge.source.path = "in.gltf";
  huge.skeleton.rest_offsets[1].x = 3e38f;  // finite in a float, beyond what BvhReader reads
  Status status = BvhWriter::write_file(huge, out);
  CHECK(status.error() ==
        "in.gltf: clip 'spin': the offset of joint '" + huge.skeleton.names[1] +
            "' is not finite or beyond +-1e8 file units, which BVH cannot hold (" + out +
            " not written)");
  huge = spinning_clip();
  huge.root_translations[0].y = -2e8f;
  CHECK_THAT(BvhWriter::write_string(huge).error(), Catch::Contains("beyond +-1e8 file units"));
  CHECK_FALSE(std::filesystem::exists(out));
  // At 1e8 it is written, and reads back.
  Clip edge = spinning_clip();
  edge.source.metres_per_unit = 1.0f;
  edge.root_translations[0].y = 1e8f;
  Result<std::string> text = BvhWriter::write_string(edge);
  REQUIRE(text.ok());
  CHECK(BvhReader::read_string(*text, "edge.bvh").ok());
}

TEST_CASE("BVH writer: a failed write leaves an existing file untouched", "[bvh]") {
  const std::filesystem::path dir = temp_dir("bvh-writer-atomic");
  const std::string path = (dir / "out.bvh").string();
  REQUIRE(write_file_atomically(path, std::string_view("keep me")).ok());
  Clip bad = spinning_clip();
  bad.local_rotations[3] = glm::quat(2, 0, 0, 0);
  const Status status = BvhWriter::write_file(bad, path);
  REQUIRE_FALSE(status.ok());
  CHECK_THAT(status.error(), Catch::StartsWith(path + ": clip 'spin'"));
  CHECK(test::file_bytes(path) == "keep me");
  // Nothing else left behind (no temporary file).
  CHECK(std::distance(std::filesystem::directory_iterator(dir), {}) == 1);
  const Status missing_folder =
      BvhWriter::write_file(spinning_clip(), (dir / "no/such/out.bvh").string());
  CHECK_THAT(missing_folder.error(), Catch::Contains("does not exist"));
  REQUIRE(BvhWriter::write_file(spinning_clip(), path).ok());
  CHECK(test::file_bytes(path).rfind("HIERARCHY\n", 0) == 0);
}

TEST_CASE("BVH writer: the streamed file holds the bytes the whole-text writer made", "[bvh]") {
  const std::filesystem::path dir = temp_dir("bvh-writer-streamed");
  // tests/data/bvh/written/ holds what `styleerd convert FIXTURE OUT.bvh` wrote before the
  // writer streamed its text (the writer of 965a37a): the same bytes must come out now.
  const std::pair<const char*, const char*> files[] = {
      {"bvh/six_channels.bvh", "six_channels_bvh.bvh"},
      {"bvh/pose_yxz.bvh", "pose_yxz_bvh.bvh"},
      {"bvh/names_end_sites.bvh", "names_end_sites_bvh.bvh"},
      {"gltf/skinned.gltf", "skinned_gltf.bvh"},
      {"gltf/node_tree.gltf", "node_tree_gltf.bvh"}};
  for (const auto& [input, expected] : files) {
    INFO(input);
    Result<Clip> clip = read_motion(test_data(input));
    REQUIRE(clip.ok());
    const std::string path = (dir / expected).string();
    REQUIRE(BvhWriter::write_file(*clip, path).ok());
    const std::string bytes = test::file_bytes(path);
    CHECK(bytes == test::file_bytes(test_data(std::string("bvh/written/") + expected)));
    CHECK(bytes == *BvhWriter::write_string(*clip));
  }
  // A clip whose text is many pieces long (about 1 MB), with scales baked in, a joint that
  // turns past 180 degrees and one that moves: file and string agree to the byte.
  Clip clip = spinning_clip();
  const int frames = 20000;
  Clip long_clip = clip;
  long_clip.resize(frames);
  long_clip.local_scales.assign(static_cast<size_t>(frames) * 2, glm::vec3(1));
  long_clip.local_translations.assign(static_cast<size_t>(frames) * 2, glm::vec3(0.5f, 0, 0));
  for (int f = 0; f < frames; ++f) {
    const int k = f % clip.num_frames();
    long_clip.root_translations[f] = clip.root_translations[k];
    long_clip.rotations(f)[0] = clip.rotations(k)[0];
    long_clip.rotations(f)[1] = clip.rotations(k)[1];
    long_clip.local_translations[static_cast<size_t>(f) * 2] = clip.root_translations[k];
    long_clip.local_translations[static_cast<size_t>(f) * 2 + 1].y = 1e-3f * (f % 97);
    long_clip.local_scales[static_cast<size_t>(f) * 2] = glm::vec3(1.0f + 1e-3f * (f % 13));
  }
  const std::string path = (dir / "long.bvh").string();
  REQUIRE(BvhWriter::write_file(long_clip, path).ok());
  const std::string text = *BvhWriter::write_string(long_clip);
  CHECK(text.size() > 1000000);
  CHECK(test::file_bytes(path) == text);
  CHECK(max_joint_distance_units(long_clip, round_trip(long_clip)) < kRoundTripUnits);
}

// ---- Values -------------------------------------------------------------------------------

TEST_CASE("BVH writer: fixed-point numbers, default layout for a clip from elsewhere", "[bvh]") {
  Clip clip = spinning_clip();
  clip.root_translations[3].x = 1e-9f;  // would print as 1e-09 in general notation
  Result<std::string> text = BvhWriter::write_string(clip);
  REQUIRE(text.ok());
  // No exponent anywhere in the numbers.
  const std::string numbers = text->substr(text->find('\n', text->find("Frame Time")));
  CHECK(numbers.find_first_of("eE") == std::string::npos);
  CHECK_THAT(numbers, Catch::Contains(" 0.000000 "));
  CHECK_THAT(*text, Catch::Contains("ROOT root\n{\n\tOFFSET 0.000000 1.000000 0.000000\n"
                                    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation "
                                    "Xrotation Yrotation\n"));
  CHECK_THAT(*text, Catch::Contains("\tJOINT arm\n\t{\n\t\tOFFSET 0.500000 0.000000 0.000000\n"
                                    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
                                    "\t\tEnd Site\n"));
  CHECK_THAT(*text, Catch::Contains("Frames: 109\nFrame Time: 0.0333333\n"));
}

TEST_CASE("BVH writer: a spinning clip has no 360-degree jumps", "[bvh]") {
  const Clip clip = spinning_clip();
  Result<std::string> text = BvhWriter::write_string(clip);
  REQUIRE(text.ok());
  const std::vector<std::vector<double>> rows = motion_rows(*text);
  REQUIRE(rows.size() == 109);
  double largest_step = 0.0;
  for (size_t f = 1; f < rows.size(); ++f) {
    REQUIRE(rows[f].size() == 9);
    for (size_t c = 3; c < 9; ++c)
      largest_step = std::max(largest_step, std::abs(rows[f][c] - rows[f - 1][c]));
  }
  // 10 degrees a frame is the fastest any angle needs to move.
  CHECK(largest_step < 20.0);
  // Three turns: the Y angle of the root has wound up past 1000 degrees instead of wrapping.
  CHECK(std::abs(rows.back()[5]) > 1000.0);
  // And the clip reads back the same (metres here: the spin's unit is 1).
  Clip again = round_trip(clip, true);
  CHECK(again.source.metres_per_unit == 1.0f);
  CHECK(max_joint_distance_units(clip, again) < kRoundTripUnits);
}

TEST_CASE("BVH writer: keeps the source channel orders, counts and unit", "[bvh]") {
  for (const char* name :
       {"pose_zyx.bvh", "pose_yxz.bvh", "six_channels.bvh", "names_end_sites.bvh"}) {
    const Clip clip = read_fixture(name);
    const Clip again = round_trip(clip);
    CHECK(again.source.bvh_rotation_orders == clip.source.bvh_rotation_orders);
    CHECK(again.source.bvh_channel_counts == clip.source.bvh_channel_counts);
    CHECK(again.source.bvh_end_site_names == clip.source.bvh_end_site_names);
    CHECK(again.skeleton.names == clip.skeleton.names);
    CHECK(again.fps == clip.fps);
    // Written back in centimetres: the rest offsets read the same with the same unit.
    ReadOptions cm;
    cm.metres_per_unit = 0.01f;
    Result<Clip> as_cm = BvhReader::read_string(*BvhWriter::write_string(clip), "cm.bvh", cm);
    REQUIRE(as_cm.ok());
    for (int j = 0; j < clip.num_joints(); ++j) {
      CHECK(glm::length(as_cm->skeleton.rest_offsets[j] - clip.skeleton.rest_offsets[j]) < 1e-6f);
    }
  }
}

TEST_CASE("BVH writer: read -> write -> read keeps joint positions within 1e-3 of the unit",
          "[bvh]") {
  for (const char* name : {"pose_zxy.bvh", "pose_zyx.bvh", "pose_yxz.bvh", "six_channels.bvh",
                           "names_end_sites.bvh"}) {
    INFO(name);
    const Clip clip = read_fixture(name);
    const Clip again = round_trip(clip);
    CHECK(max_joint_distance_units(clip, again) < kRoundTripUnits);
    CHECK(again.has_local_translations() == clip.has_local_translations());
  }
}

// Found by fuzz_bvh: the writer replaced '{' and '}' in names by '_', so "Lef} Up Leg.001"
// came back as "Lef_ Up Leg.001". A name ending in '{' needs its block's brace on its line.
TEST_CASE("BVH writer: joint and End Site names read back as they were, braces included",
          "[bvh][untrusted]") {
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 90 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  JOINT Lef} Up Leg.001\n  {\n    OFFSET 0 0 0\n"
      "    CHANNELS 3 Zrotation Xrotation Yrotation\n    JOINT tip{ {\n      OFFSET 0 -40 0\n"
      "      CHANNELS 3 Zrotation Xrotation Yrotation\n      End Site toe{ {\n"
      "        OFFSET 0 -5 0\n      }\n    }\n  }\n  JOINT {a}\n  {\n    OFFSET 0 9 0\n"
      "    CHANNELS 0\n    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.0333333\n0 90 0 0 0 0 10 0 0 0 20 0\n";
  Result<Clip> clip = BvhReader::read_string(text, "braces.bvh");
  REQUIRE(clip.ok());
  REQUIRE(clip->skeleton.names ==
          std::vector<std::string>{"Hips", "Lef} Up Leg.001", "tip{", "{a}"});
  REQUIRE(clip->source.bvh_end_site_names[2] == "toe{");
  const Clip again = round_trip(*clip);
  CHECK(again.skeleton.names == clip->skeleton.names);
  CHECK(again.source.bvh_end_site_names == clip->source.bvh_end_site_names);
  CHECK(test::round_trip_difference(*clip, again).empty());
  // The block of a name ending in '{' opens on its own line; other names keep theirs apart.
  const std::string written = *BvhWriter::write_string(*clip);
  CHECK_THAT(written, Catch::Contains("JOINT tip{ {\n"));
  CHECK_THAT(written, Catch::Contains("End Site toe{ {\n"));
  CHECK_THAT(written, Catch::Contains("JOINT Lef} Up Leg.001\n"));
}

TEST_CASE("BVH writer: names from elsewhere are written as the reader will read them", "[bvh]") {
  Clip clip = spinning_clip();
  clip.skeleton.names = {" \troot  ", "left\narm\r"};
  Clip again = round_trip(clip);
  CHECK(again.skeleton.names == std::vector<std::string>{"root", "left_arm_"});
  clip.skeleton.names = {"root", " \t "};  // nothing but blanks: a generated name
  again = round_trip(clip);
  CHECK(again.skeleton.names == std::vector<std::string>{"root", "joint1"});
}

TEST_CASE("BVH writer: a clip from elsewhere gets channels where it needs them", "[bvh]") {
  Clip clip = spinning_clip();
  SECTION("animated translations give the joint 6 channels") {
    clip.local_translations.assign(static_cast<size_t>(clip.num_frames()) * 2,
                                   glm::vec3(0.5f, 0, 0));
    for (int f = 0; f < clip.num_frames(); ++f) {
      clip.local_translations[static_cast<size_t>(f) * 2] = clip.root_translations[f];
      clip.local_translations[static_cast<size_t>(f) * 2 + 1].y = 0.001f * f;
    }
    const std::string text = *BvhWriter::write_string(clip);
    CHECK_THAT(text, Catch::Contains("\t\tCHANNELS 6 Xposition"));
    const Clip again = round_trip(clip);
    CHECK(max_joint_distance_units(clip, again) < kRoundTripUnits);
  }
  SECTION("scales are baked into the children's translations") {
    clip.local_scales.assign(static_cast<size_t>(clip.num_frames()) * 2, glm::vec3(1));
    for (int f = 0; f < clip.num_frames(); ++f) {
      clip.local_scales[static_cast<size_t>(f) * 2] = glm::vec3(1.0f + 0.01f * f);
    }
    const Clip again = round_trip(clip);
    CHECK(max_joint_distance_units(clip, again) < kRoundTripUnits);
  }
  SECTION("a joint that never turns in a CHANNELS 0 source keeps no channels") {
    const Clip fixture = read_fixture("names_end_sites.bvh");
    CHECK_THAT(
        *BvhWriter::write_string(fixture),
        Catch::Contains("ROOT Root\n{\n\tOFFSET 0.000000 0.000000 0.000000\n\tCHANNELS 0\n"));
    Clip turned = fixture;
    turned.rotations(1)[0] = glm::angleAxis(0.5f, glm::vec3(0, 1, 0));
    CHECK_THAT(
        *BvhWriter::write_string(turned),
        Catch::Contains("\tCHANNELS 3 Zrotation Xrotation Yrotation\n\tJOINT mixamorig:Hips"));
    CHECK(max_joint_distance_units(turned, round_trip(turned)) < kRoundTripUnits);
  }
}

TEST_CASE("BVH writer: the frame rate survives", "[bvh]") {
  for (double fps : {24.0, 30.0, 60.0, 120.0, 30000.0 / 1001, 81.3}) {
    Clip clip = spinning_clip();
    clip.fps = fps;
    CHECK(round_trip(clip).fps == Approx(fps).epsilon(1e-9));
  }
}

TEST_CASE("BVH writer: round trip of the shared BVH files", "[bvh][shared]") {
  SKIP_WITHOUT_SHARED_DATA("interchange");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(shared_data() / "interchange")) {
    if (entry.path().extension() != ".bvh") continue;
    INFO(entry.path().string());
    Result<Clip> clip = BvhReader::read_file(entry.path().string());
    REQUIRE(clip.ok());
    const Clip again = round_trip(*clip, true);
    CHECK(again.source.metres_per_unit == clip->source.metres_per_unit);
    CHECK(max_joint_distance_units(*clip, again) < kRoundTripUnits);
    ++files;
  }
  CHECK(files == 5);
}

TEST_CASE("BVH writer: round trip of bandai2 files", "[bvh][shared]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2");
  // Every 20th file of each split: 39 files, each content and style present.
  std::vector<std::filesystem::path> paths;
  for (const char* split : {"train", "test"}) {
    for (const auto& entry :
         std::filesystem::directory_iterator(shared_data() / "bandai2" / split)) {
      if (entry.path().extension() == ".bvh") paths.push_back(entry.path());
    }
  }
  std::sort(paths.begin(), paths.end());
  for (size_t i = 0; i < paths.size(); i += 20) {
    INFO(paths[i].string());
    Result<Clip> clip = BvhReader::read_file(paths[i].string());
    REQUIRE(clip.ok());
    CHECK(clip->source.metres_per_unit == 0.01f);
    const Clip again = round_trip(*clip, true);
    CHECK(again.source.bvh_channel_counts == clip->source.bvh_channel_counts);
    CHECK(max_joint_distance_units(*clip, again) < kRoundTripUnits);
  }
}
