// The Editor's model side: loading the model, preparing the whole-clip cache, re-running the
// decoder when a slider moves, and the online stream.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/studio/alpha_curve.h"
#include "app/studio/editor.h"
#include "app/studio/stylize_settings.h"
#include "core/model/clip_labels.h"
#include "core/motion/forward_kinematics.h"
#include "core/pipeline/label_detector.h"

namespace styleerd::studio {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The dataset's vocabularies, shown while no model is loaded (bandai2 README).
const std::vector<std::string> kDatasetStyles = {"active",    "elderly", "exhausted", "feminine",
                                                 "masculine", "normal",  "youthful"};
const std::vector<std::string> kDatasetContents = {"raise-up-both-hands",
                                                   "raise-up-left-hand",
                                                   "raise-up-right-hand",
                                                   "run",
                                                   "walk",
                                                   "walk-turn-left",
                                                   "walk-turn-right",
                                                   "wave-both-hands",
                                                   "wave-left-hand",
                                                   "wave-right-hand"};

// A run's held frames and its frames for the Style panel: -1 held when the lock was off or
// ran on the model skeleton (the report measures the input's skeleton only).
std::pair<int, int> held_frames(const PipelineSettings& settings, const FeetReport& feet,
                                int frames) {
  if (!settings.foot_lock || !feet.on_source_skeleton) return {-1, frames};
  return {feet.held_frames, frames};
}

}  // namespace

void Editor::apply_vocabulary(const std::vector<std::string>& styles,
                              const std::vector<std::string>& contents, int neutral) {
  StyleSettings& s = state_.style;
  s.styles = styles;
  s.contents = contents;
  neutral_style_ = neutral;
  // A first target that is not the neutral style, so the demo shows a change.
  if (s.style_a < 0 || s.style_a >= static_cast<int>(styles.size())) {
    s.style_a = -1;
    for (size_t i = 0; i < styles.size(); ++i) {
      if (static_cast<int>(i) != neutral) {
        s.style_a = static_cast<int>(i);
        break;
      }
    }
  }
  if (s.style_b >= static_cast<int>(styles.size())) s.style_b = -1;
}

void Editor::remap_styles(const std::vector<std::string>& from, const std::vector<std::string>& to,
                          int neutral) {
  // A style the new model lacks: none for style B, the neutral style for an input, the first
  // other style for a target (as apply_vocabulary picks), so every take can still be prepared.
  int first_target = -1;
  for (int i = 0; i < static_cast<int>(to.size()) && first_target < 0; ++i)
    if (i != neutral) first_target = i;
  auto remap = [&](int& index, int lost) {
    if (index < 0 || index >= static_cast<int>(from.size())) return;
    const auto it = std::find(to.begin(), to.end(), from[static_cast<size_t>(index)]);
    index = it == to.end() ? lost : static_cast<int>(it - to.begin());
  };
  StyleSettings& s = state_.style;
  remap(s.input_style, neutral);
  remap(s.style_a, first_target);
  remap(s.style_b, -1);
  remap(chosen_labels_.style, -1);
  for (size_t i = 0; i < state_.bin.size(); ++i) {
    TakeSettings& t = state_.bin.take(i).settings;
    remap(t.input_style, neutral);
    remap(t.style_a, first_target);
    remap(t.style_b, -1);
    remap(t.chosen.style, -1);
  }
}

void Editor::load_model(const std::string& path) {
  // A first model replaces the dataset's vocabulary; another keeps the old model's until it is
  // read (then the indices follow the names).
  if (!state_.model.loaded) apply_vocabulary(kDatasetStyles, kDatasetContents, 5);
  state_.model = ModelStatus{};
  if (path.empty() || !std::filesystem::is_regular_file(path)) {
    state_.model.message =
        path.empty() ? "No model loaded: assets/models/styleerd_default.model was not found"
                     : "No model loaded: " + path + " does not exist";
    state_.info(state_.model.message);
    model_after_load_ = {};
    return;
  }
  state_.model.message = "Loading model " + path + " ...";
  ++pending_jobs_;
  const bool taught = state_.settings.taught_clips.count(path) > 0;
  const std::string default_judges =
      state_.default_model_path.empty() ? "" : label_detector_path(state_.default_model_path);
  jobs_.submit([this, path, taught, default_judges] {
    // One model, read once; the worker and the online stream each run on it.
    Result<std::shared_ptr<const StylizerModel>> model = StylizerModel::load(path);
    std::vector<std::string> styles, contents;
    int neutral = -1;
    Skeleton skeleton;
    std::shared_ptr<Stylizer> online_shared;
    if (model) {
      worker_stylizer_ = std::make_unique<Stylizer>(*model);
      online_shared = std::make_shared<Stylizer>(*model);
      worker_pipeline_ = std::make_unique<StylizePipeline>(*worker_stylizer_);
      styles = worker_stylizer_->styles();
      contents = worker_stylizer_->contents();
      neutral = worker_stylizer_->neutral_style();
      skeleton = worker_stylizer_->model_skeleton();
    }
    std::string error = model ? "" : model.error();
    // The label detector: the motion judges stored beside the model, when they are there.
    std::string judges_note;
    LabelDetector detector_copy;
    // A taught model keeps every old style and content name, so where no judges lie beside it
    // (saved in another folder) the shipped ones beside the default model serve it.
    std::string judges_path = label_detector_path(path);
    if (!std::filesystem::is_regular_file(judges_path) && taught && !default_judges.empty() &&
        std::filesystem::is_regular_file(default_judges))
      judges_path = default_judges;
    if (error.empty() && std::filesystem::is_regular_file(judges_path)) {
      Result<LabelDetector> detector = load_label_detector(judges_path);
      if (detector) {
        detector_copy = *detector;  // shares the judges (read-only) with Export all
        if (judges_path != label_detector_path(path))
          judges_note = "Label detector: the taught model's base judges, " + judges_path;
        worker_pipeline_ =
            std::make_unique<StylizePipeline>(*worker_stylizer_, std::move(detector).value());
      } else {
        judges_note = "Label detector off: " + detector.error();
      }
    } else if (error.empty()) {
      judges_note = "Label detector off: no " + judges_path;
    }
    jobs_.post([this, path, error, styles, contents, neutral, skeleton, online_shared, judges_note,
                detector_copy]() mutable {
      const ModelAfterLoad after = model_after_load_;
      model_after_load_ = {};
      if (!error.empty()) {
        state_.model.message = "No model loaded: " + error;
        state_.error(state_.model.message);
        if (!after.fallback.empty()) load_model(after.fallback);
        return;
      }
      online_stylizer_ = online_shared;
      detector_ = detector_copy;
      model_skeleton_ = skeleton;
      state_.model.loaded = true;
      state_.model.path = path;
      state_.model.message = "Model " + std::filesystem::path(path).filename().string();
      const bool new_styles = styles != state_.style.styles;
      const bool first_model = history_.baseline().clip_name.empty();
      if (new_styles) remap_styles(state_.style.styles, styles, neutral);
      apply_vocabulary(styles, contents, neutral);
      if (first_model && new_styles) {
        // The session's targets, by name: a taught style is not in the vocabulary shown
        // before the model was read.
        auto index = [&](const std::string& name) {
          const auto it = std::find(styles.begin(), styles.end(), name);
          return it == styles.end() ? -1 : static_cast<int>(it - styles.begin());
        };
        if (const int a = index(state_.settings.style_a); a >= 0) state_.style.style_a = a;
        if (const int b = index(state_.settings.style_b); b >= 0) state_.style.style_b = b;
      }
      if (const auto it = std::find(styles.begin(), styles.end(), after.select_style);
          !after.select_style.empty() && it != styles.end())
        state_.style.style_a = static_cast<int>(it - styles.begin());
      guess_input_labels();
      state_.info("Loaded model " + path);
      if (after.remember) state_.settings.model_path = path;
      if (new_styles && !first_model) {
        // Past steps name styles by index in the old vocabulary.
        history_.reset(edit_snapshot());
        state_.info("Undo history cleared: the model's styles changed");
      }
      if (!judges_note.empty()) state_.info(judges_note);
      request_prepare();
      rescan_references();
    });
  });
}

void Editor::guess_input_labels() {
  // A new input: its labels are the pipeline's to choose (file name, detector, default) until
  // the user picks some. The file name's are shown at once, before the first prepare.
  style_given_ = content_given_ = false;
  chosen_labels_ = InputLabels{};
  StyleSettings& s = state_.style;
  const GuessedLabels g = guess_labels(label_file_name(), s.styles, s.contents);
  s.labels_from_file_name = g.style >= 0 && g.content >= 0;
  s.input_style = g.style >= 0 ? g.style : neutral_style_;
  s.content = g.content;
  for (size_t i = 0; s.content < 0 && i < s.contents.size(); ++i)
    if (s.contents[i] == "walk") s.content = static_cast<int>(i);
  if (s.content < 0 && !s.contents.empty()) s.content = 0;
}

std::string Editor::label_file_name() const {
  return state_.input.path.empty() ? state_.input_name : state_.input.path;
}

void Editor::request_prepare() {
  state_.model.prepared = false;
  if (!state_.model.loaded || state_.input.empty()) return;
  StyleSettings& s = state_.style;
  if (s.input_style < 0 || s.content < 0 || s.style_a < 0) return;
  // Labels that differ from what the pipeline chose for this input were picked by the user.
  if (chosen_labels_.style >= 0 && s.input_style != chosen_labels_.style) style_given_ = true;
  if (chosen_labels_.content >= 0 && s.content != chosen_labels_.content) content_given_ = true;
  state_.model.preparing = true;
  restylize_after_prepare_ = false;
  state_.model.error.clear();
  const int generation = ++prepare_generation_;
  ++stylize_generation_;
  ++pending_jobs_;
  // A newer prepare makes the running one's result stale: it stops at its next check.
  const int frames = state_.input.clip.num_frames();
  start_worker_job(StylizePipeline::prepare_units(frames) + StylizePipeline::run_units(frames));
  Clip input = state_.input.clip;
  const LabelRequest labels = label_request(s, style_given_, content_given_, label_file_name());
  const PipelineSettings settings = pipeline_settings(s);
  JointMap map = s.joint_map;  // the take's overrides of the joint matching
  jobs_.submit([this, input = std::move(input), labels, settings, map = std::move(map), generation,
                job = worker_job_] {
    if (generation != prepare_generation_.load()) {
      jobs_.post([] {});
      return;
    }
    const auto start = Clock::now();
    Status status = worker_pipeline_->prepare(
        input, labels, map.model_to_source.empty() ? nullptr : &map, job.get());
    const double prepare_ms = ms_since(start);
    std::shared_ptr<const PreparedInput> prepared;
    Character result;
    double stylize_ms = 0.0;
    FeatureDistance distance;
    std::pair<int, int> held{-1, 0};
    std::string error = status ? "" : status.error();
    if (status) {
      prepared = worker_pipeline_->prepared_input();
      distance = feature_distance(*prepared->features, prepared->layout,
                                  worker_stylizer_->model().file().normalizer);
      const auto t = Clock::now();
      Result<Clip> out = worker_pipeline_->run(settings, job.get());
      stylize_ms = ms_since(t);
      if (out) {
        held = held_frames(settings, worker_pipeline_->feet_report(), out->num_frames());
        result = make_character(std::move(out).value(), "");
      } else {
        error = out.error();
      }
    }
    jobs_.post([this, generation, error, prepare_ms, stylize_ms, prepared, distance, held,
                result = std::move(result)]() mutable {
      if (generation != prepare_generation_.load()) return;
      state_.model.preparing = false;
      state_.model.stylizing = false;
      if (!error.empty()) {
        state_.model.error = error;
        state_.error("Stylization failed: " + error);
        return;
      }
      state_.model.prepared = true;
      state_.model.last_prepare_ms = prepare_ms;
      state_.model.last_stylize_ms = stylize_ms;
      prepared_ = prepared;
      show_labels(prepared_->labels);
      show_distance(distance);
      show_held(held);
      state_.stylized = std::move(result);
      reset_online();
      if (restylize_after_prepare_) {
        restylize_after_prepare_ = false;
        request_stylize();
      }
    });
  });
}

void Editor::show_labels(const InputLabels& labels) {
  StyleSettings& s = state_.style;
  const bool first_reading = chosen_labels_.detected.windows == 0 && labels.detected.windows > 0;
  const bool content_changed = s.content != labels.content;
  chosen_labels_ = labels;
  s.input_style = labels.style;
  s.content = labels.content;
  s.labels_from_file_name = labels.style_source == LabelSource::kFileName &&
                            labels.content_source == LabelSource::kFileName;
  s.detected = labels.detected;
  if (!labels.detector_error.empty()) state_.info("Label detector: " + labels.detector_error);
  if (first_reading) {
    char line[200];
    std::snprintf(line, sizeof line, "Detected: %s (%.0f%%%s, %d windows), %s (%.0f%%%s)%s%s",
                  labels.detected.style.c_str(), 100.0 * labels.detected.style_share,
                  labels.detected.style_uncertain ? ", a guess" : "", labels.detected.windows,
                  labels.detected.content.c_str(), 100.0 * labels.detected.content_share,
                  labels.detected.content_uncertain ? ", a guess" : "",
                  labels.detected.uncertain_reason.empty() ? "" : "; uncertain: ",
                  labels.detected.uncertain_reason.c_str());
    state_.info(line);
  }
  if (content_changed) rescan_references();
}

void Editor::show_held(std::pair<int, int> held) {
  StyleSettings& s = state_.style;
  const bool none_before = s.feet_held_frames == 0;
  s.feet_held_frames = held.first;
  s.feet_frames = held.second;
  if (held.first == 0 && !none_before && s.lock_own_stance && !s.feet_follow_input) {
    state_.warn(
        "Foot lock: no foot held (the stylized feet are never down with the input's); turn off "
        "'Lock to the stylized stance' to hold them through the input's contacts");
  }
}

void Editor::show_distance(const FeatureDistance& distance) {
  StyleSettings& s = state_.style;
  const bool was_far = s.on_model.rotations > kFarFromTrainingData;
  s.on_model = distance;
  s.farthest_joint =
      distance.worst_joint >= 0 && distance.worst_joint < model_skeleton_.num_joints()
          ? model_skeleton_.names[static_cast<size_t>(distance.worst_joint)]
          : "";
  if (distance.rotations > kFarFromTrainingData && !was_far) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "The input is far from the training data as the model sees it (%s %.1f "
                  "standard deviations): check the Mapping panel and the rig's rest pose",
                  s.farthest_joint.c_str(), distance.worst_joint_rotation);
    state_.warn(line);
  }
}

bool Editor::apply_detected_labels() {
  StyleSettings& s = state_.style;
  auto index_of = [](const std::vector<std::string>& names, const std::string& name) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int style = index_of(s.styles, s.detected.style);
  const int content = index_of(s.contents, s.detected.content);
  bool changed = false;
  if (style >= 0 && style != s.input_style) {
    s.input_style = style;
    style_given_ = true;
    changed = true;
  }
  if (content >= 0 && content != s.content) {
    s.content = content;
    content_given_ = true;
    changed = true;
    rescan_references();
  }
  return changed;
}

void Editor::request_stylize() {
  if (!state_.model.loaded) return;
  if (state_.model.preparing) {
    restylize_after_prepare_ = true;  // the running prepare used older values
    return;
  }
  if (!state_.model.prepared) {
    request_prepare();
    return;
  }
  // Drags raise a request every frame; only the newest one is computed, and a pass still
  // running for older values stops at its next check.
  const int generation = ++stylize_generation_;
  state_.model.stylizing = true;
  ++pending_jobs_;
  start_worker_job(StylizePipeline::run_units(state_.input.clip.num_frames()));
  const PipelineSettings settings = pipeline_settings(state_.style);
  jobs_.submit([this, settings, generation, job = worker_job_] {
    if (generation != stylize_generation_.load() || !worker_pipeline_->prepared()) {
      jobs_.post([] {});
      return;
    }
    const auto start = Clock::now();
    Result<Clip> out = worker_pipeline_->run(settings, job.get());
    const double ms = ms_since(start);
    std::string error = out ? "" : out.error();
    Character c;
    std::pair<int, int> held{-1, 0};
    if (out) {
      held = held_frames(settings, worker_pipeline_->feet_report(), out->num_frames());
      c = make_character(std::move(out).value(), "");
    }
    jobs_.post([this, generation, error, ms, held, c = std::move(c)]() mutable {
      if (generation != stylize_generation_.load()) return;
      state_.model.stylizing = false;
      if (!error.empty()) {
        state_.model.error = error;
        state_.error("Stylization failed: " + error);
        return;
      }
      state_.model.error.clear();
      state_.model.last_stylize_ms = ms;
      show_held(held);
      state_.stylized = std::move(c);
    });
  });
}

void Editor::start_worker_job(int64_t units) {
  if (worker_job_) worker_job_->cancel();
  worker_job_ = std::make_shared<JobProgress>();
  worker_job_->add_total(units);
}

void Editor::reset_online() {
  state_.online = Character{};
  state_.online_frames_done = 0;
  state_.model.online_steps = 0;
  state_.model.online_mean_ms = 0.0;
  online_stream_.reset();
  if (!state_.style.online || !online_stylizer_ || !prepared_) return;
  const PipelineSettings settings = pipeline_settings(state_.style);
  online_stream_ = std::make_unique<StylizeStream>(
      *online_stylizer_, prepared_, settings.follow_stride,
      settings.smooth_output ? std::optional(settings.smoothing) : std::nullopt);
  if (Status st = online_stream_->reset(); !st) {
    state_.error("Online mode: " + st.error());
    state_.style.online = false;
    online_stream_.reset();
    return;
  }
  // The stream's output, on the model skeleton at the model's rate, filled as it plays.
  Clip clip;
  clip.skeleton = model_skeleton_;
  clip.fps = prepared_->model_fps();
  clip.resize(prepared_->num_model_frames());
  state_.online = make_character(std::move(clip), "");
  state_.online.world.assign(state_.online.world.size(), glm::vec3(0.0f));
  fk_positions_.resize(static_cast<size_t>(model_skeleton_.num_joints()));
  fk_rotations_.resize(fk_positions_.size());
  online_pose_ = Clip{};
  online_pose_.skeleton = model_skeleton_;
  online_pose_.fps = clip.fps;
  online_pose_.resize(1);
}

void Editor::run_online() {
  if (!online_stream_ || state_.online.empty()) return;
  const int n = state_.online.num_frames();
  const int target = state_.online.frame_at(state_.playback.time_seconds(), false);
  // Going back in time restarts the stream: the LSTM state only moves forward.
  if (target + 1 < state_.online_frames_done) reset_online();
  if (state_.online.empty() || !online_stream_) return;
  const int joints = model_skeleton_.num_joints();
  const StyleCurve curve = style_curve(state_.style);
  // The input's detail as the Style panel has it now, as alpha and the styles are.
  StylizeOptions options = online_stylizer_->options();
  options.input_residual = state_.style.input_residual;
  online_stylizer_->set_options(options);
  // Catch up at most a few frames per rendered frame so the UI stays responsive.
  int budget = 8;
  while (state_.online_frames_done <= target && state_.online_frames_done < n && budget-- > 0) {
    const int k = state_.online_frames_done;
    const auto start = Clock::now();
    // The same pose rebuild as the whole-clip path (StylizePipeline::run).
    Status st = online_stream_->step(k, curve.at(k / state_.online.clip.fps),
                                     online_pose_.rotations(0), online_pose_.root_translations[0]);
    const double ms = ms_since(start);
    if (!st) {
      state_.error("Online mode: " + st.error());
      state_.style.online = false;
      return;
    }
    state_.model.online_step_ms = ms;
    ++state_.model.online_steps;
    state_.model.online_mean_ms +=
        (ms - state_.model.online_mean_ms) / static_cast<double>(state_.model.online_steps);
    forward_kinematics(online_pose_, 0, fk_positions_, fk_rotations_);
    std::copy(fk_positions_.begin(), fk_positions_.end(),
              state_.online.world.begin() + static_cast<std::ptrdiff_t>(k) * joints);
    ++state_.online_frames_done;
  }
}

}  // namespace styleerd::studio
