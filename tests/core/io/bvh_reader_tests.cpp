#include "core/io/bvh_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "core/io/input_limits.h"
#include "core/motion/forward_kinematics.h"
#include "tests/test_paths.h"

using namespace styleerd;
using styleerd::test::test_data;

namespace {

constexpr float kTolerance = 1e-5f;  // metres

ReadOptions centimetres() {
  ReadOptions options;
  options.metres_per_unit = 0.01f;
  return options;
}

std::string fixture_text(const std::string& name) {
  std::ifstream in(test_data("bvh/" + name), std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  size_t pos = 0;
  while ((pos = text.find(from, pos)) != std::string::npos) {
    text.replace(pos, from.size(), to);
    pos += to.size();
  }
  return text;
}

// A two-joint file whose motion section is `motion` (after "MOTION\n").
std::string two_joints(const std::string& motion) {
  return "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
         "Zrotation Xrotation Yrotation\n JOINT Head\n {\n  OFFSET 0 50 0\n  CHANNELS 3 "
         "Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 10 0\n  }\n }\n}\nMOTION\n" +
         motion;
}

const std::string kTwoFrames =
    "Frames: 2\nFrame Time: 0.0333333\n0 100 0 0 0 0 0 0 0\n1 100 0 0 0 0 0 0 90\n";

std::string read_error(const std::string& text) {
  Result<Clip> clip = BvhReader::read_string(text, "bad.bvh", centimetres());
  REQUIRE_FALSE(clip.ok());
  return clip.error();
}

glm::vec3 world(const Clip& clip, int frame, const std::string& joint) {
  std::vector<glm::vec3> p(clip.num_joints());
  std::vector<glm::quat> r(clip.num_joints());
  forward_kinematics(clip, frame, p, r);
  const int j = clip.skeleton.find(joint);
  REQUIRE(j >= 0);
  return p[j];
}

bool near(glm::vec3 a, glm::vec3 b, float tolerance = kTolerance) {
  return glm::length(a - b) < tolerance;
}

}  // namespace

// ---- Invalid input ----------------------------------------------------------------------

TEST_CASE("BVH reader: a missing file is an error naming it", "[bvh]") {
  Result<Clip> clip = BvhReader::read_file(test_data("bvh/no_such_file.bvh"));
  REQUIRE_FALSE(clip.ok());
  CHECK_THAT(clip.error(), Catch::Contains("no_such_file.bvh"));
}

TEST_CASE("BVH reader: empty text and a wrong first word", "[bvh]") {
  CHECK_THAT(read_error(""), Catch::StartsWith("bad.bvh:1: unexpected end of file"));
  CHECK_THAT(read_error("HIERARCHYY\nROOT a\n"),
             Catch::StartsWith("bad.bvh:1: expected 'HIERARCHY'"));
}

TEST_CASE("BVH reader: truncated motion names the line and the frame", "[bvh]") {
  const std::string text =
      two_joints("Frames: 2\nFrame Time: 0.0333333\n0 100 0 0 0 0 0 0 0\n1 100 0");
  CHECK(read_error(text) == "bad.bvh:20: frame 1 has 3 values, expected 9 (truncated?)");
}

TEST_CASE("BVH reader: a frame with too many values", "[bvh]") {
  const std::string text =
      two_joints("Frames: 2\nFrame Time: 0.0333333\n0 100 0 0 0 0 0 0 0 7\n1 100 0 0 0 0 0 0 0\n");
  CHECK(read_error(text) == "bad.bvh:19: frame 0 has more than 9 values, expected 9");
}

TEST_CASE("BVH reader: frames wrapped over several lines", "[bvh]") {
  // Some writers wrap long frames; exactly Frames x channels numbers read as a stream.
  const std::string wrapped = two_joints(
      "Frames: 2\nFrame Time: 0.0333333\n0 100 0 0\n0 0 0 0 0\n1 100 0 0 0\n0 0 0\n90\n");
  Result<Clip> a = BvhReader::read_string(wrapped, "wrapped.bvh", centimetres());
  REQUIRE(a.ok());
  Result<Clip> b = BvhReader::read_string(two_joints(kTwoFrames), "plain.bvh", centimetres());
  REQUIRE(b.ok());
  REQUIRE(a->num_frames() == 2);
  for (int f = 0; f < 2; ++f) {
    CHECK(near(world(*a, f, "Head"), world(*b, f, "Head")));
    CHECK(near(world(*a, f, "Hips"), world(*b, f, "Hips")));
  }
  // One number short or one too many: the one-frame-per-line message, naming the frame.
  const std::string short_by_one =
      two_joints("Frames: 2\nFrame Time: 0.0333333\n0 100 0 0\n0 0 0 0 0\n1 100 0 0 0\n0 0 0\n");
  CHECK(read_error(short_by_one) == "bad.bvh:19: frame 0 has 4 values, expected 9 (truncated?)");
  const std::string one_too_many = two_joints(
      "Frames: 2\nFrame Time: 0.0333333\n0 100 0 0\n0 0 0 0 0\n1 100 0 0 0\n0 0 0\n90 4\n");
  CHECK(read_error(one_too_many) == "bad.bvh:19: frame 0 has 4 values, expected 9 (truncated?)");
}

TEST_CASE("BVH reader: Frames: not matching the data", "[bvh]") {
  SECTION("fewer frames than stated") {
    const std::string text = two_joints("Frames: 2\nFrame Time: 0.0333333\n0 100 0 0 0 0 0 0 0\n");
    CHECK(read_error(text) ==
          "bad.bvh:17: Frames: says 2 but the data ends after 1 frames (truncated?)");
  }
  SECTION("more lines after the stated frames that are not frames") {
    const std::string text = two_joints(
        "Frames: 1\nFrame Time: 0.0333333\n0 100 0 0 0 0 0 0 0\n"
        "0 100 0 0 0 0 0 0 0\n1 2 3\n");
    CHECK(read_error(text) == "bad.bvh:17: Frames: says 1 but the data goes on (line 20)");
    const std::string words =
        two_joints("Frames: 1\nFrame Time: 0.0333333\n0 100 0 0 0 0 0 0 0\nthe end\n");
    CHECK(read_error(words) == "bad.bvh:17: Frames: says 1 but the data goes on (line 20)");
  }
  SECTION("more whole frames than stated are read, with a warning") {
    const std::string text = two_joints(
        "Frames: 1\nFrame Time: 0.0333333\n0 100 0 0 0 0 0 0 0\n"
        "0 100 0 0 0 0 0 0 0\n\n5 100 0 0 0 0 0 0 0\n");
    std::vector<std::string> warnings;
    ReadOptions options = centimetres();
    options.warnings = &warnings;
    Result<Clip> clip = BvhReader::read_string(text, "extra.bvh", options);
    REQUIRE(clip.ok());
    CHECK(clip->num_frames() == 3);
    CHECK(clip->root_translations[2].x == Approx(0.05f));
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0] == "extra.bvh:17: Frames: says 1 but the data holds 3 frames; read all 3");
    warnings.clear();
    Result<Clip> exact = BvhReader::read_string(two_joints(kTwoFrames), "plain.bvh", options);
    REQUIRE(exact.ok());
    CHECK(warnings.empty());
    // Without a place for warnings the file is still read.
    CHECK(BvhReader::read_string(text, "extra.bvh", centimetres()).ok());
  }
  SECTION("a frame count that is not a number") {
    CHECK_THAT(read_error(two_joints("Frames: -2\nFrame Time: 0.0333333\n")),
               Catch::StartsWith("bad.bvh:17: frame count '-2' is not a whole number"));
  }
}

TEST_CASE("BVH reader: an absurd frame count is refused before allocating", "[bvh]") {
  const std::string text =
      two_joints("Frames: 999999999999\nFrame Time: 0.0333333\n0 100 0 0 0 0 0 0 0\n");
  CHECK_THAT(
      read_error(text),
      Catch::StartsWith("bad.bvh:17: Frames: 999999999999 is more than the rest of the file"));
  // Larger than any integer type: still an error, not a wrap-around.
  CHECK_THAT(read_error(two_joints("Frames: 99999999999999999999999\nFrame Time: 0.03\n")),
             Catch::StartsWith("bad.bvh:17: frame count"));
}

TEST_CASE("BVH reader: unknown keywords and channels", "[bvh]") {
  std::string text = replace_all(two_joints(kTwoFrames), " JOINT Head", " JIONT Head");
  CHECK(read_error(text) == "bad.bvh:6: unknown keyword 'JIONT' in the HIERARCHY section");
  text = replace_all(two_joints(kTwoFrames), "CHANNELS 3 Zrotation", "CHANNELS 3 Wrotation");
  CHECK_THAT(read_error(text), Catch::StartsWith("bad.bvh:9: unknown channel 'Wrotation'"));
  text = replace_all(two_joints(kTwoFrames), "CHANNELS 3 Zrotation Xrotation",
                     "CHANNELS 3 Zrotation Zrotation");
  CHECK_THAT(read_error(text), Catch::StartsWith("bad.bvh:9: channel 'Zrotation' listed twice"));
  text = replace_all(two_joints(kTwoFrames), "CHANNELS 3", "CHANNELS 7");
  CHECK_THAT(read_error(text), Catch::StartsWith("bad.bvh:9: CHANNELS count '7'"));
  text = replace_all(two_joints(kTwoFrames), "End Site", "End Sight");
  CHECK_THAT(read_error(text), Catch::StartsWith("bad.bvh:10: expected 'End Site'"));
}

TEST_CASE("BVH reader: NaN and other non-numbers", "[bvh]") {
  std::string text = two_joints("Frames: 1\nFrame Time: 0.0333333\n0 100 nan 0 0 0 0 0 0\n");
  CHECK(read_error(text) == "bad.bvh:19: 'nan' in frame 0 is not a finite number within +-1e8");
  text = two_joints("Frames: 1\nFrame Time: 0.0333333\n0 100 0 0 1.#QNAN 0 0 0 0\n");
  CHECK(read_error(text) == "bad.bvh:19: '1.#QNAN' in frame 0 is not a finite number within +-1e8");
  text = two_joints("Frames: 1\nFrame Time: 0.0333333\n0 100 0 0 inf 0 0 0 0\n");
  CHECK_THAT(read_error(text),
             Catch::Contains("'inf' in frame 0 is not a finite number within +-1e8"));
  text = replace_all(two_joints(kTwoFrames), "OFFSET 0 50 0", "OFFSET 0 NaN 0");
  CHECK(read_error(text) ==
        "bad.bvh:8: 'NaN' is not a finite number within +-1e8 (an OFFSET value)");
  text = replace_all(two_joints(kTwoFrames), "0.0333333", "0");
  CHECK_THAT(read_error(text),
             Catch::StartsWith("bad.bvh:18: Frame Time '0' must be a number of seconds"));
}

TEST_CASE("BVH reader: braces that do not match", "[bvh]") {
  SECTION("a missing closing brace before MOTION") {
    const std::string text = replace_all(two_joints(kTwoFrames), "  }\n }\n}\n", "  }\n}\n");
    CHECK(read_error(text) ==
          "bad.bvh:15: 'MOTION' before joint 'Hips' (opened on line 2) is closed: missing '}'");
  }
  SECTION("the file ends inside the hierarchy") {
    CHECK(read_error("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 0\n") ==
          "bad.bvh:5: unexpected end of file: joint 'Hips' (opened on line 2) is not closed");
  }
  SECTION("a missing opening brace") {
    const std::string text =
        replace_all(two_joints(kTwoFrames), " JOINT Head\n {\n", " JOINT Head\n");
    CHECK_THAT(read_error(text), Catch::StartsWith("bad.bvh:7: expected '{', got 'OFFSET'"));
  }
  SECTION("one brace too many") {
    const std::string text = replace_all(two_joints(kTwoFrames), "}\nMOTION", "}\n}\nMOTION");
    CHECK(read_error(text) == "bad.bvh:16: unexpected '}': more '}' than '{'");
  }
  SECTION("a joint without OFFSET") {
    const std::string text = replace_all(two_joints(kTwoFrames), "  OFFSET 0 50 0\n", "");
    CHECK(read_error(text) == "bad.bvh:13: joint 'Head' has no OFFSET");
  }
}

TEST_CASE("BVH reader: a second ROOT and a JOINT without a name", "[bvh]") {
  std::string text =
      replace_all(two_joints(kTwoFrames), "}\nMOTION", "}\nROOT Other\n{\n}\nMOTION");
  CHECK(read_error(text) == "bad.bvh:16: a second ROOT: only one skeleton per file is supported");
  text = replace_all(two_joints(kTwoFrames), " JOINT Head", " JOINT   ");
  CHECK(read_error(text) == "bad.bvh:6: JOINT without a name");
}

TEST_CASE("BVH reader: a non-positive unit is refused", "[bvh]") {
  ReadOptions options;
  options.metres_per_unit = -1.0f;
  Result<Clip> clip = BvhReader::read_string(two_joints(kTwoFrames), "bad.bvh", options);
  REQUIRE_FALSE(clip.ok());
  CHECK_THAT(clip.error(), Catch::StartsWith("bad.bvh: metres per unit must be positive"));
}

// ---- Values -------------------------------------------------------------------------------

TEST_CASE("BVH reader: the same pose in ZXY, ZYX and YXZ gives the same world positions", "[bvh]") {
  Result<Clip> zxy = BvhReader::read_file(test_data("bvh/pose_zxy.bvh"), centimetres());
  Result<Clip> zyx = BvhReader::read_file(test_data("bvh/pose_zyx.bvh"), centimetres());
  Result<Clip> yxz = BvhReader::read_file(test_data("bvh/pose_yxz.bvh"), centimetres());
  REQUIRE(zxy.ok());
  REQUIRE(zyx.ok());
  REQUIRE(yxz.ok());
  REQUIRE(zxy->num_frames() == 3);
  CHECK(zxy->source.bvh_rotation_orders[1] == "ZXY");
  CHECK(zyx->source.bvh_rotation_orders[1] == "ZYX");
  CHECK(yxz->source.bvh_rotation_orders[1] == "YXZ");
  const std::vector<glm::vec3> a = world_positions_all_frames(*zxy);
  const std::vector<glm::vec3> b = world_positions_all_frames(*zyx);
  const std::vector<glm::vec3> c = world_positions_all_frames(*yxz);
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() == c.size());
  float worst = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max({worst, glm::length(a[i] - b[i]), glm::length(a[i] - c[i])});
  }
  CHECK(worst < kTolerance);
  // The rotations really differ from frame to frame (the pose is not trivial).
  CHECK(glm::length(a[2] - a[2 + zxy->num_joints()]) > 0.05f);
}

TEST_CASE("BVH reader: a rotation channel order is R_first * R_second * R_third", "[bvh]") {
  // Head turns 90 degrees about Z, then 90 about X: its end site (0, 10, 0) goes to
  // Rz(90) * Rx(90) * (0, 10, 0) = Rz(90) * (0, 0, 10) = (0, 0, 10); the other way round it
  // would be Rx(90) * Rz(90) * (0, 10, 0) = Rx(90) * (-10, 0, 0) = (-10, 0, 0).
  const std::string text = two_joints("Frames: 1\nFrame Time: 0.0333333\n0 100 0 0 0 0 90 90 0\n");
  Result<Clip> clip = BvhReader::read_string(text, "order.bvh", centimetres());
  REQUIRE(clip.ok());
  const glm::quat head = clip->rotations(0)[1];
  CHECK(near(head * glm::vec3(0, 0.1f, 0), glm::vec3(0, 0, 0.1f)));
}

TEST_CASE("BVH reader: 6-, 3- and 0-channel joints with their translations applied", "[bvh]") {
  Result<Clip> clip = BvhReader::read_file(test_data("bvh/six_channels.bvh"), centimetres());
  REQUIRE(clip.ok());
  REQUIRE(clip->num_joints() == 4);
  CHECK(clip->source.bvh_channel_counts == std::vector<int>{6, 6, 0, 3});
  CHECK(clip->source.bvh_rotation_orders == std::vector<std::string>{"ZXY", "ZXY", "", "ZXY"});
  REQUIRE(clip->has_local_translations());
  CHECK(near(clip->local_translations[1 * 4 + 1], glm::vec3(0, 0.30f, 0)));
  CHECK(near(clip->local_translations[1 * 4 + 0], clip->root_translations[1]));
  CHECK(near(clip->local_translations[1 * 4 + 2], glm::vec3(0, 0.20f, 0)));  // rest offset
  // Frame 0: everything straight up from the hips at 1 m.
  CHECK(near(world(*clip, 0, "Hips"), {0, 1.0f, 0}));
  CHECK(near(world(*clip, 0, "Spine"), {0, 1.1f, 0}));
  CHECK(near(world(*clip, 0, "Head"), {0, 1.35f, 0}));
  // Frame 1: hips at x = 0.1 turned 90 degrees about Z, so +Y points to -X; the spine's
  // animated translation is 0.3 m.
  CHECK(near(world(*clip, 1, "Hips"), {0.1f, 1.0f, 0}));
  CHECK(near(world(*clip, 1, "Spine"), {-0.2f, 1.0f, 0}));
  CHECK(near(world(*clip, 1, "Neck"), {-0.4f, 1.0f, 0}));
  CHECK(near(world(*clip, 1, "Head"), {-0.45f, 1.0f, 0}));
}

TEST_CASE("BVH reader: End Site with and without a name", "[bvh]") {
  Result<Clip> clip = BvhReader::read_file(test_data("bvh/names_end_sites.bvh"), centimetres());
  REQUIRE(clip.ok());
  const Skeleton& s = clip->skeleton;
  const int leg = s.find("Left Leg");
  const int spine = s.find("Spine");
  REQUIRE(leg >= 0);
  REQUIRE(spine >= 0);
  REQUIRE(s.end_sites[leg].has_value());
  REQUIRE(s.end_sites[spine].has_value());
  CHECK(near(*s.end_sites[leg], {0, -0.40f, 0.05f}));
  CHECK(near(*s.end_sites[spine], {0, 0.20f, 0}));
  CHECK_FALSE(s.end_sites[s.find("mixamorig:Hips")].has_value());
  CHECK(clip->source.bvh_end_site_names[leg] == "LeftToe_End");
  CHECK(clip->source.bvh_end_site_names[spine].empty());
  // End sites are not joints.
  CHECK(s.num_joints() == 5);
}

TEST_CASE("BVH reader: joint names with ':', '.' and spaces are kept exactly", "[bvh]") {
  Result<Clip> clip = BvhReader::read_file(test_data("bvh/names_end_sites.bvh"), centimetres());
  REQUIRE(clip.ok());
  CHECK(clip->skeleton.names ==
        std::vector<std::string>{"Root", "mixamorig:Hips", "Left Up Leg.001", "Left Leg", "Spine"});
  CHECK(clip->skeleton.parents == std::vector<int>{kNoParent, 0, 1, 2, 1});
  CHECK(clip->name == "names_end_sites");
}

TEST_CASE("BVH reader: zero-length bones", "[bvh]") {
  Result<Clip> clip = BvhReader::read_file(test_data("bvh/names_end_sites.bvh"), centimetres());
  REQUIRE(clip.ok());
  // Left Up Leg.001 sits on the hips; its rotation (90 about X in frame 1) still turns the leg
  // below it: (0, -0.45, 0) goes to (0, 0, -0.45).
  CHECK(near(world(*clip, 0, "Left Up Leg.001"), world(*clip, 0, "mixamorig:Hips")));
  CHECK(near(world(*clip, 0, "Left Leg"), {0, 0.45f, 0}));
  CHECK(near(world(*clip, 1, "Left Up Leg.001"), {0.05f, 0.9f, 0}));
  CHECK(near(world(*clip, 1, "Left Leg"), {0.05f, 0.9f, -0.45f}));
}

TEST_CASE("BVH reader: a dummy root with CHANNELS 0", "[bvh]") {
  Result<Clip> clip = BvhReader::read_file(test_data("bvh/names_end_sites.bvh"), centimetres());
  REQUIRE(clip.ok());
  CHECK(clip->source.bvh_channel_counts[0] == 0);
  CHECK(near(clip->root_translations[0], glm::vec3(0)));
  CHECK(near(clip->root_translations[1], glm::vec3(0)));
  CHECK(clip->rotations(1)[0] == glm::quat(1, 0, 0, 0));
  // The real root, one level down, carries the trajectory.
  CHECK(near(world(*clip, 1, "mixamorig:Hips"), {0.05f, 0.9f, 0}));
}

TEST_CASE("BVH reader: numbers such as 1.2e-05, 1e-40, +3 and .5", "[bvh]") {
  const std::string text =
      two_joints("Frames: 1\nFrame Time: .0333333\n1.2e-05 100 1e-40 0 0 0 +3 .5 -2.5E+1\n");
  Result<Clip> clip = BvhReader::read_string(text, "numbers.bvh", centimetres());
  REQUIRE(clip.ok());
  CHECK(clip->root_translations[0].x == Approx(1.2e-7f).epsilon(1e-5));
  CHECK(clip->root_translations[0].z == Approx(0.0f).margin(1e-30));
  CHECK(clip->fps == 30.0);
  const glm::quat expected = glm::angleAxis(glm::radians(3.0f), glm::vec3(0, 0, 1)) *
                             glm::angleAxis(glm::radians(0.5f), glm::vec3(1, 0, 0)) *
                             glm::angleAxis(glm::radians(-25.0f), glm::vec3(0, 1, 0));
  CHECK(std::abs(glm::dot(clip->rotations(0)[1], expected)) == Approx(1.0f).margin(kTolerance));
}

TEST_CASE("BVH reader: CRLF, CR-only, tab-separated and mixed line endings", "[bvh]") {
  const std::string lf = fixture_text("six_channels.bvh");
  REQUIRE(lf.find('\r') == std::string::npos);
  Result<Clip> reference = BvhReader::read_string(lf, "lf.bvh", centimetres());
  REQUIRE(reference.ok());
  const std::vector<glm::vec3> expected = world_positions_all_frames(*reference);

  std::string mixed;
  int line = 0;
  for (char c : lf) {
    if (c != '\n') {
      mixed += c;
      continue;
    }
    mixed += (line % 3 == 0) ? "\r\n" : (line % 3 == 1 ? "\n" : "\r");
    ++line;
  }
  const std::string variants[] = {replace_all(lf, "\n", "\r\n"), replace_all(lf, "\n", "\r"),
                                  replace_all(replace_all(lf, " ", "\t"), "\t\t", "\t \t"), mixed};
  for (const std::string& text : variants) {
    Result<Clip> clip = BvhReader::read_string(text, "variant.bvh", centimetres());
    REQUIRE(clip.ok());
    CHECK(clip->skeleton.names == reference->skeleton.names);
    const std::vector<glm::vec3> positions = world_positions_all_frames(*clip);
    REQUIRE(positions.size() == expected.size());
    for (size_t i = 0; i < positions.size(); ++i) CHECK(near(positions[i], expected[i]));
  }
  // Line numbers in errors count CR-only and CRLF line ends alike: the broken frame is on
  // line 30 of the file.
  std::string broken = replace_all(lf, "10.0 100.0 0.0 90.0", "10.0 100.0 0.0 nan");
  CHECK_THAT(BvhReader::read_string(replace_all(broken, "\n", "\r"), "cr.bvh").error(),
             Catch::StartsWith("cr.bvh:30: 'nan'"));
  CHECK_THAT(BvhReader::read_string(replace_all(broken, "\n", "\r\n"), "crlf.bvh").error(),
             Catch::StartsWith("crlf.bvh:30: 'nan'"));
}

TEST_CASE("BVH reader: Frame Time is snapped to the intended rate", "[bvh]") {
  CHECK(BvhReader::snap_frame_rate(0.0333333, "0.0333333") == 30.0);
  CHECK(BvhReader::snap_frame_rate(0.041667, "0.041667") == 24.0);
  CHECK(BvhReader::snap_frame_rate(0.008333, "0.008333") == 120.0);
  CHECK(BvhReader::snap_frame_rate(0.0083333, ".0083333") == 120.0);
  CHECK(BvhReader::snap_frame_rate(0.016667, "0.016667") == 60.0);
  CHECK(BvhReader::snap_frame_rate(0.0167, "0.0167") == 60.0);  // coarse digits: still 60
  CHECK(BvhReader::snap_frame_rate(0.04, "0.04") == 25.0);
  CHECK(BvhReader::snap_frame_rate(0.0333667, "0.0333667") ==
        Approx(30000.0 / 1001).epsilon(1e-12));
  // Not near a common rate: kept as 1 / frame_time.
  CHECK(BvhReader::snap_frame_rate(0.0123, "0.0123") == Approx(1.0 / 0.0123).epsilon(1e-12));
  CHECK(BvhReader::snap_frame_rate(0.035, "0.035") == Approx(1.0 / 0.035).epsilon(1e-12));
  // Through the reader.
  Result<Clip> clip = BvhReader::read_file(test_data("bvh/names_end_sites.bvh"), centimetres());
  REQUIRE(clip.ok());
  CHECK(clip->fps == 24.0);
}

TEST_CASE("BVH reader: the unit is guessed from the character's height", "[bvh]") {
  CHECK(BvhReader::guess_metres_per_unit(1.7f) == 1.0f);
  CHECK(BvhReader::guess_metres_per_unit(0.3f) == 1.0f);
  CHECK(BvhReader::guess_metres_per_unit(30.0f) == Approx(0.0254f / 0.45f));
  CHECK(BvhReader::guess_metres_per_unit(170.0f) == 0.01f);
  CHECK(BvhReader::guess_metres_per_unit(130.0f) == 0.01f);
  // A 1.7 m actor in inches: 67 units, or 55 from the ankles to the head joint.
  CHECK(BvhReader::guess_metres_per_unit(67.0f) == 0.0254f);
  CHECK(BvhReader::guess_metres_per_unit(55.0f) == 0.0254f);
  CHECK(BvhReader::guess_metres_per_unit(40.0f) == Approx(0.0254f / 0.45f));
  CHECK(BvhReader::guess_metres_per_unit(1700.0f) == 0.001f);
  CHECK(BvhReader::guess_metres_per_unit(0.0f) == 1.0f);
  // A 1.5 m skeleton written in centimetres.
  const std::string cm = fixture_text("pose_zxy.bvh");
  Result<Clip> in_cm = BvhReader::read_string(cm, "cm.bvh");
  REQUIRE(in_cm.ok());
  CHECK(in_cm->source.metres_per_unit == 0.01f);
  // An explicit unit wins.
  ReadOptions inches;
  inches.metres_per_unit = 0.0254f;
  Result<Clip> in_inches = BvhReader::read_string(cm, "cm.bvh", inches);
  REQUIRE(in_inches.ok());
  CHECK(in_inches->source.metres_per_unit == 0.0254f);
  CHECK(in_inches->skeleton.rest_offsets[0].y == Approx(95.0f * 0.0254f));
  CHECK(in_cm->skeleton.rest_offsets[0].y == Approx(0.95f));
  // The same skeleton standing along Z (every OFFSET's y and z swapped): still centimetres,
  // where its Y extent alone (its depth) would read as the CMU unit or metres.
  std::string z_up;
  std::istringstream lines(cm);
  for (std::string line; std::getline(lines, line);) {
    const size_t at = line.find("OFFSET");
    if (at != std::string::npos) {
      std::istringstream numbers(line.substr(at + 6));
      float x = 0, y = 0, z = 0;
      numbers >> x >> y >> z;
      line = line.substr(0, at) + "OFFSET " + std::to_string(x) + " " + std::to_string(z) + " " +
             std::to_string(y);
    }
    z_up += line + "\n";
  }
  Result<Clip> standing_on_z = BvhReader::read_string(z_up, "z_up.bvh");
  REQUIRE(standing_on_z.ok());
  CHECK(standing_on_z->source.metres_per_unit == 0.01f);
  CHECK(standing_on_z->skeleton.rest_offsets[0].z == Approx(0.95f));
}

TEST_CASE("BVH reader: rotations are unit quaternions and the clip validates", "[bvh]") {
  for (const char* name : {"pose_zxy.bvh", "six_channels.bvh", "names_end_sites.bvh"}) {
    Result<Clip> clip = BvhReader::read_file(test_data(std::string("bvh/") + name), centimetres());
    REQUIRE(clip.ok());
    CHECK(clip->validate().empty());
    CHECK(clip->source.format == SourceFormat::kBvh);
    for (const glm::quat& q : clip->local_rotations)
      CHECK(glm::length(q) == Approx(1.0f).margin(1e-6));
  }
}

// ---- Shared data ----------------------------------------------------------------------------

namespace {

// The frame count a file's header states, found without the reader.
long stated_frames(const std::string& text) {
  const size_t at = text.find("Frames:");
  if (at == std::string::npos) return -1;
  return std::strtol(text.c_str() + at + 7, nullptr, 10);
}

}  // namespace

TEST_CASE("BVH reader: every bandai2 file imports with 22 joints and its stated frames",
          "[bvh][shared]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2");
  int files = 0;
  for (const char* split : {"train", "val", "test"}) {
    for (const auto& entry :
         std::filesystem::directory_iterator(styleerd::test::shared_data() / "bandai2" / split)) {
      if (entry.path().extension() != ".bvh") continue;
      INFO(entry.path().string());
      std::ifstream in(entry.path(), std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      Result<Clip> clip = BvhReader::read_string(text.str(), entry.path().string());
      REQUIRE(clip.ok());
      REQUIRE(clip->num_joints() == 22);
      CHECK(clip->skeleton.names[0] == "joint_Root");
      CHECK(clip->skeleton.names[1] == "Hips");
      CHECK(clip->num_frames() == stated_frames(text.str()));
      CHECK(clip->fps == 30.0);
      CHECK(clip->source.metres_per_unit == 0.01f);
      CHECK(clip->has_local_translations());
      ++files;
    }
  }
  CHECK(files == 1754 + 158 + 171);  // the README's train/, val/ and test/ counts
}

TEST_CASE("BVH reader: the interchange BVH files import with their quirks", "[bvh][shared]") {
  SKIP_WITHOUT_SHARED_DATA("interchange");
  struct Expected {
    const char* file;
    int joints;
    double fps;
    float metres_per_unit;
  };
  constexpr float kCmu = 0.0254f / 0.45f;
  const Expected expected[] = {{"131_01.bvh", 31, 120.0, kCmu},
                               {"neutral_01_000.bvh", 31, 120.0, kCmu},
                               {"old_13_000.bvh", 31, 120.0, kCmu},
                               {"strutting_01_000.bvh", 31, 120.0, kCmu},
                               {"m21_walk.bvh", 21, 60.0, 0.01f}};
  for (const Expected& e : expected) {
    INFO(e.file);
    const std::string path = (styleerd::test::shared_data() / "interchange" / e.file).string();
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    Result<Clip> clip = BvhReader::read_string(text.str(), path);
    REQUIRE(clip.ok());
    CHECK(clip->num_joints() == e.joints);
    CHECK(clip->num_frames() == stated_frames(text.str()));
    CHECK(clip->fps == e.fps);
    CHECK(clip->source.metres_per_unit == Approx(e.metres_per_unit));
    // A person: joints (with end sites) span 1.2 to 2.0 m in the first frame.
    std::vector<glm::vec3> p(clip->num_joints());
    std::vector<glm::quat> r(clip->num_joints());
    forward_kinematics(*clip, 0, p, r);
    float lo = p[0].y, hi = p[0].y;
    for (const glm::vec3& x : p) {
      lo = std::min(lo, x.y);
      hi = std::max(hi, x.y);
    }
    CHECK(hi - lo > 1.2f);
    CHECK(hi - lo < 2.0f);
  }
  // The Xia files have zero-length bones.
  Result<Clip> xia = BvhReader::read_file(
      (styleerd::test::shared_data() / "interchange" / "neutral_01_000.bvh").string());
  REQUIRE(xia.ok());
  const int hip_joint = xia->skeleton.find("LHipJoint");
  REQUIRE(hip_joint >= 0);
  CHECK(glm::length(xia->skeleton.rest_offsets[hip_joint]) == 0.0f);
}

// ---- Untrusted files (issue 16) -----------------------------------------------------------

TEST_CASE("BVH reader: Frame Time outside 1 to 1000 fps is refused", "[bvh][untrusted]") {
  // 1e9 s used to end stylize with std::length_error, 1000 s to run it for minutes.
  for (const char* frame_time : {"1e9", "1000", "1.5", "0.0009", "0", "-1"}) {
    INFO(frame_time);
    const std::string text = two_joints("Frames: 2\nFrame Time: " + std::string(frame_time) +
                                        "\n0 100 0 0 0 0 0 0 0\n1 100 0 0 0 0 0 0 90\n");
    CHECK(read_error(text) == "bad.bvh:18: Frame Time '" + std::string(frame_time) +
                                  "' must be a number of seconds from 0.001 to 1 (1 to 1000 fps)");
  }
  for (const char* frame_time : {"1", "0.001"}) {
    const std::string text = two_joints("Frames: 2\nFrame Time: " + std::string(frame_time) +
                                        "\n0 100 0 0 0 0 0 0 0\n1 100 0 0 0 0 0 0 90\n");
    CHECK(BvhReader::read_string(text, "ok.bvh", centimetres()).ok());
  }
}

TEST_CASE("BVH reader: numbers beyond 1e8 are refused, so every clip read can be written back",
          "[bvh][untrusted]") {
  // Finite as a double, infinite as a float: used to be read and written back as 'inf'.
  const std::string huge_offset =
      replace_all(two_joints(kTwoFrames), "OFFSET 0 50 0", "OFFSET 0 1e300 0");
  CHECK(read_error(huge_offset) ==
        "bad.bvh:8: '1e300' is not a finite number within +-1e8 (an OFFSET value)");
  const std::string huge_value =
      two_joints("Frames: 1\nFrame Time: 0.0333333\n0 100 0 0 0 0 0 0 1e9\n");
  CHECK_THAT(read_error(huge_value),
             Catch::Contains("'1e9' in frame 0 is not a finite number within +-1e8"));
  // At the limit it reads.
  const std::string at_limit =
      replace_all(two_joints(kTwoFrames), "OFFSET 0 50 0", "OFFSET 0 1e8 0");
  CHECK(BvhReader::read_string(at_limit, "ok.bvh", centimetres()).ok());
}

TEST_CASE("BVH reader: joint count and duration are bounded", "[bvh][untrusted]") {
  std::string many = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i < kMaxJoints; ++i) many += "JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 0\n}\n";
  many += "}\nMOTION\nFrames: 1\nFrame Time: 0.0333333\n\n";
  CHECK_THAT(read_error(many),
             Catch::EndsWith(": more than 10000 joints, the most this reader accepts"));
  // 40000 s at 1 fps: longer than a clip may last (1 million frames at 30 fps, 33333 s).
  std::string motion = "Frames: 40000\nFrame Time: 1\n";
  for (int f = 0; f < 40'000; ++f) motion += "0 0 0 0 0 0 0 0 0\n";
  CHECK_THAT(read_error(two_joints(motion)),
             Catch::StartsWith("bad.bvh:17: Frames: 40000 at 1.000000 fps last longer than the "
                               "33333 s this reader accepts"));
}

TEST_CASE("BVH reader: a FIFO is refused at once and messages escape control characters",
          "[bvh][untrusted]") {
  const std::filesystem::path dir = styleerd::test::temp_dir("bvh-untrusted");
  const std::string fifo = (dir / "x.bvh").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(BvhReader::read_file(fifo).error(),
             Catch::StartsWith(fifo + ": is not a regular file"));
  CHECK_THAT(read_motion(fifo).error(), Catch::StartsWith(fifo + ": is not a regular file"));
  // A joint name that would clear the terminal and set its title, with a NUL in it.
  std::string text = replace_all(two_joints(kTwoFrames), "JOINT Head",
                                 std::string("JOINT \x1b[2J\x1b]0;owned\x07\0end", 24));
  text = replace_all(text, "  OFFSET 0 50 0\n", "");
  const std::string error = read_error(text);
  CHECK(error == "bad.bvh:13: joint '\\x1b[2J\\x1b]0;owned\\x07\\x00end' has no OFFSET");
  CHECK(error.find('\x1b') == std::string::npos);
}
