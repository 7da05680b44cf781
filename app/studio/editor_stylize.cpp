// The Editor's model side: loading the model, preparing the whole-clip cache, re-running the
// decoder when a slider moves, and the online stream.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/studio/alpha_curve.h"
#include "app/studio/editor.h"
#include "core/model/clip_labels.h"
#include "core/motion/forward_kinematics.h"
#include "core/train/detect_labels.h"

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

void Editor::load_model(const std::string& path) {
  apply_vocabulary(kDatasetStyles, kDatasetContents, 5);
  state_.model = ModelStatus{};
  if (path.empty() || !std::filesystem::is_regular_file(path)) {
    state_.model.message =
        path.empty() ? "No model loaded: assets/models/styleerd_default.model was not found"
                     : "No model loaded: " + path + " does not exist";
    state_.info(state_.model.message);
    return;
  }
  state_.model.message = "Loading model " + path + " ...";
  ++pending_jobs_;
  jobs_.submit([this, path] {
    Result<std::unique_ptr<Stylizer>> worker = Stylizer::load(path);
    Result<std::unique_ptr<Stylizer>> online =
        worker ? Stylizer::load(path) : Result<std::unique_ptr<Stylizer>>(Error{worker.error()});
    std::vector<std::string> styles, contents;
    int neutral = -1;
    Skeleton skeleton;
    int frame_dim = 0;
    if (worker && online) {
      worker_stylizer_ = std::move(worker).value();
      styles = worker_stylizer_->styles();
      contents = worker_stylizer_->contents();
      neutral = worker_stylizer_->neutral_style();
      skeleton = worker_stylizer_->model_skeleton();
      frame_dim = worker_stylizer_->layout().frame_dim();
    }
    std::string error = worker ? (online ? "" : online.error()) : worker.error();
    // The label detector: the evaluation judges stored beside the model, when they are there.
    std::string judges_note;
    const std::filesystem::path judges_path =
        std::filesystem::path(path).parent_path() / "judges.model";
    if (error.empty() && std::filesystem::is_regular_file(judges_path)) {
      Result<std::unique_ptr<Judges>> judges = Judges::load(judges_path.string());
      if (judges) {
        worker_judges_ = std::move(judges).value();
      } else {
        judges_note = "Label detector off: " + judges.error();
      }
    } else if (error.empty()) {
      judges_note = "Label detector off: no " + judges_path.string();
    }
    std::shared_ptr<Stylizer> online_shared(online ? std::move(online).value().release() : nullptr);
    jobs_.post([this, path, error, styles, contents, neutral, skeleton, frame_dim, online_shared,
                judges_note]() mutable {
      if (!error.empty()) {
        state_.model.message = "No model loaded: " + error;
        state_.error(state_.model.message);
        return;
      }
      online_stylizer_ = online_shared;
      model_skeleton_ = skeleton;
      frame_dim_ = frame_dim;
      state_.model.loaded = true;
      state_.model.path = path;
      state_.model.message = "Model " + std::filesystem::path(path).filename().string();
      apply_vocabulary(styles, contents, neutral);
      guess_input_labels();
      state_.info("Loaded model " + path);
      if (!judges_note.empty()) state_.info(judges_note);
      request_prepare();
      rescan_references();
    });
  });
}

void Editor::guess_input_labels() {
  StyleSettings& s = state_.style;
  const std::string name = state_.input.path.empty() ? state_.input_name : state_.input.path;
  const GuessedLabels g = guess_labels(name, s.styles, s.contents);
  s.labels_from_file_name = g.style >= 0 && g.content >= 0;
  // The demo and unnamed clips are neutral walks unless the user says otherwise.
  s.input_style = g.style >= 0 ? g.style : neutral_style_;
  if (g.content >= 0) {
    s.content = g.content;
  } else {
    s.content = -1;
    for (size_t i = 0; i < s.contents.size(); ++i)
      if (s.contents[i] == "walk") s.content = static_cast<int>(i);
    if (s.content < 0 && !s.contents.empty()) s.content = 0;
  }
}

StyleCurve Editor::current_curve() const {
  const StyleSettings& s = state_.style;
  StyleCurve curve;
  curve.control.style_a = s.style_a;
  curve.control.alpha = s.alpha;
  curve.control.style_b = s.style_b;
  curve.control.mix = s.style_b >= 0 ? s.mix : 0.0f;
  if (s.use_curve && !s.curve_keys.empty()) {
    curve.keys = s.curve_keys;
  } else {
    curve.keys = {AlphaKey{0.0, s.alpha}};
  }
  return curve;
}

void Editor::request_prepare() {
  state_.model.prepared = false;
  if (!state_.model.loaded || state_.input.empty()) return;
  const StyleSettings& s = state_.style;
  if (s.input_style < 0 || s.content < 0 || s.style_a < 0) return;
  state_.model.preparing = true;
  restylize_after_prepare_ = false;
  state_.model.error.clear();
  const int generation = ++prepare_generation_;
  ++stylize_generation_;
  ++pending_jobs_;
  Clip input = state_.input.clip;
  const int input_style = s.input_style, content = s.content;
  const StyleCurve curve = current_curve();
  const bool foot_lock = s.foot_lock;
  jobs_.submit(
      [this, input = std::move(input), input_style, content, curve, generation, foot_lock] {
        if (generation != prepare_generation_.load()) {
          jobs_.post([] {});
          return;
        }
        const auto start = Clock::now();
        StylizeOptions options;
        options.foot_lock = foot_lock;
        worker_stylizer_->set_options(options);
        Status status = worker_stylizer_->prepare(input, input_style, content);
        const double prepare_ms = ms_since(start);
        std::vector<float> features;
        Clip model_clip;
        Character result;
        double stylize_ms = 0.0;
        std::string error = status ? "" : status.error();
        if (status) {
          const std::span<const float> f = worker_stylizer_->prepared_features();
          features.assign(f.begin(), f.end());
          model_clip = worker_stylizer_->prepared_model_clip();
          const auto t = Clock::now();
          Result<Clip> out = worker_stylizer_->stylize(curve);
          stylize_ms = ms_since(t);
          if (out) {
            result = make_character(std::move(out).value(), "");
          } else {
            error = out.error();
          }
        }
        jobs_.post([this, generation, error, prepare_ms, stylize_ms, features = std::move(features),
                    model_clip = std::move(model_clip), result = std::move(result)]() mutable {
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
          prepared_features_ = std::move(features);
          prepared_model_clip_ = std::move(model_clip);
          state_.stylized = std::move(result);
          reset_online();
          if (detect_pending_) request_detect();
          if (restylize_after_prepare_) {
            restylize_after_prepare_ = false;
            request_stylize();
          }
        });
      });
}

void Editor::request_detect() {
  detect_pending_ = false;
  const int generation = input_generation_;
  ++pending_jobs_;
  jobs_.submit([this, clip = prepared_model_clip_, generation] {
    std::string error;
    DetectedLabels labels;
    if (worker_judges_) {
      Result<ClipFeatures> features = extract_features(clip);
      Result<DetectedLabels> detected = features ? detect_labels(*worker_judges_, *features)
                                                 : Result<DetectedLabels>(Error{features.error()});
      if (detected) {
        labels = std::move(detected).value();
      } else {
        error = detected.error();
      }
    }
    const bool ran = worker_judges_ != nullptr;
    jobs_.post([this, generation, ran, error, labels] {
      if (!ran || generation != input_generation_) return;
      if (!error.empty()) {
        state_.info("Label detector: " + error);
        return;
      }
      StyleSettings& s = state_.style;
      s.detected_style = labels.style;
      s.detected_style_share = labels.style_share;
      s.detected_content = labels.content;
      s.detected_content_share = labels.content_share;
      char line[200];
      std::snprintf(line, sizeof line, "Detected: %s (%.0f%% of %d windows), %s (%.0f%%)",
                    labels.style.c_str(), 100.0 * labels.style_share, labels.windows,
                    labels.content.c_str(), 100.0 * labels.content_share);
      state_.info(line);
      // A file name that carries the labels wins; otherwise the detector's reading is used.
      if (!s.labels_from_file_name && apply_detected_labels()) request_prepare();
    });
  });
}

bool Editor::apply_detected_labels() {
  StyleSettings& s = state_.style;
  auto index_of = [](const std::vector<std::string>& names, const std::string& name) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int style = index_of(s.styles, s.detected_style);
  const int content = index_of(s.contents, s.detected_content);
  bool changed = false;
  if (style >= 0 && style != s.input_style) {
    s.input_style = style;
    changed = true;
  }
  if (content >= 0 && content != s.content) {
    s.content = content;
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
  // Drags raise a request every frame; only the newest one is computed.
  const int generation = ++stylize_generation_;
  state_.model.stylizing = true;
  ++pending_jobs_;
  const StyleCurve curve = current_curve();
  const bool foot_lock = state_.style.foot_lock;
  jobs_.submit([this, curve, generation, foot_lock] {
    if (generation != stylize_generation_.load() || !worker_stylizer_->prepared()) {
      jobs_.post([] {});
      return;
    }
    StylizeOptions options;
    options.foot_lock = foot_lock;
    worker_stylizer_->set_options(options);
    const auto start = Clock::now();
    Result<Clip> out = worker_stylizer_->stylize(curve);
    const double ms = ms_since(start);
    std::string error = out ? "" : out.error();
    Character c;
    if (out) c = make_character(std::move(out).value(), "");
    jobs_.post([this, generation, error, ms, c = std::move(c)]() mutable {
      if (generation != stylize_generation_.load()) return;
      state_.model.stylizing = false;
      if (!error.empty()) {
        state_.model.error = error;
        state_.error("Stylization failed: " + error);
        return;
      }
      state_.model.error.clear();
      state_.model.last_stylize_ms = ms;
      state_.stylized = std::move(c);
    });
  });
}

void Editor::reset_online() {
  state_.online = Character{};
  state_.online_frames_done = 0;
  state_.model.online_steps = 0;
  state_.model.online_mean_ms = 0.0;
  if (!state_.style.online || !online_stylizer_ || prepared_model_clip_.num_frames() == 0) return;
  const StyleSettings& s = state_.style;
  if (Status st = online_stylizer_->reset(s.input_style, s.content); !st) {
    state_.error("Online mode: " + st.error());
    state_.style.online = false;
    return;
  }
  // The stream's output, on the model skeleton at the model's rate, filled as it plays.
  Clip clip;
  clip.skeleton = model_skeleton_;
  clip.fps = prepared_model_clip_.fps;
  clip.resize(prepared_model_clip_.num_frames());
  state_.online = make_character(std::move(clip), "");
  state_.online.world.assign(state_.online.world.size(), glm::vec3(0.0f));
  online_out_.assign(static_cast<size_t>(frame_dim_), 0.0f);
  fk_positions_.resize(static_cast<size_t>(model_skeleton_.num_joints()));
  fk_rotations_.resize(fk_positions_.size());
  online_pose_ = Clip{};
  online_pose_.skeleton = model_skeleton_;
  online_pose_.fps = clip.fps;
  online_pose_.resize(1);
}

void Editor::run_online() {
  if (!online_stylizer_ || state_.online.empty() || frame_dim_ <= 0) return;
  const int n = state_.online.num_frames();
  const int target = state_.online.frame_at(state_.playback.time_seconds(), false);
  // Going back in time restarts the stream: the LSTM state only moves forward.
  if (target + 1 < state_.online_frames_done) reset_online();
  if (state_.online.empty()) return;
  const int joints = model_skeleton_.num_joints();
  // Catch up at most a few frames per rendered frame so the UI stays responsive.
  int budget = 8;
  while (state_.online_frames_done <= target && state_.online_frames_done < n && budget-- > 0) {
    const int k = state_.online_frames_done;
    const std::span<const float> in(prepared_features_.data() + static_cast<size_t>(k) * frame_dim_,
                                    static_cast<size_t>(frame_dim_));
    StyleControl control = current_curve().at(k / state_.online.clip.fps);
    const auto start = Clock::now();
    Status st = online_stylizer_->step(in, control, online_out_);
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

    // Pose of the output frame: its local rotations, the root turned back into the world by
    // the input's heading and placed on the input's root path (the trajectory is carried).
    std::span<glm::quat> r = online_pose_.rotations(0);
    for (int j = 0; j < joints; ++j) {
      const float* q = online_out_.data() + 4 * j;
      r[j] = glm::normalize(glm::quat(q[0], q[1], q[2], q[3]));
    }
    forward_kinematics(prepared_model_clip_, k, fk_positions_, fk_rotations_);
    const float heading = heading_from_positions(model_skeleton_, fk_positions_);
    r[0] = glm::angleAxis(heading, glm::vec3(0, 1, 0)) * r[0];
    online_pose_.root_translations[0] = prepared_model_clip_.root_translations[k];
    forward_kinematics(online_pose_, 0, fk_positions_, fk_rotations_);
    std::copy(fk_positions_.begin(), fk_positions_.end(),
              state_.online.world.begin() + static_cast<std::ptrdiff_t>(k) * joints);
    ++state_.online_frames_done;
  }
}

}  // namespace styleerd::studio
