// write_motion's progress and cancel (core/motion/job_progress.h), for each writer: the
// frames reported in rising steps up to the clip's, the same bytes as without a job, and a
// cancel at frame k that stops before the end, makes no file and leaves an existing one as
// it was (no temporary file left in the folder either).
#include "core/io/motion_file.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/test_paths.h"

using namespace styleerd;

namespace {

Clip long_walk(int frames) {
  Clip clip = test::swinging_clip(test::cmu_like_skeleton(), frames, 30.0);
  clip.name = "long_walk";
  return clip;
}

}  // namespace

TEST_CASE("write_motion reports every frame and writes the same bytes with a job") {
  const std::filesystem::path dir = test::temp_dir("motion-file-progress");
  const Clip clip = long_walk(3000);
  for (const char* ext : {".bvh", ".gltf", ".glb"}) {
    INFO(ext);
    const std::string plain = (dir / (std::string("plain") + ext)).string();
    const std::string watched = (dir / (std::string("watched") + ext)).string();
    REQUIRE(write_motion(clip, plain).ok());
    JobProgress job;
    job.add_total(clip.num_frames());
    std::vector<int64_t> seen;
    job.on_report = [&](int64_t done) { seen.push_back(done); };
    REQUIRE(write_motion(clip, watched, &job).ok());
    CHECK(job.done() == clip.num_frames());
    CHECK(job.fraction() == 1.0);
    REQUIRE(seen.size() > 2);
    for (size_t i = 1; i < seen.size(); ++i) CHECK(seen[i] > seen[i - 1]);
    CHECK(test::file_bytes(watched) == test::file_bytes(plain));
  }
}

TEST_CASE("write_motion cancelled mid-clip: no file, an existing one unchanged, no leftovers") {
  const std::filesystem::path dir = test::temp_dir("motion-file-cancel");
  const Clip clip = long_walk(3000);
  for (const char* ext : {".bvh", ".gltf", ".glb"}) {
    INFO(ext);
    // A new file: cancelled at about frame 1000 of 3000.
    const std::string fresh = (dir / (std::string("fresh") + ext)).string();
    JobProgress job;
    job.on_report = [&](int64_t done) {
      if (done >= 1000) job.cancel();
    };
    Status s = write_motion(clip, fresh, &job);
    REQUIRE_FALSE(s.ok());
    CHECK(is_cancelled(s));
    CHECK(s.error() == kCancelledMessage);  // a status, not a problem of the file
    CHECK(job.done() < clip.num_frames());
    CHECK_FALSE(std::filesystem::exists(fresh));

    // Over an existing file: it keeps its bytes.
    const std::string existing = (dir / (std::string("existing") + ext)).string();
    REQUIRE(write_motion(long_walk(40), existing).ok());
    const std::string before = test::file_bytes(existing);
    JobProgress again;
    again.on_report = [&](int64_t done) {
      if (done >= 1000) again.cancel();
    };
    CHECK(is_cancelled(write_motion(clip, existing, &again)));
    CHECK(test::file_bytes(existing) == before);

    // Cancelled before it starts: nothing is written at all.
    JobProgress early;
    early.cancel();
    CHECK(is_cancelled(write_motion(clip, fresh, &early)));
    CHECK(early.done() == 0);
    CHECK_FALSE(std::filesystem::exists(fresh));
  }
  // Only the three existing files: no temporary file of a cancelled write is left.
  CHECK(test::file_names(dir) ==
        std::vector<std::string>{"existing.bvh", "existing.glb", "existing.gltf"});
}

TEST_CASE("write_motion with a job still refuses a bad path or extension, as a failure") {
  const std::filesystem::path dir = test::temp_dir("motion-file-refusal");
  JobProgress job;
  Status s = write_motion(long_walk(40), (dir / "out.fbx").string(), &job);
  REQUIRE_FALSE(s.ok());
  CHECK_FALSE(is_cancelled(s));
  CHECK_THAT(s.error(), Catch::Contains("unknown file type"));
  s = write_motion(long_walk(40), (dir / "no/such/out.bvh").string(), &job);
  REQUIRE_FALSE(s.ok());
  CHECK_FALSE(is_cancelled(s));
  CHECK_THAT(s.error(), Catch::Contains("does not exist"));
}
