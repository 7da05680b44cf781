#include "core/train/teacher.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/io/atomic_file.h"
#include "core/io/motion_file.h"
#include "core/model/model_weights.h"
#include "core/model/networks.h"
#include "core/model/stylizer.h"
#include "core/train/trainer.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

namespace styleerd {
namespace {

namespace fs = std::filesystem;

std::string default_model() {
  return (test::source_dir() / "assets/models/styleerd_default.model").string();
}

float max_difference(const std::vector<float>& a, const std::vector<float>& b) {
  REQUIRE(a.size() == b.size());
  float worst = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

float max_difference(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<float>();
}

// Output frame vectors of `stylizer` for `control` over its prepared clip.
std::vector<float> features_of(Stylizer& stylizer, const StyleControl& control) {
  std::vector<float> out(static_cast<size_t>(stylizer.prepared_num_frames()) *
                         stylizer.layout().frame_dim());
  REQUIRE(stylizer.stylize_features(StyleCurve::constant(control), out).ok());
  return out;
}

// Every transfer among the old styles, by the fast path: the same within 1e-6 in `taught` as
// in `original`, from a neutral and from a styled input; and the new style as `copy_from`.
void check_old_styles_kept(const ModelFile& original_file, const ModelFile& taught_file,
                           const std::string& name, const std::string& copy_from) {
  auto original_model = StylizerModel::from_file(original_file, "original");
  auto taught_model = StylizerModel::from_file(taught_file, "taught");
  REQUIRE(original_model.ok());
  REQUIRE(taught_model.ok());
  Stylizer original(*original_model), taught(*taught_model);
  const Clip clip = test::walking_fixture(50, 0.3f);
  const std::vector<std::string>& styles = original_file.styles;
  for (const std::string& input : {original_file.neutral_style, styles.front(), styles.back()}) {
    const int content = 1;
    REQUIRE(original.prepare(clip, original.find_style(input), content).ok());
    REQUIRE(taught.prepare(clip, taught.find_style(input), content).ok());
    auto in_taught = [&](const std::string& s) { return taught.find_style(s); };
    for (const std::string& a : styles) {
      INFO("input " << input << ", target " << a);
      const StyleControl old_control{original.find_style(a), 1.0f, -1, 0.0f};
      const StyleControl new_control{in_taught(a), 1.0f, -1, 0.0f};
      CHECK(max_difference(features_of(original, old_control), features_of(taught, new_control)) <=
            1e-6f);
      // Intensity and a mix with another old style.
      const std::string& b = styles[(original.find_style(a) + 2) % styles.size()];
      const StyleControl old_mix{original.find_style(a), 0.6f, original.find_style(b), 0.4f};
      const StyleControl new_mix{in_taught(a), 0.6f, in_taught(b), 0.4f};
      CHECK(max_difference(features_of(original, old_mix), features_of(taught, new_mix)) <= 1e-6f);
    }
    // The new style starts as a copy of copy_from.
    CHECK(max_difference(features_of(original, {original.find_style(copy_from), 1.0f, -1, 0.0f}),
                         features_of(taught, {taught.find_style(name), 1.0f, -1, 0.0f})) <= 1e-6f);
  }
}

// The same through LibTorch: forward passes of both generators on random normalized inputs
// (rotations within 1e-6, velocities within 1e-6 of their magnitude).
void check_old_styles_kept_torch(const ModelFile& original_file, const ModelFile& taught_file) {
  StyleErd original(original_file), taught(taught_file);
  REQUIRE(load_generator_weights(original, original_file.weights, "original").ok());
  REQUIRE(load_generator_weights(taught, taught_file.weights, "taught").ok());
  torch::NoGradGuard no_grad;
  torch::manual_seed(3);
  const int B = 3, T = 20;
  const torch::Tensor x = torch::randn({B, T, original_file.layout.frame_dim()});
  const int nS = static_cast<int>(original_file.styles.size());
  const int nC = static_cast<int>(original_file.contents.size());
  const torch::Tensor content =
      torch::one_hot(torch::tensor({0, 1, nC - 1}, torch::kInt64), nC).to(torch::kFloat32);
  // Old vocabulary -> new: a column per old style at its new place.
  auto widen = [&](const torch::Tensor& w) {
    torch::Tensor out = torch::zeros({w.size(0), nS + 1});
    for (int s = 0; s < nS; ++s) {
      out.select(1, taught_file.style_index(original_file.styles[s])).copy_(w.select(1, s));
    }
    return out;
  };
  for (int input = 0; input < nS; ++input) {
    const torch::Tensor style_in =
        torch::one_hot(torch::full({B}, input, torch::kInt64), nS).to(torch::kFloat32);
    for (int target = 0; target < nS; ++target) {
      INFO("input " << original_file.styles[input] << ", target " << original_file.styles[target]);
      torch::Tensor weights = torch::zeros({B, nS});
      weights.select(1, target).fill_(0.7f);
      weights.select(1, original_file.neutral_index()).add_(0.3f);
      const GeneratorOutput a = original->forward(x, style_in, content, weights);
      const GeneratorOutput b = taught->forward(x, widen(style_in), content, widen(weights));
      CHECK(max_difference(a.rotations, b.rotations) <= 1e-6f);
      // Velocities reach |4| in normalized units, where torch's BLAS, summing a product of
      // one more (zero-weighted) column in another order, differs by float rounding: within
      // 1e-6 of the magnitude.
      const float scale = std::max(1.0f, a.velocities_norm.abs().max().item<float>());
      CHECK(max_difference(a.velocities_norm, b.velocities_norm) <= 1e-6f * scale);
    }
  }
}

TEST_CASE("add_style: every old style's transfer is kept wherever the new one sorts") {
  Result<ModelFile> original = read_model_file(default_model());
  REQUIRE(original.ok());
  // First (every index moves, the neutral one too), between two (after masculine, before the
  // neutral style) and last.
  for (const std::string name : {"angry", "mellow", "zany"}) {
    INFO(name);
    const std::string copy_from = "elderly";
    Result<ModelFile> taught = add_style(*original, name, original->style_index(copy_from));
    REQUIRE(taught.ok());
    std::vector<std::string> expected = original->styles;
    expected.push_back(name);
    std::sort(expected.begin(), expected.end());
    CHECK(taught->styles == expected);
    CHECK(taught->contents == original->contents);
    CHECK(taught->format_version == original->format_version);
    CHECK(taught->validate().empty());
    // It writes and reads back as a model file.
    const fs::path dir = test::temp_dir("teacher-add-style");
    REQUIRE(write_model_file(*taught, (dir / "t.model").string()).ok());
    REQUIRE(read_model_file((dir / "t.model").string()).ok());
    check_old_styles_kept(*original, *taught, name, copy_from);
    check_old_styles_kept_torch(*original, *taught);
  }
}

TEST_CASE("add_style: bad names, starting styles and weights are errors") {
  Result<ModelFile> original = read_model_file(default_model());
  REQUIRE(original.ok());
  const int elderly = original->style_index("elderly");
  CHECK_THAT(add_style(*original, "elderly", elderly).error(), Catch::Contains("already has"));
  CHECK_THAT(add_style(*original, "", elderly).error(), Catch::Contains("style name"));
  CHECK_THAT(add_style(*original, "two words", elderly).error(), Catch::Contains("style name"));
  CHECK_THAT(add_style(*original, "../x", elderly).error(), Catch::Contains("style name"));
  CHECK_THAT(add_style(*original, "angry", original->neutral_index()).error(),
             Catch::Contains("non-neutral"));
  CHECK_FALSE(add_style(*original, "angry", -1).ok());
  CHECK_FALSE(add_style(*original, "angry", static_cast<int>(original->styles.size())).ok());
  ModelFile broken = *original;
  broken.weights = broken.weights.substr(0, broken.weights.size() / 2);
  CHECK_FALSE(add_style(broken, "angry", elderly).ok());
}

// A tiny trained model (with its checkpoint), a folder of its neutral takes and clips of a
// new style that leans forward.
struct TinySetup {
  fs::path model, neutral_dir;
  std::vector<std::string> clips;
};

Clip leaning_walk(int frames, float turn, float lean, bool symmetric = false) {
  Clip clip = symmetric ? test::symmetric_walking_fixture(frames, turn)
                        : test::walking_fixture(frames, turn);
  const int spine = clip.skeleton.find("Spine");
  for (int f = 0; f < clip.num_frames(); ++f) {
    glm::quat& q = clip.rotations(f)[spine];
    q = glm::angleAxis(lean, glm::vec3(1, 0, 0)) * q;
  }
  return clip;
}

// Folders named after `tag`, so tests run at the same time do not share them. With
// `symmetric`, the walks swing both legs and both arms alike (mirrorable data).
TinySetup tiny_setup(const std::string& tag, bool symmetric = false) {
  TinySetup setup;
  setup.neutral_dir = test::temp_dir(tag + "-neutral");
  int id = 1;
  for (const std::string style : {"normal", "proud"}) {
    for (const std::string content : {"walk", "run"}) {
      const Clip clip = leaning_walk(48, 0.15f * id, style == "proud" ? -0.5f : 0.0f, symmetric);
      const std::string name = "dataset-2_" + content + "_" + style + "_00" + std::to_string(id++);
      REQUIRE(write_motion(clip, (setup.neutral_dir / (name + ".bvh")).string()).ok());
    }
  }
  const fs::path dir = test::temp_dir(tag + "-model");
  setup.model = dir / "tiny.model";
  TrainOptions train;
  train.data_dir = setup.neutral_dir.string();
  train.out_path = setup.model.string();
  train.epochs = 1;
  train.classifier_epochs = 1;
  train.batch_size = 6;
  train.progress = false;
  REQUIRE(train_model(train).ok());
  const fs::path clips = test::temp_dir(tag + "-clips");
  // A content the model knows (by name) and one it does not (no labels in the name).
  setup.clips = {(clips / "dataset-1_walk_sneaky_001.bvh").string(),
                 (clips / "my_sneaky_take.bvh").string()};
  REQUIRE(write_motion(leaning_walk(40, 0.1f, 0.7f, symmetric), setup.clips[0]).ok());
  REQUIRE(write_motion(leaning_walk(36, 0.4f, 0.7f, symmetric), setup.clips[1]).ok());
  return setup;
}

TeachOptions tiny_options(const TinySetup& setup, const fs::path& out) {
  TeachOptions o;
  o.model_path = setup.model.string();
  o.clip_paths = setup.clips;
  o.name = "sneaky";
  o.neutral_dir = setup.neutral_dir.string();
  o.out_path = out.string();
  o.steps = 6;
  o.batch_size = 4;
  o.eval_every = 3;
  o.eval_windows = 8;
  o.classifier_epochs = 1;
  o.progress = false;
  return o;
}

// The values of a parameter in a model file's weights.
std::vector<float> weight(const ModelFile& file, const std::string& name) {
  Result<std::vector<NamedTensor>> parsed = parse_weights(file.weights, "test");
  REQUIRE(parsed.ok());
  for (const NamedTensor& t : *parsed) {
    if (t.name == name) return t.values;
  }
  FAIL("no parameter " << name);
  return {};
}

TEST_CASE("teach_style: trains only the new style and keeps every old one") {
  const TinySetup setup = tiny_setup("teacher-train");
  const fs::path out = test::temp_dir("teacher-out") / "taught.model";
  for (const bool from_checkpoint : {true, false}) {
    INFO("from the checkpoint: " << from_checkpoint);
    fs::remove(out);
    TeachOptions o = tiny_options(setup, out);
    o.use_checkpoint = from_checkpoint;
    std::vector<int> steps_seen;
    o.on_step = [&](int step, int steps) {
      CHECK(steps == 6);
      steps_seen.push_back(step);
    };
    Result<TeachSummary> summary = teach_style(o);
    REQUIRE(summary.ok());
    CHECK(summary->from_checkpoint == from_checkpoint);
    CHECK(summary->steps == 6);
    CHECK(steps_seen == std::vector<int>{1, 2, 3, 4, 5, 6});
    CHECK_FALSE(summary->cancelled);
    CHECK(summary->copied_from == "proud");  // the only non-neutral style
    CHECK(summary->style_distances.size() == 1);
    CHECK(summary->neutral_takes == 2);
    REQUIRE(summary->clips.size() == 2);
    CHECK(summary->clips[0].content == "walk");
    CHECK(summary->clips[0].content_source == "file name");
    CHECK_THAT(summary->clips[1].content_source, Catch::Contains("nearest known content"));
    CHECK(summary->clips[1].frames == 36);
    CHECK(summary->clips[1].windows > 1);
    CHECK_FALSE(fs::exists(out.string() + ".ckpt.model"));  // removed once written

    Result<ModelFile> original = read_model_file(setup.model.string());
    Result<ModelFile> taught = read_model_file(out.string());
    REQUIRE(original.ok());
    REQUIRE(taught.ok());
    CHECK(taught->styles == std::vector<std::string>{"normal", "proud", "sneaky"});
    CHECK(summary->style_index == 2);
    check_old_styles_kept_torch(*original, *taught);
    // Trained: the new branch and the new columns moved from their copies of proud's.
    const std::vector<float> proud = weight(*taught, "style_branches.0.lstm.weight_ih_l0");
    const std::vector<float> sneaky = weight(*taught, "style_branches.1.lstm.weight_ih_l0");
    CHECK(max_difference(proud, weight(*original, "style_branches.0.lstm.weight_ih_l0")) == 0.0f);
    CHECK(max_difference(proud, sneaky) > 0.0f);
    // Frozen: every other column of the decoder's first layer is the original's, bit for bit.
    const std::vector<float> dec_old = weight(*original, "decoder.fc1.weight");
    const std::vector<float> dec_new = weight(*taught, "decoder.fc1.weight");
    const size_t cols_old = 32 + 2, cols_new = 32 + 3;
    REQUIRE(dec_old.size() / cols_old == dec_new.size() / cols_new);
    bool column_moved = false;
    for (size_t r = 0; r < dec_old.size() / cols_old; ++r) {
      for (size_t c = 0; c < cols_old; ++c) {
        REQUIRE(dec_new[r * cols_new + c] == dec_old[r * cols_old + c]);
      }
      column_moved |= dec_new[r * cols_new + 34] != dec_old[r * cols_old + 33];
    }
    CHECK(column_moved);
    // The fast path loads it and stylizes to the new style.
    Result<std::unique_ptr<Stylizer>> stylizer = Stylizer::load(out.string());
    REQUIRE(stylizer.ok());
    CHECK((*stylizer)->find_style("sneaky") == 2);
  }
}

TEST_CASE("teach_style: mirror teaches from each clip and its mirror image") {
  const TinySetup setup = tiny_setup("teacher-mirror", true);
  const fs::path out = test::temp_dir("teacher-mirror-out") / "taught.model";
  TeachOptions o = tiny_options(setup, out);
  o.mirror = true;
  Result<TeachSummary> summary = teach_style(o);
  INFO((summary.ok() ? std::string() : summary.error()));
  REQUIRE(summary.ok());
  REQUIRE(summary->clips.size() == 4);
  CHECK(summary->clips[0].path == setup.clips[0]);
  CHECK(summary->clips[1].path == setup.clips[0] + " (mirrored)");
  CHECK(summary->clips[1].frames == summary->clips[0].frames);
  CHECK(summary->clips[1].windows == summary->clips[0].windows);
  CHECK(summary->clips[1].content == "walk");
  CHECK(summary->clips[1].content_source == "file name");
  CHECK(summary->clips[3].path == setup.clips[1] + " (mirrored)");
  CHECK(fs::exists(out));

  // A model whose data does not stand symmetric (the fixture bends one knee only) cannot
  // mirror: a clear error, and nothing written.
  const TinySetup lopsided = tiny_setup("teacher-mirror-lopsided");
  const fs::path not_written = test::temp_dir("teacher-mirror-lopsided-out") / "taught.model";
  TeachOptions bad = tiny_options(lopsided, not_written);
  bad.mirror = true;
  Result<TeachSummary> refused = teach_style(bad);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(),
             Catch::Contains("teach --mirror") && Catch::Contains("cannot mirror"));
  CHECK_FALSE(fs::exists(not_written));
}

TEST_CASE("teach_style: the statistics term matches the clips per content and keeps old styles") {
  const TinySetup setup = tiny_setup("teacher-stats");
  const fs::path out = test::temp_dir("teacher-stats-out") / "taught.model";
  TeachOptions o = tiny_options(setup, out);
  o.steps = 30;
  o.lr_generator = 1e-2;
  o.w_rec = o.w_adv = o.w_per = o.w_content = 0.0;  // the statistics term alone
  o.w_stats = 1.0;
  o.stats_batch = 3;
  Result<TeachSummary> summary = teach_style(o);
  REQUIRE(summary.ok());
  // Both clips' contents have neutral windows: one group each, none pooled.
  std::vector<std::string> contents = summary->stats_contents;
  std::sort(contents.begin(), contents.end());
  REQUIRE_FALSE(contents.empty());
  CHECK(std::find(contents.begin(), contents.end(), "walk") != contents.end());
  CHECK(std::find(contents.begin(), contents.end(), "(pooled)") == contents.end());
  CHECK(summary->stats_first > 0.0);
  CHECK(summary->stats_last < summary->stats_first);  // it learns to match them
  Result<ModelFile> original = read_model_file(setup.model.string());
  Result<ModelFile> taught = read_model_file(out.string());
  REQUIRE(original.ok());
  REQUIRE(taught.ok());
  check_old_styles_kept_torch(*original, *taught);

  // At random intensities too: the same first draws plus a second, non-negative term.
  TeachOptions with_alphas = o;
  with_alphas.steps = 2;
  TeachOptions alpha_one = with_alphas;
  with_alphas.stats_alphas = true;
  Result<TeachSummary> at_one = teach_style(alpha_one);
  Result<TeachSummary> at_alphas = teach_style(with_alphas);  // written last: read below
  REQUIRE(at_alphas.ok());
  REQUIRE(at_one.ok());
  CHECK(at_alphas->stats_first > at_one->stats_first);
  Result<ModelFile> taught_alphas = read_model_file(out.string());
  REQUIRE(taught_alphas.ok());
  check_old_styles_kept_torch(*original, *taught_alphas);
  TeachOptions alphas_alone = o;
  alphas_alone.w_stats = 0.0;
  alphas_alone.stats_alphas = true;
  Result<TeachSummary> refused_alphas = teach_style(alphas_alone);
  REQUIRE_FALSE(refused_alphas.ok());
  CHECK_THAT(refused_alphas.error(), Catch::Contains("statistics term"));

  // Without the term nothing is matched.
  TeachOptions off = tiny_options(setup, out);
  off.w_stats = 0.0;
  Result<TeachSummary> plain = teach_style(off);
  REQUIRE(plain.ok());
  CHECK(plain->stats_contents.empty());
  CHECK(plain->stats_first == 0.0);

  // A clip of a content no neutral window has is pooled against every neutral window.
  const fs::path walks_only = test::temp_dir("teacher-stats-walks");
  for (const fs::directory_entry& e : fs::directory_iterator(setup.neutral_dir)) {
    const std::string name = e.path().filename().string();
    if (name.find("_walk_normal_") != std::string::npos) fs::copy_file(e.path(), walks_only / name);
  }
  const std::string run_clip =
      (test::temp_dir("teacher-stats-run") / "dataset-1_run_sneaky_001.bvh").string();
  REQUIRE(write_motion(leaning_walk(40, 0.2f, 0.7f), run_clip).ok());
  TeachOptions pooled = o;
  pooled.steps = 2;
  pooled.neutral_dir = walks_only.string();
  pooled.clip_paths = {setup.clips[0], run_clip};
  Result<TeachSummary> p = teach_style(pooled);
  REQUIRE(p.ok());
  CHECK(p->stats_contents == std::vector<std::string>{"walk", "(pooled)"});

  // Bad settings are refused before any training.
  TeachOptions small = o;
  small.stats_batch = 1;
  Result<TeachSummary> refused = teach_style(small);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(), Catch::Contains("statistics batch"));
  TeachOptions negative = o;
  negative.w_stats = -1.0;
  Result<TeachSummary> refused_weight = teach_style(negative);
  REQUIRE_FALSE(refused_weight.ok());
  CHECK_THAT(refused_weight.error(), Catch::Contains("loss weights"));
}

TEST_CASE("teach_style: a cancel keeps the best so far") {
  const TinySetup setup = tiny_setup("teacher-cancel-setup");
  const fs::path out = test::temp_dir("teacher-cancel") / "taught.model";
  TeachOptions o = tiny_options(setup, out);
  o.steps = 50;
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  o.on_step = [&](int step, int) {
    if (step == 4) cancel.store(true);
  };
  Result<TeachSummary> summary = teach_style(o);
  REQUIRE(summary.ok());
  CHECK(summary->cancelled);
  CHECK(summary->steps == 4);
  CHECK(summary->best_step <= 4);
  Result<ModelFile> taught = read_model_file(out.string());
  REQUIRE(taught.ok());
  CHECK(taught->style_index("sneaky") >= 0);
}

TEST_CASE("teach_style: bad inputs name the file and the problem and never write the output") {
  const TinySetup setup = tiny_setup("teacher-bad-setup");
  const fs::path dir = test::temp_dir("teacher-bad");
  const fs::path out = dir / "taught.model";
  REQUIRE(write_file_atomically(out.string(), "keep me").ok());
  auto failure = [&](const TeachOptions& o) {
    Result<TeachSummary> r = teach_style(o);
    REQUIRE_FALSE(r.ok());
    Result<std::string> kept = read_file_bytes(out.string());
    REQUIRE(kept.ok());
    CHECK(*kept == "keep me");
    return r.error();
  };
  TeachOptions o = tiny_options(setup, out);

  TeachOptions no_clips = o;
  no_clips.clip_paths.clear();
  CHECK_THAT(failure(no_clips), Catch::Contains("no clips"));
  TeachOptions many = o;
  many.clip_paths.assign(21, setup.clips[0]);
  CHECK_THAT(failure(many), Catch::Contains("21 clips") && Catch::Contains("at most 20"));
  TeachOptions known = o;
  known.name = "proud";
  CHECK_THAT(failure(known), Catch::Contains("already has a style 'proud'"));
  TeachOptions bad_name = o;
  bad_name.name = "so sneaky";
  CHECK_THAT(failure(bad_name), Catch::Contains("style name"));
  TeachOptions no_neutral = o;
  no_neutral.neutral_dir = "";
  CHECK_THAT(failure(no_neutral), Catch::Contains("neutral takes"));
  TeachOptions missing_neutral = o;
  missing_neutral.neutral_dir = (dir / "nowhere").string();
  CHECK_THAT(failure(missing_neutral),
             Catch::Contains("nowhere") && Catch::Contains("not a folder"));
  // A folder whose takes are all styled: no neutral take.
  const fs::path styled = test::temp_dir("teacher-styled-only");
  REQUIRE(
      write_motion(test::walking_fixture(40), (styled / "dataset-2_walk_proud_001.bvh").string())
          .ok());
  TeachOptions only_styled = o;
  only_styled.neutral_dir = styled.string();
  CHECK_THAT(failure(only_styled), Catch::Contains(styled.string()) && Catch::Contains("'normal'"));

  const std::string short_clip = (dir / "short.bvh").string();
  REQUIRE(write_motion(test::walking_fixture(10), short_clip).ok());
  TeachOptions too_short = o;
  too_short.clip_paths = {setup.clips[0], short_clip};
  CHECK_THAT(failure(too_short), Catch::Contains(short_clip) && Catch::Contains("at least 24"));
  const std::string broken = (dir / "broken.bvh").string();
  REQUIRE(write_file_atomically(broken, "HIERARCHY\nROOT Hips\n{\n").ok());
  TeachOptions unreadable = o;
  unreadable.clip_paths = {broken};
  CHECK_THAT(failure(unreadable), Catch::Contains(broken));
  TeachOptions missing_model = o;
  missing_model.model_path = (dir / "none.model").string();
  CHECK_THAT(failure(missing_model), Catch::Contains("none.model"));
  TeachOptions onto_clip = o;
  onto_clip.out_path = setup.clips[0];
  CHECK_THAT(failure(onto_clip), Catch::Contains("overwrite the clip"));
}

}  // namespace
}  // namespace styleerd
