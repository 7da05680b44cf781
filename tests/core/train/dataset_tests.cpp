#include "core/train/dataset.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/io/motion_file.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

namespace styleerd {
namespace {

namespace fs = std::filesystem;

// Writes fixture walks as BVH files named like bandai2 takes: {content}_{style} pairs.
fs::path write_takes(const std::string& tag,
                     const std::vector<std::pair<std::string, std::string>>& takes,
                     int frames = 40) {
  const fs::path dir = test::temp_dir(tag);
  int id = 1;
  for (const auto& [content, style] : takes) {
    Clip clip = test::walking_fixture(frames, 0.2f * id);
    char name[128];
    std::snprintf(name, sizeof(name), "dataset-2_%s_%s_%03d.bvh", content.c_str(), style.c_str(),
                  id++);
    REQUIRE(write_motion(clip, (dir / name).string()).ok());
  }
  return dir;
}

TEST_CASE("Dataset: bad folders and labels are clear errors") {
  Result<Dataset> missing = load_dataset("/nonexistent/styleerd-data");
  REQUIRE_FALSE(missing.ok());
  CHECK_THAT(missing.error(), Catch::Contains("/nonexistent/styleerd-data: not a folder"));

  const fs::path empty = test::temp_dir("dataset-empty");
  Result<Dataset> none = load_dataset(empty.string());
  REQUIRE_FALSE(none.ok());
  CHECK_THAT(none.error(), Catch::Contains("no .bvh files"));

  const fs::path dir = write_takes("dataset-unlabelled", {{"walk", "normal"}});
  fs::copy_file(dir / "dataset-2_walk_normal_001.bvh", dir / "mystery.bvh");
  Result<Dataset> unlabelled = load_dataset(dir.string());
  REQUIRE_FALSE(unlabelled.ok());
  CHECK_THAT(unlabelled.error(), Catch::Contains("mystery.bvh") && Catch::Contains("no labels"));

  const fs::path no_neutral =
      write_takes("dataset-no-neutral", {{"walk", "proud"}, {"run", "angry"}});
  Result<Dataset> n = load_dataset(no_neutral.string());
  REQUIRE_FALSE(n.ok());
  CHECK_THAT(n.error(), Catch::Contains("neutral style 'normal'"));

  const fs::path bad_bvh = test::temp_dir("dataset-bad-bvh");
  std::ofstream(bad_bvh / "dataset-2_walk_normal_001.bvh") << "HIERARCHY\nROOT Hips\n{\n";
  Result<Dataset> broken = load_dataset(bad_bvh.string());
  REQUIRE_FALSE(broken.ok());
  CHECK_THAT(broken.error(), Catch::Contains("dataset-2_walk_normal_001.bvh"));

  DatasetOptions bad_window;
  bad_window.window_frames = 1;
  CHECK_FALSE(load_dataset(dir.string(), bad_window).ok());
}

TEST_CASE("Dataset: labels.csv overrides names and must list every file") {
  const fs::path dir = write_takes("dataset-csv", {{"walk", "normal"}, {"walk", "proud"}});
  std::ofstream(dir / "labels.csv") << "file,style,content\n"
                                    << "dataset-2_walk_normal_001.bvh,normal,stroll\n";
  Result<Dataset> partial = load_dataset(dir.string());
  REQUIRE_FALSE(partial.ok());
  CHECK_THAT(partial.error(), Catch::Contains("dataset-2_walk_proud_002.bvh") &&
                                  Catch::Contains("not listed in labels.csv"));

  std::ofstream(dir / "labels.csv") << "file,style,content\n"
                                    << "dataset-2_walk_normal_001.bvh,normal,stroll\n"
                                    << "dataset-2_walk_proud_002.bvh,sad,stroll\n";
  Result<Dataset> data = load_dataset(dir.string());
  REQUIRE(data.ok());
  CHECK(data->styles == std::vector<std::string>{"normal", "sad"});
  CHECK(data->contents == std::vector<std::string>{"stroll"});
}

TEST_CASE("Dataset: vocabularies, windows and statistics") {
  const fs::path dir = write_takes(
      "dataset-good", {{"walk", "normal"}, {"run", "proud"}, {"walk", "angry"}, {"run", "normal"}});
  // One clip too short for a window.
  Clip short_clip = test::walking_fixture(10);
  REQUIRE(write_motion(short_clip, (dir / "dataset-2_walk_proud_009.bvh").string()).ok());

  DatasetOptions options;
  options.window_frames = 24;
  options.stride_frames = 8;
  Result<Dataset> data = load_dataset(dir.string(), options);
  REQUIRE(data.ok());
  CHECK(data->styles == std::vector<std::string>{"angry", "normal", "proud"});
  CHECK(data->contents == std::vector<std::string>{"run", "walk"});
  CHECK(data->neutral_index == 1);
  CHECK(data->skipped == 1);
  REQUIRE(data->clips.size() == 4);
  CHECK(data->layout.num_joints == 21);
  CHECK(data->num_frames() == 4 * 40);
  // 40 frames, windows of 24 every 8: starts 0, 8, 16 (the last one ends at the last frame).
  CHECK(data->windows.size() == 4 * 3);
  for (const DatasetWindow& w : data->windows) {
    const DatasetClip& c = data->clips[w.clip];
    CHECK(w.first_frame >= c.first_frame);
    CHECK(w.first_frame + 24 <= c.first_frame + c.num_frames);
  }
  CHECK(data->clips[1].style == 2);    // run_proud
  CHECK(data->clips[1].content == 0);  // run

  // Statistics: the mean of a dimension equals the mean of the stored rows (1e-4).
  const int dim = data->layout.frame_dim();
  REQUIRE(data->normalizer.dim() == dim);
  const int d = data->layout.position_offset() + 3 * 5 + 1;  // a joint height
  double sum = 0.0;
  for (int r = 0; r < data->num_frames(); ++r) sum += data->frames[r * dim + d];
  CHECK(data->normalizer.mean[d] == Approx(sum / data->num_frames()).margin(1e-4));

  // A stride that does not reach the end adds a window ending at the last frame.
  options.stride_frames = 10;
  Result<Dataset> strided = load_dataset(dir.string(), options);
  REQUIRE(strided.ok());
  CHECK(strided->windows.size() == 4 * 3);  // starts 0, 10, and 16
  CHECK(strided->windows[2].first_frame - strided->clips[0].first_frame == 16);

  // A fixed normalizer is used as given.
  options.fixed_normalizer = data->normalizer;
  options.fixed_normalizer->mean[0] = 42.0f;
  Result<Dataset> fixed = load_dataset(dir.string(), options);
  REQUIRE(fixed.ok());
  CHECK(fixed->normalizer.mean[0] == 42.0f);
}

TEST_CASE("Dataset: only_style reads one style's takes and spread_files keeps every content") {
  const fs::path dir = write_takes("dataset-only-style", {{"run", "normal"},
                                                          {"run", "proud"},
                                                          {"run", "normal"},
                                                          {"walk", "normal"},
                                                          {"walk", "proud"},
                                                          {"walk", "normal"}});
  // A file of another style that is not BVH at all: never read, so no error.
  std::ofstream(dir / "dataset-2_wave_proud_099.bvh") << "not a BVH file";
  DatasetOptions options;
  options.only_style = "normal";
  Result<Dataset> neutral = load_dataset(dir.string(), options);
  REQUIRE(neutral.ok());
  CHECK(neutral->styles == std::vector<std::string>{"normal"});
  CHECK(neutral->clips.size() == 4);
  CHECK(neutral->contents == std::vector<std::string>{"run", "walk"});

  options.spread_files = 2;  // the first and the third of the four, in name order
  Result<Dataset> spread = load_dataset(dir.string(), options);
  REQUIRE(spread.ok());
  REQUIRE(spread->clips.size() == 2);
  CHECK(spread->contents == std::vector<std::string>{"run", "walk"});
  CHECK_THAT(spread->clips[0].path, Catch::Contains("dataset-2_run_normal_001"));
  CHECK_THAT(spread->clips[1].path, Catch::Contains("dataset-2_walk_normal_004"));

  options.only_style = "sneaky";
  Result<Dataset> none = load_dataset(dir.string(), options);
  REQUIRE_FALSE(none.ok());
  CHECK_THAT(none.error(), Catch::Contains(dir.string()) && Catch::Contains("'sneaky'"));

  // Without only_style, the unreadable take is read and named.
  Result<Dataset> all = load_dataset(dir.string());
  REQUIRE_FALSE(all.ok());
  CHECK_THAT(all.error(), Catch::Contains("dataset-2_wave_proud_099.bvh"));
}

TEST_CASE("Dataset: the shared bandai2 train split loads") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/train");
  DatasetOptions options;
  options.name_filters = {"_walk_normal_0", "_walk_elderly_0"};
  Result<Dataset> data = load_dataset((test::shared_data() / "bandai2/train").string(), options);
  REQUIRE(data.ok());
  CHECK(data->styles == std::vector<std::string>{"elderly", "normal"});
  CHECK(data->contents == std::vector<std::string>{"walk"});
  CHECK(data->layout.num_joints == 21);
  CHECK(data->skeleton.names[0] == "Hips");
  CHECK(data->fps == Approx(30.0).margin(1e-3));
  CHECK(data->windows.size() > data->clips.size());
}

}  // namespace
}  // namespace styleerd
