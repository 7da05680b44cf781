#include "core/train/trainer.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/motion_file.h"
#include "core/model/model_file.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

namespace styleerd {
namespace {

namespace fs = std::filesystem;

// Writes `clip` into dir as the Bandai take dataset-2_{content}_{style}_00{id}.bvh.
void write_take(const fs::path& dir, const Clip& clip, const std::string& content,
                const std::string& style, int id) {
  const std::string name = "dataset-2_" + content + "_" + style + "_00" + std::to_string(id);
  REQUIRE(write_motion(clip, (dir / (name + ".bvh")).string()).ok());
}

Dataset load_takes(const fs::path& dir) {
  Result<Dataset> data = load_dataset(dir.string());
  REQUIRE(data.ok());
  return std::move(data).value();
}

// Six fixture walks in three styles, two contents.
Dataset fixture_dataset(const fs::path& dir) {
  const std::vector<std::pair<std::string, std::string>> takes = {
      {"walk", "normal"}, {"run", "normal"}, {"walk", "proud"},
      {"run", "proud"},   {"walk", "angry"}, {"run", "angry"}};
  int id = 1;
  for (const auto& [content, style] : takes) {
    write_take(dir, test::walking_fixture(48, 0.15f * id), content, style, id);
    ++id;
  }
  return load_takes(dir);
}

// Like fixture_dataset, but each style bends the trunk its own way (proud leans back, angry
// forward), so styles can be told apart by pose.
Dataset leaning_dataset(const fs::path& dir) {
  const std::vector<std::pair<std::string, float>> styles = {
      {"normal", 0.0f}, {"proud", -0.5f}, {"angry", 0.7f}};
  int id = 1;
  for (const auto& [style, lean] : styles) {
    for (const std::string content : {"walk", "run"}) {
      Clip clip = test::walking_fixture(48, 0.15f * id);
      const int spine = clip.skeleton.find("Spine");
      for (int f = 0; f < clip.num_frames(); ++f) {
        glm::quat& q = clip.rotations(f)[spine];
        q = glm::angleAxis(lean, glm::vec3(1, 0, 0)) * q;
      }
      write_take(dir, clip, content, style, id++);
    }
  }
  return load_takes(dir);
}

// Fixture walks whose two contents differ by the right arm: "wave" waves it (raised, swinging
// at 2.5 Hz), "walk" keeps it still, in each of three styles. (D_C's InstanceNorm removes a
// held offset, so the contents must differ in motion, not in a static pose.)
Dataset posed_contents_dataset(const fs::path& dir) {
  int id = 1;
  for (const std::string style : {"normal", "proud", "angry"}) {
    for (const std::string content : {"walk", "wave"}) {
      Clip clip = test::walking_fixture(48, 0.15f * id);
      const int arm = clip.skeleton.find("UpperArm_R");
      if (content == "wave") {
        for (int f = 0; f < clip.num_frames(); ++f) {
          const float swing = 0.6f * std::sin(2.0f * 3.14159265f * 2.5f * f / 30.0f);
          clip.rotations(f)[arm] = glm::angleAxis(1.2f + swing, glm::vec3(0, 0, 1));
        }
      }
      write_take(dir, clip, content, style, id++);
    }
  }
  return load_takes(dir);
}

// A test's data set, written by `make` into the folder NAME-data, and its output folder NAME.
struct TrainerFixture {
  Dataset data;
  fs::path dir;
};

TrainerFixture trainer_fixture(const std::string& name, Dataset (*make)(const fs::path&)) {
  return {make(test::temp_dir(name + "-data")), test::temp_dir(name)};
}

// A few quick epochs on the fixture datasets: batch 6, one classifier epoch, no progress bar.
TrainOptions quick_options(const fs::path& out_path, int epochs) {
  TrainOptions options;
  options.out_path = out_path.string();
  options.epochs = epochs;
  options.classifier_epochs = 1;
  options.batch_size = 6;
  options.progress = false;
  return options;
}

// train_model refuses `options` with a message that contains `what`.
void check_refused(const TrainOptions& options, const Dataset& data, const std::string& what) {
  Result<TrainSummary> refused = train_model(options, &data);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(), Catch::Contains(what));
}

// The mean of a logged value over the last three epochs, which swing from batch to batch on
// the fixtures' 24 windows.
double last_three(const std::vector<EpochLog>& log, double EpochLog::*field) {
  REQUIRE(log.size() >= 3);
  double sum = 0.0;
  for (size_t k = log.size() - 3; k < log.size(); ++k) sum += log[k].*field;
  return sum / 3.0;
}

// A run with a classifier's term on: its last epoch is a generator epoch that logs the
// classifier's cross-entropy of the transfer and the share it reads right.
void check_term_logged(const TrainSummary& run, double EpochLog::*ce, double EpochLog::*acc) {
  REQUIRE_FALSE(run.log.empty());
  const EpochLog& last = run.log.back();
  CHECK(last.stage == "generator");
  CHECK(last.*ce > 0.0);
  CHECK(last.*acc >= 0.0);
  CHECK(last.*acc <= 1.0);
}

int count_lines(const fs::path& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST_CASE("Trainer: bad options and a missing checkpoint are errors") {
  const fs::path dir = test::temp_dir("trainer-bad");
  TrainOptions options;
  options.progress = false;
  options.data_dir = (dir / "nothing").string();
  options.out_path = (dir / "m.model").string();
  Result<TrainSummary> no_data = train_model(options);
  REQUIRE_FALSE(no_data.ok());
  CHECK_THAT(no_data.error(), Catch::Contains("not a folder"));

  const fs::path data_dir = test::temp_dir("trainer-bad-data");
  const Dataset data = fixture_dataset(data_dir);
  options.out_path = "";
  CHECK_FALSE(train_model(options, &data).ok());
  options.out_path = (dir / "m.model").string();
  options.batch_size = 1;
  CHECK_FALSE(train_model(options, &data).ok());
  options.batch_size = 4;
  options.resume_dir = (dir / "no-such.ckpt").string();
  Result<TrainSummary> resumed = train_model(options, &data);
  REQUIRE_FALSE(resumed.ok());
  CHECK_THAT(resumed.error(), Catch::Contains("no-such.ckpt") && Catch::Contains("checkpoint"));
}

TEST_CASE("Trainer: the full objective runs, logs, checkpoints and resumes") {
  const auto [data, dir] = trainer_fixture("trainer-full", fixture_dataset);
  TrainOptions options = quick_options(dir / "m.model", 2);
  Result<TrainSummary> summary = train_model(options, &data);
  REQUIRE(summary.ok());
  CHECK(summary->generator_epochs == 2);
  REQUIRE(summary->log.size() == 3);  // 1 classifier + 2 generator epochs
  const EpochLog& last = summary->log.back();
  CHECK(last.stage == "generator");
  CHECK(last.adv > 0.0);
  CHECK(last.per > 0.0);
  CHECK(last.cri > 0.0);
  CHECK(last.rec == Approx(last.quat + 0.5 * last.pos + last.vel).epsilon(1e-3));
  CHECK(count_lines(dir / "m.model.csv") == 1 + 3);
  CHECK(fs::exists(dir / "m.model.ckpt" / "state.txt"));

  Result<ModelFile> model = read_model_file(options.out_path);
  REQUIRE(model.ok());
  CHECK(model->styles == std::vector<std::string>{"angry", "normal", "proud"});
  CHECK(model->contents == std::vector<std::string>{"run", "walk"});

  // Resume for one more epoch: the epoch count continues and the CSV grows.
  options.resume_dir = (dir / "m.model.ckpt").string();
  options.epochs = 3;
  Result<TrainSummary> resumed = train_model(options, &data);
  REQUIRE(resumed.ok());
  CHECK(resumed->generator_epochs == 3);
  REQUIRE(resumed->log.size() == 1);  // the classifier is not trained again
  CHECK(resumed->log[0].epoch == 3);
  CHECK(count_lines(dir / "m.model.csv") == 1 + 4);

  // A larger classifier epoch count on resume trains the stored classifier on first.
  options.classifier_epochs = 2;
  options.epochs = 4;
  Result<TrainSummary> more = train_model(options, &data);
  REQUIRE(more.ok());
  REQUIRE(more->log.size() == 2);
  CHECK(more->log[0].stage == "classifier");
  CHECK(more->log[0].epoch == 2);
  CHECK(more->log[1].stage == "generator");
  CHECK(more->log[1].epoch == 4);
}

TEST_CASE("Trainer: resuming onto an older loss log pads its rows to the current columns") {
  const auto [data, dir] = trainer_fixture("trainer-csv", fixture_dataset);
  TrainOptions options = quick_options(dir / "m.model", 1);
  REQUIRE(train_model(options, &data).ok());
  const fs::path csv = dir / "m.model.csv";
  {
    std::ofstream old(csv);  // the log as the trainer wrote it before the mismatched pairs
    old << "stage,epoch,seconds,windows_per_second,rec,quat,pos,vel,adv,per,cri,gp,score_real,"
           "score_fake,cls_loss,cls_accuracy\n"
           "generator,1,1.00,10.0,1,1,1,1,1,1,1,1,1,-1,0,0\n";
  }
  options.resume_dir = (dir / "m.model.ckpt").string();
  options.epochs = 2;
  REQUIRE(train_model(options, &data).ok());
  std::ifstream in(csv);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  REQUIRE(lines.size() == 3);
  CHECK_THAT(lines[0], Catch::EndsWith(",score_mismatch,score_mismatch_content,content_ce,"
                                       "content_acc,content_pose_ce,content_pose_acc,style_ce,"
                                       "style_acc,accel,jerk"));
  CHECK(lines[1] == "generator,1,1.00,10.0,1,1,1,1,1,1,1,1,1,-1,0,0,0,0,0,0,0,0,0,0,0,0");
  for (const std::string& line : lines) CHECK(std::count(line.begin(), line.end(), ',') == 25);

  // A log with other columns is not this trainer's: an error that names it, the file kept.
  {
    std::ofstream foreign(csv);
    foreign << "epoch,loss\n1,0.5\n";
  }
  options.epochs = 3;
  Result<TrainSummary> bad = train_model(options, &data);
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error(), Catch::Contains("m.model.csv") && Catch::Contains("columns"));
  CHECK(count_lines(csv) == 2);
}

TEST_CASE("Trainer: the EMA of the generator is what the model file holds") {
  const auto [data, dir] = trainer_fixture("trainer-ema", fixture_dataset);
  TrainOptions options = quick_options(dir / "plain.model", 2);
  options.seed = 3;
  REQUIRE(train_model(options, &data).ok());
  // Training is deterministic for a seed, so a difference below comes from the average.
  options.out_path = (dir / "plain_again.model").string();
  REQUIRE(train_model(options, &data).ok());
  Result<ModelFile> plain_again = read_model_file(options.out_path);
  REQUIRE(plain_again.ok());
  options.out_path = (dir / "ema.model").string();
  options.ema_decay = 0.5;
  Result<TrainSummary> ema = train_model(options, &data);
  REQUIRE(ema.ok());
  CHECK(fs::exists(dir / "ema.model.ckpt" / "generator_ema.pt"));
  CHECK_FALSE(fs::exists(dir / "plain.model.ckpt" / "generator_ema.pt"));
  // Same seed, same batches: the live weights match the plain runs', the file holds their
  // average, so it differs from theirs.
  Result<ModelFile> plain_file = read_model_file((dir / "plain.model").string());
  Result<ModelFile> ema_file = read_model_file((dir / "ema.model").string());
  REQUIRE(plain_file.ok());
  REQUIRE(ema_file.ok());
  REQUIRE(plain_file->weights == plain_again->weights);
  CHECK(plain_file->weights != ema_file->weights);
  // Resuming with EMA continues the stored average.
  options.resume_dir = (dir / "ema.model.ckpt").string();
  options.epochs = 3;
  REQUIRE(train_model(options, &data).ok());

  options.ema_decay = 1.0;
  check_refused(options, data, "EMA");
}

TEST_CASE("Trainer: mismatched pairs teach the critic to tell the styles apart") {
  const auto [data, dir] = trainer_fixture("trainer-mismatch", leaning_dataset);
  // 30 epochs: with 15, one of four seeds left the scores within 0.1 of each other.
  TrainOptions options = quick_options(dir / "plain.model", 30);
  options.lr_discriminator = 2e-3;
  Result<TrainSummary> plain = train_model(options, &data);
  REQUIRE(plain.ok());
  CHECK(plain->log.back().score_mismatch == 0.0);  // not computed when off

  options.out_path = (dir / "mismatch.model").string();
  options.w_mismatch = 1.0;
  Result<TrainSummary> mismatch = train_model(options, &data);
  REQUIRE(mismatch.ok());
  const EpochLog& last = mismatch->log.back();
  // Real windows score higher under their own style than under another one.
  CHECK(last.score_mismatch != 0.0);
  CHECK(last.score_real > last.score_mismatch + 0.1);
  CHECK(last.cri > plain->log.back().cri);  // the critic has a third term
  std::ifstream csv(dir / "mismatch.model.csv");
  std::string header;
  std::getline(csv, header);
  CHECK_THAT(header, Catch::Contains(",score_mismatch,score_mismatch_content,"));
  CHECK(last.score_mismatch_content == 0.0);

  // Contents: the fixture's walk and run windows differ only by name, so only that the term
  // is computed and logged is checked here.
  options.out_path = (dir / "mismatch_content.model").string();
  options.w_mismatch_content = 1.0;
  options.epochs = 2;
  Result<TrainSummary> content = train_model(options, &data);
  REQUIRE(content.ok());
  CHECK(content->log.back().score_mismatch_content != 0.0);

  options.w_mismatch = -1.0;
  check_refused(options, data, "mismatched");
  options.w_mismatch = 1.0;
  options.w_mismatch_content = 101.0;
  CHECK_FALSE(train_model(options, &data).ok());
}

TEST_CASE("Trainer: the content term makes D_C read the transfer as the input's content") {
  const auto [data, dir] = trainer_fixture("trainer-content", posed_contents_dataset);
  TrainOptions options = quick_options(dir / "plain.model", 1);
  options.classifier_epochs = 40;
  options.lr_generator = 3e-3;
  options.adversarial = false;  // and the critic's game
  options.perceptual = false;   // the perceptual loss alone also keeps content; isolate the term
  options.seed = 5;
  // Without the perceptual loss and the term, D_C is neither trained nor run.
  Result<TrainSummary> none = train_model(options, &data);
  REQUIRE(none.ok());
  CHECK(none->log.front().stage == "generator");
  CHECK(none->log.back().content_ce == 0.0);

  options.out_path = (dir / "content.model").string();
  // 24 epochs of 4 batches: with 8 the outcome depended on the seed (3 of 6 seeds failed).
  options.epochs = 24;
  options.w_content = 20.0;
  Result<TrainSummary> content = train_model(options, &data);
  REQUIRE(content.ok());
  REQUIRE(content->log.front().stage == "classifier");  // D_C is trained for the term
  CHECK(content->classifier_accuracy > 0.9);
  check_term_logged(*content, &EpochLog::content_ce, &EpochLog::content_acc);

  // The same run with the perceptual loss on (at weight 0) and the term off logs D_C's
  // judgement too. With the term D_C reads clearly more of the transfers as their input's
  // content than without it (the same seed, so the same batches and targets).
  options.perceptual = true;
  options.w_per = 0.0;
  options.w_content = 0.0;
  options.out_path = (dir / "logged.model").string();
  Result<TrainSummary> logged = train_model(options, &data);
  REQUIRE(logged.ok());
  const EpochLog& without_term = logged->log.back();
  CHECK(without_term.content_ce > 0.0);
  CHECK(last_three(content->log, &EpochLog::content_acc) >
        last_three(logged->log, &EpochLog::content_acc) + 0.2);
  CHECK(last_three(content->log, &EpochLog::content_ce) <
        last_three(logged->log, &EpochLog::content_ce));

  options.w_content = -1.0;
  check_refused(options, data, "content-classification");
  options.w_content = 101.0;
  CHECK_FALSE(train_model(options, &data).ok());
}

TEST_CASE("Trainer: the acceleration and jerk terms lower the transfer's excess beyond limits") {
  const auto [data, dir] = trainer_fixture("trainer-accel", fixture_dataset);
  TrainOptions options = quick_options(dir / "plain.model", 12);
  options.lr_generator = 3e-3;
  options.adversarial = false;  // isolate the term: no critic,
  options.perceptual = true;    // but the transfer runs (and is logged) for the perceptual
  options.w_per = 0.0;          // loss, at weight 0
  options.seed = 3;
  // The limits at the median of the fixture walks' accelerations, so that a transfer that
  // moves like them goes beyond the limits in about half of its frames.
  options.accel_quantile = 0.6;
  Result<TrainSummary> plain = train_model(options, &data);
  REQUIRE(plain.ok());
  options.out_path = (dir / "accel.model").string();
  options.w_accel = 50.0;
  Result<TrainSummary> smooth = train_model(options, &data);
  REQUIRE(smooth.ok());
  CHECK(last_three(plain->log, &EpochLog::accel) > 0.0);
  CHECK(last_three(smooth->log, &EpochLog::accel) < 0.5 * last_three(plain->log, &EpochLog::accel));
  CHECK(count_lines(dir / "accel.model.csv") == 1 + 1 + 12);  // header, D_C, generator

  // The jerk term likewise, at the median-like limit of the fixture walks' jerks.
  options.out_path = (dir / "jerk.model").string();
  options.w_accel = 0.0;
  options.w_jerk = 50.0;
  options.jerk_quantile = 0.6;
  Result<TrainSummary> steady = train_model(options, &data);
  REQUIRE(steady.ok());
  CHECK(last_three(plain->log, &EpochLog::jerk) > 0.0);
  CHECK(last_three(steady->log, &EpochLog::jerk) < 0.5 * last_three(plain->log, &EpochLog::jerk));

  options.w_jerk = -1.0;
  check_refused(options, data, "jerk weight");
  options.w_jerk = 1.0;
  options.jerk_quantile = 1.5;
  check_refused(options, data, "jerk quantile");
  options.w_jerk = 0.0;
  options.jerk_quantile = 0.95;

  options.w_accel = -1.0;
  check_refused(options, data, "acceleration weight");
  options.w_accel = 1.0;
  options.accel_quantile = 0.2;
  check_refused(options, data, "acceleration quantile");
}

TEST_CASE("Trainer: the pose-aware content term trains its classifier, checkpoints and resumes") {
  const auto [data, dir] = trainer_fixture("trainer-pose", posed_contents_dataset);
  TrainOptions options = quick_options(dir / "plain.model", 1);
  options.classifier_epochs = 3;
  // A checkpoint written without the term has no pose classifier.
  REQUIRE(train_model(options, &data).ok());
  CHECK_FALSE(fs::exists(dir / "plain.model.ckpt" / "pose_classifier.pt"));

  options.out_path = (dir / "pose.model").string();
  options.epochs = 2;
  options.w_content_pose = 5.0;
  Result<TrainSummary> pose = train_model(options, &data);
  REQUIRE(pose.ok());
  // Stage 1 trains D_C, then the pose-aware classifier, each for classifier_epochs.
  REQUIRE(pose->log.size() == 3 + 3 + 2);
  CHECK(pose->log[2].stage == "classifier");
  CHECK(pose->log[3].stage == "pose-classifier");
  CHECK(pose->log[5].epoch == 3);
  CHECK(pose->pose_classifier_accuracy > 0.0);
  check_term_logged(*pose, &EpochLog::content_pose_ce, &EpochLog::content_pose_acc);
  CHECK(fs::exists(dir / "pose.model.ckpt" / "pose_classifier.pt"));
  std::ifstream csv(dir / "pose.model.csv");
  std::string header;
  std::getline(csv, header);
  CHECK_THAT(header, Catch::Contains(",content_pose_ce,content_pose_acc,"));

  // Resuming keeps the trained classifier: no classifier stage again.
  options.resume_dir = (dir / "pose.model.ckpt").string();
  options.epochs = 3;
  Result<TrainSummary> resumed = train_model(options, &data);
  REQUIRE(resumed.ok());
  REQUIRE(resumed->log.size() == 1);
  CHECK(resumed->log[0].stage == "generator");
  CHECK(resumed->log[0].epoch == 3);

  // Resuming a checkpoint written without the term trains the pose classifier first.
  options.resume_dir = (dir / "plain.model.ckpt").string();
  options.out_path = (dir / "plain_then_pose.model").string();
  options.epochs = 2;
  Result<TrainSummary> added = train_model(options, &data);
  REQUIRE(added.ok());
  REQUIRE(added->log.size() == 3 + 1);
  CHECK(added->log[0].stage == "pose-classifier");
  CHECK(added->log[3].stage == "generator");

  options.w_content_pose = 101.0;
  check_refused(options, data, "content-classification");
}

TEST_CASE("Trainer: ablations switch their losses off") {
  const auto [data, dir] = trainer_fixture("trainer-ablation", fixture_dataset);
  TrainOptions options = quick_options(dir / "m.model", 1);
  options.reconstruction_only = true;
  Result<TrainSummary> rec_only = train_model(options, &data);
  REQUIRE(rec_only.ok());
  REQUIRE(rec_only->log.size() == 1);  // no classifier stage without the perceptual loss
  CHECK(rec_only->log[0].adv == 0.0);
  CHECK(rec_only->log[0].per == 0.0);
  CHECK(rec_only->log[0].cri == 0.0);

  options.reconstruction_only = false;
  options.adversarial = false;
  options.learned_initial_states = false;
  Result<TrainSummary> no_adv = train_model(options, &data);
  REQUIRE(no_adv.ok());
  CHECK(no_adv->log.back().adv == 0.0);
  CHECK(no_adv->log.back().per > 0.0);
  Result<ModelFile> model = read_model_file(options.out_path);
  REQUIRE(model.ok());
  CHECK_FALSE(model->network.learned_initial_states);
}

TEST_CASE("Trainer: routing by branch gives the same losses as running every branch") {
  const auto [data, dir] = trainer_fixture("trainer-routing", fixture_dataset);
  TrainOptions options;
  options.out_path = (dir / "m.model").string();
  options.epochs = 1;
  options.classifier_epochs = 1;
  options.batch_size = 12;
  options.max_batches_per_epoch = 1;
  options.progress = false;
  Result<TrainSummary> routed = train_model(options, &data);
  options.routed = false;
  Result<TrainSummary> unrouted = train_model(options, &data);
  REQUIRE(routed.ok());
  REQUIRE(unrouted.ok());
  const EpochLog& a = routed->log.back();
  const EpochLog& b = unrouted->log.back();
  CHECK(a.rec == Approx(b.rec).epsilon(1e-4));
  CHECK(a.adv == Approx(b.adv).epsilon(1e-4));
  CHECK(a.per == Approx(b.per).epsilon(1e-4));
  CHECK(a.cri == Approx(b.cri).epsilon(1e-4));
}

TEST_CASE("Trainer: a short run on shared clips lowers the reconstruction loss") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/train");
  TrainOptions options;
  options.data_dir = (test::shared_data() / "bandai2/train").string();
  options.dataset.name_filters = {"_walk_normal_0", "_walk_elderly_0", "_walk_feminine_0"};
  const fs::path dir = test::temp_dir("trainer-shared");
  options.out_path = (dir / "m.model").string();
  options.epochs = 6;
  options.batch_size = 32;
  options.max_batches_per_epoch = 8;
  options.reconstruction_only = true;
  options.lr_generator = 1e-3;  // a few dozen steps must show progress
  options.progress = false;
  Result<TrainSummary> summary = train_model(options);
  REQUIRE(summary.ok());
  INFO("L_rec " << summary->initial_rec << " -> " << summary->final_rec);
  // Measured: 1.58 -> 1.29 after these 48 steps.
  CHECK(summary->final_rec < 0.9 * summary->initial_rec);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_CASE("Trainer: the style term trains D_S on the real styles, checkpoints and resumes") {
  const auto [data, dir] = trainer_fixture("trainer-style", leaning_dataset);
  TrainOptions options = quick_options(dir / "m.model", 2);
  options.classifier_epochs = 3;
  options.w_style = 2.0;
  Result<TrainSummary> summary = train_model(options, &data);
  REQUIRE(summary.ok());
  // 3 D_C epochs, 3 D_S epochs, 2 generator epochs.
  REQUIRE(summary->log.size() == 8);
  CHECK(summary->log[3].stage == "style-classifier");
  CHECK(summary->log[5].epoch == 3);
  CHECK(summary->style_classifier_accuracy > 0.0);
  check_term_logged(*summary, &EpochLog::style_ce, &EpochLog::style_acc);
  const fs::path ckpt = dir / "m.model.ckpt";
  CHECK(fs::exists(ckpt / "style_classifier.pt"));
  CHECK(fs::exists(ckpt / "opt_style_classifier.pt"));
  CHECK_THAT(read_text(ckpt / "state.txt"), Catch::Contains("style_classifier_epochs 3"));

  // Resumed, D_S is not trained again; without the term its CE is not logged.
  options.resume_dir = ckpt.string();
  options.epochs = 3;
  Result<TrainSummary> resumed = train_model(options, &data);
  REQUIRE(resumed.ok());
  REQUIRE(resumed->log.size() == 1);
  CHECK(resumed->log[0].style_ce > 0.0);
  options.w_style = 0.0;
  options.epochs = 4;
  Result<TrainSummary> without = train_model(options, &data);
  REQUIRE(without.ok());
  REQUIRE(without->log.size() == 1);
  CHECK(without->log[0].style_ce == 0.0);
  CHECK_THAT(read_text(dir / "m.model.csv"), Catch::Contains("style_ce,style_acc"));

  for (double bad : {-1.0, 101.0, std::nan("")}) {
    options.w_style = bad;
    check_refused(options, data, "style-classification weight");
  }
}

TEST_CASE("Trainer: a run stopped inside an epoch and resumed ends as one that never stopped") {
  const fs::path data_dir = test::temp_dir("trainer-resume-data");
  const Dataset data = leaning_dataset(data_dir);  // 24 windows: 4 batches of 6 an epoch
  auto options_for = [](const fs::path& dir) {
    TrainOptions options = quick_options(dir / "m.model", 3);
    options.num_threads = 1;
    options.ema_decay = 0.9;
    options.w_mismatch = 1.0;
    options.w_content = 1.0;
    options.w_style = 1.0;
    return options;
  };
  const fs::path whole_dir = test::temp_dir("trainer-resume-whole");
  REQUIRE(train_model(options_for(whole_dir), &data).ok());

  const fs::path split_dir = test::temp_dir("trainer-resume-split");
  TrainOptions first = options_for(split_dir);
  first.stop_after_generator_batches = 6;  // epoch 2, after its second batch
  Result<TrainSummary> stopped = train_model(first, &data);
  REQUIRE(stopped.ok());
  CHECK(stopped->generator_epochs == 1);
  REQUIRE_FALSE(stopped->log.empty());
  CHECK(stopped->log.back().stage == "generator-partial");
  const std::string state = read_text(split_dir / "m.model.ckpt" / "state.txt");
  CHECK_THAT(state,
             Catch::Contains("generator_epochs 1") && Catch::Contains("generator_batches 2"));

  TrainOptions second = options_for(split_dir);
  second.resume_dir = (split_dir / "m.model.ckpt").string();
  Result<TrainSummary> finished = train_model(second, &data);
  REQUIRE(finished.ok());
  CHECK(finished->generator_epochs == 3);

  Result<ModelFile> whole = read_model_file((whole_dir / "m.model").string());
  Result<ModelFile> split = read_model_file((split_dir / "m.model").string());
  REQUIRE(whole.ok());
  REQUIRE(split.ok());
  CHECK(whole->weights.size() == split->weights.size());
  CHECK(whole->weights == split->weights);

  // A run stopped at another place (an epoch boundary) ends the same way too.
  const fs::path edge_dir = test::temp_dir("trainer-resume-edge");
  TrainOptions edge = options_for(edge_dir);
  edge.stop_after_generator_batches = 4;
  REQUIRE(train_model(edge, &data).ok());
  CHECK_THAT(read_text(edge_dir / "m.model.ckpt" / "state.txt"),
             Catch::Contains("generator_epochs 1") && Catch::Contains("generator_batches 0"));
  TrainOptions edge_rest = options_for(edge_dir);
  edge_rest.resume_dir = (edge_dir / "m.model.ckpt").string();
  REQUIRE(train_model(edge_rest, &data).ok());
  Result<ModelFile> edged = read_model_file((edge_dir / "m.model").string());
  REQUIRE(edged.ok());
  CHECK(whole->weights == edged->weights);

  // Another seed gives other weights: the comparison above can fail.
  const fs::path other_dir = test::temp_dir("trainer-resume-other");
  TrainOptions other = options_for(other_dir);
  other.seed = 2;
  REQUIRE(train_model(other, &data).ok());
  Result<ModelFile> reseeded = read_model_file((other_dir / "m.model").string());
  REQUIRE(reseeded.ok());
  CHECK(whole->weights != reseeded->weights);

  TrainOptions negative = options_for(other_dir);
  negative.stop_after_generator_batches = -1;
  CHECK_FALSE(train_model(negative, &data).ok());
}

// The loss log without its timing columns (seconds, windows per second), which vary from run to
// run.
std::vector<std::string> log_without_timing(const fs::path& csv) {
  std::vector<std::string> rows;
  std::ifstream in(csv);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream fields_in(line);
    for (std::string field; std::getline(fields_in, field, ',');) fields.push_back(field);
    REQUIRE(fields.size() > 4);
    fields.erase(fields.begin() + 2, fields.begin() + 4);
    std::string row;
    for (const std::string& field : fields) row += field + ",";
    rows.push_back(row);
  }
  return rows;
}

TEST_CASE("Trainer: two runs with the same seed write the same model, checkpoint and log") {
  const fs::path data_dir = test::temp_dir("trainer-repeat-data");
  const Dataset data = leaning_dataset(data_dir);
  // Every term on, so that every draw of a step is made.
  auto run_in = [&](const fs::path& dir, uint64_t seed) {
    TrainOptions options = quick_options(dir / "m.model", 2);
    options.classifier_epochs = 2;
    options.num_threads = 1;
    options.seed = seed;
    options.ema_decay = 0.9;
    options.w_mismatch = 1.0;
    options.w_mismatch_content = 1.0;
    options.w_content = 1.0;
    options.w_content_pose = 1.0;
    options.w_style = 1.0;
    options.w_accel = 1.0;
    options.w_jerk = 1.0;
    REQUIRE(train_model(options, &data).ok());
  };
  const fs::path first = test::temp_dir("trainer-repeat-first");
  const fs::path second = test::temp_dir("trainer-repeat-second");
  const fs::path reseeded = test::temp_dir("trainer-repeat-reseeded");
  run_in(first, 4);
  run_in(second, 4);
  run_in(reseeded, 5);

  CHECK(test::file_bytes(first / "m.model") == test::file_bytes(second / "m.model"));
  CHECK(test::file_bytes(first / "m.model") != test::file_bytes(reseeded / "m.model"));
  // The optimizers' files are left out: LibTorch does not write them the same way twice.
  for (const char* name :
       {"model.styleerd", "state.txt", "generator.pt", "generator_ema.pt", "discriminator.pt",
        "classifier.pt", "pose_classifier.pt", "style_classifier.pt"}) {
    INFO(name);
    const std::string bytes = test::file_bytes(first / "m.model.ckpt" / name);
    CHECK_FALSE(bytes.empty());
    CHECK(bytes == test::file_bytes(second / "m.model.ckpt" / name));
  }
  // 2 epochs of each of the three classifiers, 2 generator epochs.
  const std::vector<std::string> log = log_without_timing(first / "m.model.csv");
  CHECK(log.size() == 1 + 6 + 2);
  CHECK(log == log_without_timing(second / "m.model.csv"));
  CHECK(log != log_without_timing(reseeded / "m.model.csv"));
}

TEST_CASE("Trainer: styled-to-styled targets change the training, and only with a share") {
  const fs::path data_dir = test::temp_dir("trainer-s2s-data");
  const Dataset data = fixture_dataset(data_dir);  // normal, proud and angry takes
  auto run_in = [&](const std::string& name, double share) {
    const fs::path dir = test::temp_dir(name);
    TrainOptions options = quick_options(dir / "m.model", 2);
    options.num_threads = 1;
    options.styled_to_styled = share;
    REQUIRE(train_model(options, &data).ok());
    return test::file_bytes(dir / "m.model");
  };
  const std::string plain = run_in("trainer-s2s-plain", 0.0);
  // A styled window's transfer now goes to the other styled target: other weights.
  CHECK(run_in("trainer-s2s-all", 1.0) != plain);
  // A share of 0 is the default objective to the byte.
  TrainOptions defaults;
  CHECK(defaults.styled_to_styled == 0.0);
  CHECK(run_in("trainer-s2s-zero", 0.0) == plain);

  TrainOptions bad = quick_options(test::temp_dir("trainer-s2s-bad") / "m.model", 1);
  bad.styled_to_styled = 1.5;
  check_refused(bad, data, "style-to-style share must be in [0, 1]");
  bad.styled_to_styled = -0.1;
  check_refused(bad, data, "style-to-style share must be in [0, 1]");
}

TEST_CASE("Trainer: a resumed run keeps the normalization of the run it continues") {
  const fs::path first_dir = test::temp_dir("trainer-norm-first");
  const Dataset first_data = fixture_dataset(first_dir);
  const fs::path dir = test::temp_dir("trainer-norm");
  TrainOptions options = quick_options(dir / "m.model", 1);
  REQUIRE(train_model(options, &first_data).ok());
  REQUIRE(fs::exists(dir / "m.model.ckpt" / "model.styleerd"));

  // Other data (same styles and contents, other poses): read from its folder, it is
  // normalized with the checkpoint's statistics, not its own.
  const fs::path second_dir = test::temp_dir("trainer-norm-second");
  const Dataset second_data = leaning_dataset(second_dir);
  REQUIRE_FALSE(second_data.normalizer.mean == first_data.normalizer.mean);
  options.resume_dir = (dir / "m.model.ckpt").string();
  options.data_dir = second_dir.string();
  options.epochs = 2;
  REQUIRE(train_model(options).ok());
  Result<ModelFile> model = read_model_file(options.out_path);
  REQUIRE(model.ok());
  CHECK(model->normalizer.mean == first_data.normalizer.mean);
  CHECK(model->normalizer.std == first_data.normalizer.std);

  // Handed over already normalized otherwise, the data is refused, naming the checkpoint.
  options.epochs = 3;
  Result<TrainSummary> refused = train_model(options, &second_data);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(), Catch::Contains("model.styleerd") && Catch::Contains("normalized"));

  // A checkpoint whose state holds a negative count is refused.
  {
    std::ofstream state(dir / "m.model.ckpt" / "state.txt");
    state << "classifier_epochs 1\ngenerator_epochs -3\n";
  }
  Result<TrainSummary> bad_state = train_model(options, &first_data);
  REQUIRE_FALSE(bad_state.ok());
  CHECK_THAT(bad_state.error(), Catch::Contains("state.txt") && Catch::Contains("negative"));
}

}  // namespace
}  // namespace styleerd
