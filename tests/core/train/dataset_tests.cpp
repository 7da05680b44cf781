#include "core/train/dataset.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/io/motion_file.h"
#include "core/motion/mirror.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

namespace styleerd {
namespace {

namespace fs = std::filesystem;

// Writes fixture walks as BVH files named like bandai2 takes: {content}_{style} pairs.
// With `symmetric`, test::symmetric_walking_fixture.
fs::path write_takes(const std::string& tag,
                     const std::vector<std::pair<std::string, std::string>>& takes, int frames = 40,
                     bool symmetric = false) {
  const fs::path dir = test::temp_dir(tag);
  int id = 1;
  for (const auto& [content, style] : takes) {
    Clip clip = symmetric ? test::symmetric_walking_fixture(frames, 0.2f * id)
                          : test::walking_fixture(frames, 0.2f * id);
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

// Every mirrored clip's joint positions (root-relative, heading frame) and velocities are the
// reflection (x -> -x) of its original's partner joints', and its contacts are the other
// foot's; the worst difference over all of them, metres or metres per second.
float worst_mirror_mismatch(const Dataset& data, std::vector<int> partners) {
  const FeatureLayout& l = data.layout;
  const int dim = l.frame_dim();
  float worst = 0.0f;
  for (const DatasetClip& mirrored : data.clips) {
    if (!mirrored.mirrored) continue;
    const auto original =
        std::find_if(data.clips.begin(), data.clips.end(),
                     [&](const DatasetClip& c) { return !c.mirrored && c.path == mirrored.path; });
    REQUIRE(original != data.clips.end());
    REQUIRE(original->num_frames == mirrored.num_frames);
    for (int k = 0; k < mirrored.num_frames; ++k) {
      const float* a = data.frames.data() + static_cast<size_t>(original->first_frame + k) * dim;
      const float* b = data.frames.data() + static_cast<size_t>(mirrored.first_frame + k) * dim;
      for (int j = 0; j < l.num_joints; ++j) {
        for (const int offset : {l.position_offset(), l.velocity_offset()}) {
          const float* from = a + offset + 3 * partners[j];
          const float* to = b + offset + 3 * j;
          worst = std::max({worst, std::abs(to[0] + from[0]), std::abs(to[1] - from[1]),
                            std::abs(to[2] - from[2])});
        }
      }
      const float* ca = a + l.contact_offset();
      const float* cb = b + l.contact_offset();
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(cb[c] - ca[(c + 2) % 4]));
    }
  }
  return worst;
}

TEST_CASE("Dataset: mirror adds every take mirrored, its left and right swapped") {
  const fs::path dir = write_takes("dataset-mirror",
                                   {{"walk-turn-left", "normal"},
                                    {"walk-turn-right", "normal"},
                                    {"walk", "proud"},
                                    {"raise-up-left-hand", "proud"}},
                                   40, true);
  Result<Dataset> plain = load_dataset(dir.string());
  REQUIRE(plain.ok());
  DatasetOptions options;
  options.mirror = true;
  Result<Dataset> data = load_dataset(dir.string(), options);
  INFO((data.ok() ? std::string() : data.error()));
  REQUIRE(data.ok());
  CHECK(data->contents == plain->contents);
  CHECK(data->styles == plain->styles);
  // raise-up-left-hand has no raise-up-right-hand among the labels: not mirrored.
  CHECK(data->unmirrored == 1);
  REQUIRE(data->clips.size() == 7);
  CHECK(data->windows.size() == plain->windows.size() * 7 / 4);
  // Files in name order: raise-up-left-hand (not mirrored), walk-turn-left, walk-turn-right,
  // walk; then the three mirrors in the same order.
  auto content = [&](const DatasetClip& c) { return data->contents[c.content]; };
  for (size_t c = 0; c < 4; ++c) CHECK_FALSE(data->clips[c].mirrored);
  for (size_t c = 4; c < 7; ++c) {
    CHECK(data->clips[c].mirrored);
    CHECK(data->clips[c].path == data->clips[c - 3].path);
    CHECK(data->clips[c].style == data->clips[c - 3].style);
  }
  CHECK(content(data->clips[1]) == "walk-turn-left");
  CHECK(content(data->clips[4]) == "walk-turn-right");
  CHECK(content(data->clips[5]) == "walk-turn-left");
  CHECK(content(data->clips[6]) == "walk");
  Result<std::vector<int>> partners = mirror_partners(data->skeleton);
  REQUIRE(partners.ok());
  CHECK(worst_mirror_mismatch(*data, *partners) < 1e-4f);
  // The mirror is in the statistics.
  CHECK(data->normalizer.mean != plain->normalizer.mean);
}

TEST_CASE("Dataset: speeds add every take played faster and slower") {
  const fs::path dir = write_takes("dataset-speeds", {{"walk", "normal"}, {"run", "proud"}}, 40);
  Result<Dataset> plain = load_dataset(dir.string());
  REQUIRE(plain.ok());
  DatasetOptions options;
  options.speeds = {0.8, 1.25};
  Result<Dataset> data = load_dataset(dir.string(), options);
  REQUIRE(data.ok());
  REQUIRE(data->clips.size() == 6);
  CHECK(data->styles == plain->styles);
  const FeatureLayout& l = data->layout;
  const int dim = l.frame_dim();
  // Mean root-relative hand speed over a clip, m/s (velocities are world, in the heading frame).
  auto mean_speed = [&](const DatasetClip& c) {
    double total = 0.0;
    for (int k = 0; k < c.num_frames; ++k) {
      const float* v =
          data->frames.data() + static_cast<size_t>(c.first_frame + k) * dim + l.velocity_offset();
      total += std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);  // the root's
    }
    return total / c.num_frames;
  };
  for (size_t c = 0; c < 2; ++c) {
    const DatasetClip& original = data->clips[c];
    const DatasetClip& slower = data->clips[2 + c];
    const DatasetClip& faster = data->clips[4 + c];
    CHECK(original.speed == 1.0);
    CHECK(slower.speed == 0.8);
    CHECK(faster.speed == 1.25);
    CHECK(slower.path == original.path);
    CHECK(slower.style == original.style);
    CHECK(faster.content == original.content);
    // 40 frames over 1.3 s: 1.625 s at 0.8x, 1.04 s at 1.25x.
    CHECK(slower.num_frames == 49);
    CHECK(faster.num_frames == 32);
    CHECK(mean_speed(slower) / mean_speed(original) == Approx(0.8).epsilon(0.05));
    CHECK(mean_speed(faster) / mean_speed(original) == Approx(1.25).epsilon(0.05));
  }
  for (const double bad : {1.0, 0.3, 2.5}) {
    DatasetOptions wrong;
    wrong.speeds = {bad};
    Result<Dataset> refused = load_dataset(dir.string(), wrong);
    REQUIRE_FALSE(refused.ok());
    CHECK_THAT(refused.error(), Catch::Contains("speed"));
  }
}

TEST_CASE("Dataset: bandai2 takes mirror in the data's own joint frames") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/train");
  DatasetOptions options;
  options.name_filters = {"_walk-turn-left_normal_00", "_walk-turn-right_normal_00",
                          "_raise-up-left-hand_elderly_00", "_raise-up-right-hand_elderly_00"};
  options.mirror = true;
  Result<Dataset> data = load_dataset((test::shared_data() / "bandai2/train").string(), options);
  REQUIRE(data.ok());
  CHECK(data->unmirrored == 0);
  REQUIRE(data->clips.size() >= 8);
  Result<std::vector<int>> partners = mirror_partners(data->skeleton);
  REQUIRE(partners.ok());
  // Its two sides differ by up to 0.4 mm a bone (its offsets), so by a few mm at the hands.
  CHECK(worst_mirror_mismatch(*data, *partners) < 5e-3f);
  // The mirrored rotations lie where the originals' do: their mean distance from the
  // originals' statistics (|z| per rotation value) is close to the originals' own. A joint
  // frame mirrored half a turn off would put them several deviations away.
  DatasetOptions plain_options = options;
  plain_options.mirror = false;
  Result<Dataset> plain =
      load_dataset((test::shared_data() / "bandai2/train").string(), plain_options);
  REQUIRE(plain.ok());
  const FeatureLayout& l = data->layout;
  const int dim = l.frame_dim();
  auto mean_z = [&](bool mirrored) {
    double total = 0.0;
    long count = 0;
    for (const DatasetClip& c : data->clips) {
      if (c.mirrored != mirrored) continue;
      for (int k = 0; k < c.num_frames; ++k) {
        const float* row = data->frames.data() + static_cast<size_t>(c.first_frame + k) * dim;
        for (int d = l.rotation_offset(); d < l.rotation_offset() + 4 * l.num_joints; ++d) {
          total += std::abs(row[d] - plain->normalizer.mean[d]) / plain->normalizer.std[d];
          ++count;
        }
      }
    }
    return total / static_cast<double>(count);
  };
  const double own = mean_z(false), mirrored = mean_z(true);
  INFO("mean |z| of rotations: originals " << own << ", mirrored " << mirrored);
  CHECK(mirrored < 1.3 * own);
}

}  // namespace
}  // namespace styleerd
