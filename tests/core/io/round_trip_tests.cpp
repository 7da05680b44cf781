// The round-trip guarantee (issue 16, item 7) over our corpus of motion files: every file of
// tests/fuzz/seeds/{bvh,gltf} (the fuzz targets' seeds, with the inputs of past fuzz
// findings) and tests/data/{bvh,gltf} that a reader accepts is written by our writer and read
// back as the same clip (tests/core/io/round_trip.h), or the writer refuses it with a message
// naming a file and writes nothing. The fuzz targets check the same property on every input
// they generate (tests/fuzz/fuzz_bvh.cpp, fuzz_gltf.cpp).
#include "tests/core/io/round_trip.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/io/motion_file.h"
#include "tests/test_paths.h"

using namespace styleerd;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> corpus(const std::vector<std::string>& folders) {
  std::vector<fs::path> files;
  for (const std::string& folder : folders) {
    for (const fs::directory_entry& e : fs::directory_iterator(test::source_dir() / folder)) {
      const std::string ext = file_extension(e.path().string());
      if (ext == ".bvh" || ext == ".gltf" || ext == ".glb") files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct Tally {
  int accepted = 0;
  int written = 0;
};

// Reads `in`; when the reader accepts it, writes it as `out_name` and reads that back.
void check_round_trip(const fs::path& in, const fs::path& dir, const std::string& out_name,
                      Tally* tally) {
  Result<Clip> clip = read_motion(in.string());
  if (!clip) return;  // a malformed fixture: the readers' own tests check its message
  ++tally->accepted;
  const std::string out = (dir / out_name).string();
  fs::remove(out);
  if (Status written = write_motion(*clip, out); !written) {
    INFO(written.error());
    CHECK((written.error().find(in.string()) != std::string::npos ||
           written.error().find(out) != std::string::npos));
    CHECK_FALSE(fs::exists(out));
    return;
  }
  ++tally->written;
  ReadOptions same;
  same.metres_per_unit = clip->source.metres_per_unit;
  same.sample_fps = clip->fps;
  Result<Clip> again = read_motion(out, same);
  INFO(again.error());
  REQUIRE(again.ok());
  CHECK(test::round_trip_difference(*clip, *again) == "");
}

}  // namespace

TEST_CASE("Round trip: every corpus file a reader accepts is written and read back the same",
          "[round-trip][untrusted]") {
  const fs::path dir = test::temp_dir("round-trip-corpus");
  Tally bvh, gltf;
  for (const fs::path& file : corpus({"tests/fuzz/seeds/bvh", "tests/data/bvh"})) {
    INFO(file.string());
    check_round_trip(file, dir, "out.bvh", &bvh);
  }
  for (const fs::path& file : corpus({"tests/fuzz/seeds/gltf", "tests/data/gltf"})) {
    INFO(file.string());
    check_round_trip(file, dir, "out.glb", &gltf);
    check_round_trip(file, dir, "out.gltf", &gltf);
  }
  // The corpus is there and mostly readable (a wrong folder would pass vacuously).
  CHECK(bvh.accepted >= 10);
  CHECK(bvh.written == bvh.accepted);
  CHECK(gltf.accepted >= 2 * 8);
  CHECK(gltf.written == gltf.accepted);
}

namespace {

Clip two_joint_clip() {
  Clip clip;
  clip.name = "arm";
  clip.skeleton.add_joint("root", kNoParent, {0, 1, 0});
  clip.skeleton.add_joint("hand", 0, {0.5f, 0, 0});
  clip.resize(3);
  for (int f = 0; f < 3; ++f) {
    clip.rotations(f)[0] = glm::angleAxis(0.1f * f, glm::vec3(0, 1, 0));
    clip.rotations(f)[1] = glm::angleAxis(0.2f * f, glm::vec3(1, 0, 0));
  }
  return clip;
}

}  // namespace

TEST_CASE("round_trip_difference: finds each kind of change, and forgives rounding",
          "[round-trip]") {
  const Clip a = two_joint_clip();
  CHECK(test::round_trip_difference(a, a) == "");
  Clip b = a;
  b.root_translations[1].x += 1e-5f;  // within 1e-3 of the unit
  CHECK(test::round_trip_difference(a, b) == "");
  b.root_translations[1].x += 0.01f;
  CHECK_THAT(test::round_trip_difference(a, b), Catch::StartsWith("joint 0 at frame 1 moved"));
  b = a;
  b.rotations(2)[1] = glm::angleAxis(0.25f, glm::vec3(1, 0, 0));  // a leaf: no position moves
  CHECK_THAT(test::round_trip_difference(a, b),
             Catch::StartsWith("the rotation of joint 1 at frame 2"));
  b = a;
  b.rotations(2)[1] = -b.rotations(2)[1];  // the same rotation
  CHECK(test::round_trip_difference(a, b) == "");
  b = a;
  b.skeleton.names[1] = "Hand";
  CHECK(test::round_trip_difference(a, b) == "joint 1 'hand' became 'Hand'");
  b = a;
  b.resize(2);
  CHECK(test::round_trip_difference(a, b) == "3 frames became 2");
  b = a;
  b.fps = 30.001;
  CHECK_THAT(test::round_trip_difference(a, b), Catch::StartsWith("the rate"));
}
