#include "core/pipeline/stylize_pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/model/clip_labels.h"
#include "core/model/features.h"
#include "core/model/model_file.h"
#include "core/model/stylizer_model.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/resample.h"

namespace styleerd {

namespace {

// How far under the input's floor a stylized foot may go before the lock lifts it
// (FootLockOptions::floor_tolerance_m): 1 cm, half the 2 cm the feet report counts as under.
constexpr float kFloorToleranceM = 0.01f;
// The ramp of a foot held where it lands (FootLockOptions::blend_seconds; a followed foot keeps
// the default 0.15 s): 2 frames at 30 fps. The ramps at either side of a held step reshaped
// the stylized gait around it, and shorter ones keep more of it: content 92.6% -> 93.8% on
// `val/`, style the same (docs/RESULTS.md, "Shorter ramps for held feet").
constexpr float kHeldBlendSeconds = 0.07f;

// Contacts of model frames at the input's rate: each input frame takes the nearest model
// frame's.
std::vector<float> at_input_rate(std::span<const float> model_contacts, const Clip& input,
                                 double model_fps) {
  constexpr int C = FeatureLayout::kNumContacts;
  const int frames = static_cast<int>(model_contacts.size() / C);
  const int input_frames = input.num_frames();
  std::vector<float> out(static_cast<size_t>(input_frames) * C, 0.0f);
  for (int k = 0; k < input_frames && frames > 0; ++k) {
    const double at = k / input.fps * model_fps;
    const int m = std::clamp(static_cast<int>(std::lround(at)), 0, frames - 1);
    std::copy_n(&model_contacts[static_cast<size_t>(m) * C], C, &out[static_cast<size_t>(k) * C]);
  }
  return out;
}

// The output's own contacts as extract_features finds them, and the heights of its contact
// points (4 a frame each, on the model skeleton).
struct OwnStance {
  std::vector<float> contacts, heights;
};

Result<OwnStance> output_stance(const Clip& model_clip) {
  Result<ClipFeatures> f = extract_features(model_clip);
  if (!f) return Error{f.error()};
  return OwnStance{frame_contacts(f->frames, f->layout), contact_heights(*f, model_clip.skeleton)};
}

glm::quat yaw(float radians) { return glm::angleAxis(radians, glm::vec3(0, 1, 0)); }

std::string detected_text(double share, int windows) {
  char text[80];
  std::snprintf(text, sizeof text, "detected, %.0f%% confidence over %d windows", 100.0 * share,
                windows);
  return text;
}

// The default's source text, with the detector's guess when it was uncertain.
std::string default_text(const InputLabels& l, const std::string& guess, double share,
                         bool uncertain, const char* flag) {
  std::string text = "default";
  if (uncertain && !guess.empty()) {
    char confidence[32];
    std::snprintf(confidence, sizeof confidence, " %.0f%%", 100.0 * share);
    const std::string& reason = l.detected.uncertain_reason;
    text += " (the detector is uncertain: " + guess + confidence +
            (reason.empty() ? std::string() : ", " + reason) + ")";
  }
  return text + "; pass " + flag + " to set it";
}

LegJoints leg_of(const Skeleton& s, int ankle, int toe) {
  LegJoints leg;
  leg.ankle = ankle;
  leg.toe = toe;
  leg.knee = ankle >= 0 ? s.parents[ankle] : -1;
  leg.hip = leg.knee >= 0 ? s.parents[leg.knee] : -1;
  return leg;
}

// The source joints driving a model leg (no toe where the model's is synthesized); invalid
// unless they form a leg on the source (is_leg_chain: segmented bones between are fine).
LegJoints source_leg(const Retargeter& r, const Skeleton& source, const LegJoints& model) {
  LegJoints leg{r.source_of(model.hip), r.source_of(model.knee), r.source_of(model.ankle),
                r.source_of(model.toe)};
  return is_leg_chain(source, leg) ? leg : LegJoints{};
}

// Pearson correlation; 0 when either series is constant.
float correlation(const std::vector<float>& a, const std::vector<float>& b) {
  const size_t n = a.size();
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= static_cast<double>(n);
  mb /= static_cast<double>(n);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 1e-12 && sbb > 1e-12 ? static_cast<float>(sab / std::sqrt(saa * sbb)) : 0.0f;
}

float knee_bend_deg(std::span<const glm::vec3> p, const LegJoints& leg) {
  const glm::vec3 thigh = p[leg.hip] - p[leg.knee], shin = p[leg.ankle] - p[leg.knee];
  if (glm::length(thigh) < 1e-6f || glm::length(shin) < 1e-6f) return 0.0f;
  const float c = glm::dot(glm::normalize(thigh), glm::normalize(shin));
  return 180.0f - glm::degrees(std::acos(std::clamp(c, -1.0f, 1.0f)));
}

}  // namespace

std::string InputLabels::style_source_text() const {
  switch (style_source) {
    case LabelSource::kGiven:
      return "given";
    case LabelSource::kFileName:
      return "file name";
    case LabelSource::kDetected:
      return detected_text(detected.style_share, detected.windows);
    case LabelSource::kDefault:
      break;
  }
  return default_text(*this, detected.style, detected.style_share, detected.style_uncertain,
                      "--input-style");
}

std::string InputLabels::content_source_text() const {
  switch (content_source) {
    case LabelSource::kGiven:
      return "given";
    case LabelSource::kFileName:
      return "file name";
    case LabelSource::kDetected:
      return detected_text(detected.content_share, detected.windows);
    case LabelSource::kDefault:
      break;
  }
  return default_text(*this, detected.content, detected.content_share, detected.content_uncertain,
                      "--content");
}

std::vector<glm::quat> canonical_pose(const std::string& model_path) {
  Result<ModelFile> file = read_model_file(model_path);
  if (!file) return {};
  return canonical_pose(file->normalizer.mean, file->skeleton.num_joints());
}

void pose_frame(const PreparedInput& p, int k, std::span<const float> row,
                std::span<glm::quat> local, glm::vec3& root_translation) {
  const int joints = p.layout.num_joints;
  const float* q = row.data() + p.layout.rotation_offset();
  for (int j = 0; j < joints; ++j, q += 4) {
    glm::quat r(q[0], q[1], q[2], q[3]);
    const float len = glm::length(r);
    r = len > 1e-8f ? r / len : glm::quat(1, 0, 0, 0);
    local[j] = j == 0 ? glm::normalize(yaw(p.heading_rad[k]) * r) : r;
  }
  // The trajectory is carried from the input (DESIGN.md), so the root follows its path.
  root_translation = p.model_clip->root_translations[k];
}

// ------------------------------------------------------------------------------ stream

StylizeStream::StylizeStream(Stylizer& stylizer, std::shared_ptr<const PreparedInput> prepared,
                             bool follow_stride, std::optional<OneEuroOptions> smoothing)
    : stylizer_(stylizer),
      prepared_(std::move(prepared)),
      out_(static_cast<size_t>(prepared_->layout.frame_dim()), 0.0f) {
  const PreparedInput& p = *prepared_;
  if (smoothing) filter_.emplace(p.layout.num_joints, p.model_fps(), *smoothing);
  if (follow_stride && p.model_clip && is_leg_chain(p.model_clip->skeleton, p.left_leg) &&
      is_leg_chain(p.model_clip->skeleton, p.right_leg)) {
    stride_.emplace(p.model_clip->skeleton, p.left_leg, p.right_leg, p.model_fps());
  }
}

Status StylizeStream::reset() {
  if (stride_) stride_->reset();
  if (filter_) filter_->reset();
  return stylizer_.reset(prepared_->labels.style, prepared_->labels.content);
}

Status StylizeStream::step(int k, const StyleControl& control, std::span<glm::quat> local,
                           glm::vec3& root_translation) {
  if (k < 0 || k >= prepared_->num_model_frames()) {
    return Error{"online stream: frame " + std::to_string(k) + " is outside the clip's " +
                 std::to_string(prepared_->num_model_frames()) + " frames"};
  }
  if (Status s = stylizer_.step(prepared_->frame(k), control, out_); !s) return s;
  if (filter_) {
    filter_->step(out_.data() + prepared_->layout.rotation_offset(), prepared_->layout.num_joints);
  }
  pose_frame(*prepared_, k, out_, local, root_translation);
  if (stride_) {
    const PreparedInput& p = *prepared_;
    root_translation = stride_->step(
        p.model_clip->rotations(k), local, root_translation,
        std::span<const float>(p.contacts).subspan(static_cast<size_t>(k) * 4, 4), control.alpha);
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------- pipeline

StylizePipeline::StylizePipeline(Stylizer& stylizer, LabelDetector detector)
    : stylizer_(stylizer), detector_(std::move(detector)) {}

const InputLabels& StylizePipeline::labels() const { return labels_; }

Status StylizePipeline::prepare(const Clip& input, const LabelRequest& request, const JointMap* map,
                                JobProgress* progress) {
  return prepare(std::make_shared<const Clip>(input), request, map, progress);
}

Status StylizePipeline::prepare(std::shared_ptr<const Clip> input, const LabelRequest& request,
                                const JointMap* map, JobProgress* progress) {
  prepared_.reset();
  labels_ = InputLabels{};
  model_result_ = Clip{};
  input_cache_ = InputCache{};
  Status s = choose_labels(input, request, map, progress);
  if (!s) {
    prepared_.reset();
    labels_ = InputLabels{};
  }
  return s;
}

Status StylizePipeline::choose_labels(const std::shared_ptr<const Clip>& shared_input,
                                      const LabelRequest& request, const JointMap* map,
                                      JobProgress* progress) {
  const Clip& input = *shared_input;
  // prepare_units(): the stylizer's prepare, and a second one when the detector's labels
  // change the first's (reported at once when there is none).
  const ProgressPart whole{progress, prepare_units(input.num_frames())};
  const int num_styles = static_cast<int>(stylizer_.styles().size());
  const int num_contents = static_cast<int>(stylizer_.contents().size());
  if (request.style >= num_styles || request.style < -1) {
    return Error{"input style index " + std::to_string(request.style) + " out of range"};
  }
  if (request.content >= num_contents || request.content < -1) {
    return Error{"content index " + std::to_string(request.content) + " out of range"};
  }
  InputLabels labels;
  const GuessedLabels guessed =
      request.file_name.empty()
          ? GuessedLabels{}
          : guess_labels(request.file_name, stylizer_.styles(), stylizer_.contents());
  auto choose = [](int given, int from_name, int fallback, int& value, LabelSource& source) {
    if (given >= 0) {
      value = given;
      source = LabelSource::kGiven;
    } else if (from_name >= 0) {
      value = from_name;
      source = LabelSource::kFileName;
    } else {
      value = fallback;
      source = LabelSource::kDefault;
    }
  };
  const int walk = stylizer_.find_content("walk");
  choose(request.style, guessed.style, stylizer_.neutral_style(), labels.style,
         labels.style_source);
  choose(request.content, guessed.content, walk >= 0 ? walk : 0, labels.content,
         labels.content_source);

  const bool style_open = labels.style_source == LabelSource::kDefault;
  const bool content_open = labels.content_source == LabelSource::kDefault;
  const bool detect = (style_open || content_open) && detector_;
  const ProgressPart first_part = whole.sub(detect ? whole.units / 2 : whole.units);
  const ProgressPart rest_part = whole.sub(whole.units - first_part.units);
  bool prepared_again = false;
  if (Status s = stylizer_.prepare(shared_input, labels.style, labels.content, map, first_part); !s)
    return s;
  if (detect) {
    Result<LabelReading> read = detector_(stylizer_.prepared_model_clip());
    if (!read) {
      labels.detector_error = read.error();
    } else {
      labels.detected = *read;
      const int before_style = labels.style, before_content = labels.content;
      // An uncertain reading is a guess: shown, never used (the default stays).
      if (const int s = stylizer_.find_style(read->style);
          style_open && s >= 0 && !read->style_uncertain) {
        labels.style = s;
        labels.style_source = LabelSource::kDetected;
      }
      if (const int c = stylizer_.find_content(read->content);
          content_open && c >= 0 && !read->content_uncertain) {
        labels.content = c;
        labels.content_source = LabelSource::kDetected;
      }
      if (labels.style != before_style || labels.content != before_content) {
        if (Status s =
                stylizer_.prepare(shared_input, labels.style, labels.content, map, rest_part);
            !s)
          return s;
        prepared_again = true;
      }
    }
  }
  if (!ProgressSteps(prepared_again ? ProgressPart{} : rest_part, 1).finish())
    return cancelled_error();

  auto p = std::make_shared<PreparedInput>();
  // The one copy of the input, shared with the stylizer when it was given the input itself.
  p->input = shared_input;
  p->model_clip = stylizer_.shared_prepared_model_clip();
  p->features = stylizer_.shared_prepared_features();
  p->layout = stylizer_.layout();
  p->labels = labels;
  labels_ = labels;
  p->contacts = frame_contacts(*p->features, p->layout);
  p->heading_rad = clip_headings(*p->model_clip);
  const Skeleton& model_skeleton = p->model_clip->skeleton;
  const FootJoints feet = find_foot_joints(model_skeleton);
  p->left_leg = leg_of(model_skeleton, feet.left_heel, feet.left_toe);
  p->right_leg = leg_of(model_skeleton, feet.right_heel, feet.right_toe);
  const Retargeter& r = retargeter();
  source_left_ = source_leg(r, input.skeleton, p->left_leg);
  source_right_ = source_leg(r, input.skeleton, p->right_leg);
  source_contacts_ = at_input_rate(p->contacts, input, p->model_fps());
  prepared_ = std::move(p);
  return Status::Ok();
}

Result<Clip> StylizePipeline::run(const PipelineSettings& settings, JobProgress* progress) {
  if (!prepared()) return Error{"stylize pipeline: run() before prepare()"};
  // run_units(): the decode, the foot lock and retargeting back, one unit a frame each.
  const int64_t frames = prepared_->input->num_frames();
  const ProgressPart decode_part{progress, frames}, lock_part{progress, frames};
  ProgressSteps lock_skipped(settings.foot_lock ? ProgressPart{} : lock_part, 1);
  ProgressSteps retarget_back(ProgressPart{progress, frames}, 1);
  Clip model;
  if (Status s = decode(settings, model, decode_part); !s) return Error{s.error()};
  // The steps the lock holds: the input's, or for a transfer through the neutral style those
  // of its first stage (Stylizer::lock_contacts), on the model's frames and the input's.
  // With lock_own_stance, cut to the output's own stance (limit_to_own_stance), a walking
  // step the output's stance misses held where the stylized foot is lowest.
  std::vector<float> held_contacts, held_source_contacts;
  const bool via = stylizer_.goes_via_neutral(settings.curve.target);
  went_via_neutral_ = via;
  // Feet that follow the input's follow them through its whole contacts.
  const bool follow = settings.feet_follow_input && !via;
  const bool own_stance = settings.foot_lock && settings.lock_own_stance && !follow;
  if (via || own_stance) {
    if (via) {
      Result<std::vector<float>> c = stylizer_.lock_contacts(settings.curve);
      if (!c) return Error{c.error()};
      held_contacts = std::move(c).value();
    } else {
      held_contacts = prepared_->contacts;
    }
    if (own_stance) {
      Result<OwnStance> own = output_stance(model);
      if (!own) return Error{own.error()};
      held_contacts = limit_to_own_stance(held_contacts, own->contacts,
                                          {.fps = prepared_->model_fps()}, own->heights);
    }
    held_source_contacts = at_input_rate(held_contacts, *prepared_->input, prepared_->model_fps());
  }
  const bool held_other = via || own_stance;  // the held steps are not p.contacts
  if (settings.last_run) {
    // The rest of the run needs the input, the contacts and the legs, not the frame vectors or
    // the input on the model skeleton.
    auto rest = std::make_shared<PreparedInput>(*prepared_);
    rest->features.reset();
    rest->model_clip.reset();
    prepared_ = std::move(rest);
    std::vector<float>().swap(out_features_);
    stylizer_.release_prepared_frames();
  }
  const PreparedInput& p = *prepared_;
  const std::vector<float>& held_source = held_other ? held_source_contacts : source_contacts_;
  const bool on_source = source_left_.valid() && source_right_.valid();
  if (settings.foot_lock && !on_source) {
    FootLockOptions lock;
    lock.min_knee_bend_deg = settings.min_knee_bend_deg;
    lock.progress = lock_part;
    if (Status s = apply_foot_lock(model, p.left_leg, p.right_leg,
                                   held_other ? held_contacts : p.contacts, lock);
        !s)
      return Error{s.error()};
  }
  if (!lock_skipped.finish()) return cancelled_error();
  // Every input frame, at the input's rate (the model runs at its own).
  Clip at_input_rate = resample(model, p.input->fps, p.input->num_frames());
  if (settings.last_run) model = Clip{};
  // A run that others will follow (the editor's slider) keeps what the rest of it reads of
  // the input, which no setting changes: its world positions and its own retarget.
  if (!settings.last_run && input_cache_.num_frames != p.input->num_frames() &&
      static_cast<int64_t>(p.input->num_frames()) * p.input->num_joints() <=
          kInputCacheJointFrames) {
    input_cache_.positions = world_positions_all_frames(*p.input);
    input_cache_.poses = retargeter().input_poses(*p.input);
    input_cache_.num_frames = p.input->num_frames();
  }
  const bool cached = input_cache_.num_frames == p.input->num_frames();
  Result<Clip> back = cached ? retargeter().to_source(at_input_rate, *p.input, input_cache_.poses)
                             : retargeter().to_source(at_input_rate, *p.input);
  at_input_rate = Clip{};  // before the foot lock and the report
  if (!back) return Error{back.error()};
  Clip out = std::move(back).value();
  out.name = p.input->name;
  if (settings.foot_lock && on_source) {
    FootLockOptions lock;
    lock.reference = p.input.get();
    if (cached) lock.reference_positions = input_cache_.positions;
    // Held where the stylized feet land unless asked to follow the input's; through neutral
    // the held steps are the first stage's, not the input's, so the feet hold their own
    // places on them either way. The input gives the floor.
    lock.follow_reference = follow;
    if (!follow) lock.blend_seconds = kHeldBlendSeconds;
    lock.keep_above_reference_floor = true;
    lock.floor_tolerance_m = kFloorToleranceM;
    // A style that straightens the legs over the input's lower body stands up (docs/RESULTS.md:
    // a styled input to neutral kept its bent knees otherwise).
    lock.raise_body_to_floor = true;
    // Lowering the body to reach a followed foot keeps it on the input's; a held foot is let go
    // where the stylized foot lifts instead (lock_own_stance), and a lowered body is read as
    // another action (docs/RESULTS.md).
    lock.lower_hips_to_reach = lock.follow_reference;
    lock.min_knee_bend_deg = settings.min_knee_bend_deg;
    // The root at the output's own pace: planted feet stay where its body put them.
    if (settings.follow_stride) lock.shift_with_body = retargeter().source_of(0);
    lock.up = source_up();
    lock.progress = lock_part;
    if (Status s = apply_foot_lock(out, source_left_, source_right_, held_source, lock); !s)
      return Error{s.error()};
  }
  if (progress && progress->cancelled()) return cancelled_error();
  model_result_ = std::move(model);
  if (on_source) {
    feet_ = measure_feet(
        *p.input, out, source_left_, source_right_, held_source, 0, -1, source_up(),
        retargeter().source_of(0),
        cached ? std::span<const glm::vec3>(input_cache_.positions) : std::span<const glm::vec3>());
  } else {
    feet_ = FeetReport{};
    feet_.on_source_skeleton = false;
  }
  if (settings.last_run) input_cache_ = InputCache{};
  retarget_back.finish();
  return out;
}

glm::vec3 StylizePipeline::source_up() const {
  return glm::conjugate(retargeter().source_up_rotation()) * glm::vec3(0.0f, 1.0f, 0.0f);
}

Status StylizePipeline::decode(const PipelineSettings& settings, Clip& model,
                               ProgressPart progress) {
  const PreparedInput& p = *prepared_;
  const int frames = p.num_model_frames();
  const size_t dim = static_cast<size_t>(p.layout.frame_dim());
  model.name = p.input->name;
  model.skeleton = p.model_clip->skeleton;
  model.fps = p.model_fps();
  model.resize(frames);
  ProgressSteps steps(progress, frames);
  StylizeOptions options = stylizer_.options();
  options.input_residual = settings.input_residual;
  options.via_neutral = settings.via_neutral;
  options.lock_own_stance = settings.lock_own_stance;
  stylizer_.set_options(options);
  if (settings.online) {
    StylizeStream stream(stylizer_, prepared_, settings.follow_stride,
                         settings.smooth_output ? std::optional(settings.smoothing) : std::nullopt);
    if (Status s = stream.reset(); !s) return s;
    for (int k = 0; k < frames; ++k) {
      const StyleControl control = settings.curve.at(k / p.model_fps());
      if (Status s = stream.step(k, control, model.rotations(k), model.root_translations[k]); !s)
        return s;
      if (!steps.step(k)) return cancelled_error();
    }
  } else {
    // Decoded in pieces of kChunkFrames, so the output's frame vectors are never all held;
    // smaller ones when a job watches, so that a cancel stops it soon (the frames are the
    // same to the bit in pieces of any size).
    const int chunk_frames = progress.job ? 128 : 2048;
    std::optional<RotationFilter> filter;
    if (settings.smooth_output)
      filter.emplace(p.layout.num_joints, p.model_fps(), settings.smoothing);
    std::optional<StrideSpeed> stride;
    if (settings.follow_stride && is_leg_chain(model.skeleton, p.left_leg) &&
        is_leg_chain(model.skeleton, p.right_leg)) {
      stride.emplace(p.model_clip->skeleton, p.left_leg, p.right_leg, p.model_fps());
    }
    out_features_.resize(static_cast<size_t>(std::min(frames, chunk_frames)) * dim);
    for (int first = 0; first < frames; first += chunk_frames) {
      const int count = std::min(chunk_frames, frames - first);
      const std::span<float> chunk(out_features_.data(), static_cast<size_t>(count) * dim);
      if (Status s = stylizer_.stylize_features(settings.curve, chunk, first); !s) return s;
      for (int i = 0; i < count; ++i) {
        const int k = first + i;
        if (filter) {
          filter->step(chunk.data() + i * dim + p.layout.rotation_offset(), p.layout.num_joints);
        }
        pose_frame(p, k, std::span<const float>(chunk).subspan(i * dim, dim), model.rotations(k),
                   model.root_translations[k]);
        if (stride) {
          model.root_translations[k] = stride->step(
              p.model_clip->rotations(k), model.rotations(k), model.root_translations[k],
              std::span<const float>(p.contacts).subspan(static_cast<size_t>(k) * 4, 4),
              settings.curve.at(k / p.model_fps()).alpha);
        }
      }
      if (!steps.step(first + count - 1)) return cancelled_error();
    }
  }
  return Status::Ok();
}

void StylizePipeline::release() {
  prepared_.reset();
  labels_ = InputLabels{};
  std::vector<float>().swap(out_features_);
  model_result_ = Clip{};
  std::vector<float>().swap(source_contacts_);
  feet_ = FeetReport{};
  went_via_neutral_ = false;
  input_cache_ = InputCache{};
  stylizer_.release_prepared();
}

FeetReport measure_feet(const Clip& input, const Clip& output, const LegJoints& left,
                        const LegJoints& right, std::span<const float> contacts, int first,
                        int last, glm::vec3 up, int body_root,
                        std::span<const glm::vec3> input_positions) {
  FeetReport r;
  const int frames = input.num_frames(), n = input.num_joints();
  if (frames == 0 || output.num_frames() != frames || !is_leg_chain(input.skeleton, left) ||
      !is_leg_chain(input.skeleton, right)) {
    return r;
  }
  if (last < 0 || last >= frames) last = frames - 1;
  up = glm::length(up) > 1e-6f ? glm::normalize(up) : glm::vec3(0.0f, 1.0f, 0.0f);
  // The slide while planted (mean_contact_slide_m_s's measure) of both clips, taken in the
  // pass below: one forward-kinematics pass over each clip for the whole report.
  constexpr int kNumContacts = FeatureLayout::kNumContacts;
  const bool with_contacts = contacts.size() == static_cast<size_t>(frames) * kNumContacts;
  ContactSlide slide_in(left, right, input.fps, up), slide_out(left, right, output.fps, up);
  // The body: `body_root` and below (parents come before their children).
  std::vector<char> body(static_cast<size_t>(n), body_root < 0 || body_root >= n ? 1 : 0);
  for (int j = 0; j < n && body_root >= 0 && body_root < n; ++j) {
    const int parent = input.skeleton.parents[j];
    body[j] = j == body_root || (parent >= 0 && body[parent]);
  }
  // The feet: the ankles and below (toes, toe ends): the floor is their lowest in the input.
  std::vector<char> foot(static_cast<size_t>(n), 0);
  for (int j = 0; j < n; ++j) {
    const int parent = input.skeleton.parents[j];
    foot[j] = j == left.ankle || j == right.ankle || (parent >= 0 && foot[parent]);
  }
  float in_floor = 1e30f;
  const int left_toe = left.toe >= 0 ? left.toe : left.ankle;
  const int right_toe = right.toe >= 0 ? right.toe : right.ankle;
  auto h = [&](glm::vec3 p) { return glm::dot(p, up); };
  // One pass over the frames, forward kinematics a frame at a time (memory per joint, not per
  // joint and frame: a 100k-frame clip would otherwise hold every world position twice).
  std::vector<glm::vec3> pi(static_cast<size_t>(n)), po(pi.size());
  std::vector<glm::quat> ri(pi.size()), ro(pi.size());
  float in_heel = 1e30f, out_heel = 1e30f, in_toe = 1e30f, out_toe = 1e30f;
  std::vector<float> ankle_in[2], ankle_out[2];
  for (int side = 0; side < 2; ++side) {
    ankle_in[side].resize(static_cast<size_t>(frames));
    ankle_out[side].resize(static_cast<size_t>(frames));
  }
  std::vector<float> in_lowest(static_cast<size_t>(frames)), out_lowest(in_lowest.size());
  double distance = 0.0, travel_in = 0.0, travel_out = 0.0;
  const int traveller = body_root >= 0 && body_root < n ? body_root : 0;
  glm::vec3 last_in(0.0f), last_out(0.0f);
  auto across = [&](glm::vec3 v) { return glm::length(v - up * h(v)); };
  const bool cached_input = input_positions.size() == static_cast<size_t>(frames) * n;
  for (int f = 0; f < frames; ++f) {
    if (cached_input) {
      std::copy_n(&input_positions[static_cast<size_t>(f) * n], n, pi.begin());
    } else {
      forward_kinematics(input, f, pi, ri);
    }
    forward_kinematics(output, f, po, ro);
    if (f > 0) {
      travel_in += across(pi[traveller] - last_in);
      travel_out += across(po[traveller] - last_out);
    }
    last_in = pi[traveller];
    last_out = po[traveller];
    if (with_contacts) {
      const std::span<const float> c =
          contacts.subspan(static_cast<size_t>(f) * kNumContacts, kNumContacts);
      r.held_frames += c[0] > 0.5f || c[1] > 0.5f || c[2] > 0.5f || c[3] > 0.5f ? 1 : 0;
      slide_in.add(pi, c);
      slide_out.add(po, c);
    }
    in_heel = std::min({in_heel, h(pi[left.ankle]), h(pi[right.ankle])});
    out_heel = std::min({out_heel, h(po[left.ankle]), h(po[right.ankle])});
    in_toe = std::min({in_toe, h(pi[left_toe]), h(pi[right_toe])});
    out_toe = std::min({out_toe, h(po[left_toe]), h(po[right_toe])});
    float lowest_in = 1e30f, lowest_out = 1e30f;
    for (int j = 0; j < n; ++j) {
      distance += glm::length(po[j] - pi[j]);
      if (foot[j]) in_floor = std::min(in_floor, h(pi[j]));
      if (!body[j]) continue;
      lowest_in = std::min(lowest_in, h(pi[j]));
      lowest_out = std::min(lowest_out, h(po[j]));
    }
    in_lowest[f] = lowest_in;
    out_lowest[f] = lowest_out;
    ankle_in[0][f] = h(pi[left.ankle]);
    ankle_in[1][f] = h(pi[right.ankle]);
    ankle_out[0][f] = h(po[left.ankle]);
    ankle_out[1][f] = h(po[right.ankle]);
    if (f >= first && f <= last) {
      r.deepest_knee_input_deg =
          std::max({r.deepest_knee_input_deg, knee_bend_deg(pi, left), knee_bend_deg(pi, right)});
      r.deepest_knee_output_deg =
          std::max({r.deepest_knee_output_deg, knee_bend_deg(po, left), knee_bend_deg(po, right)});
    }
  }
  r.slide_input_cm_s = 100.0f * slide_in.mean_m_s();
  r.slide_output_cm_s = 100.0f * slide_out.mean_m_s();
  r.lowest_heel_input_cm = 100.0f * in_heel;
  r.lowest_heel_output_cm = 100.0f * out_heel;
  r.lowest_toe_input_cm = 100.0f * in_toe;
  r.lowest_toe_output_cm = 100.0f * out_toe;
  r.floor_cm = 100.0f * in_floor;
  const float limit_m = (r.floor_cm - 2.0f) / 100.0f;
  for (int f = 0; f < frames; ++f) {
    r.frames_under_input += in_lowest[f] < limit_m ? 1 : 0;
    r.frames_under_output += out_lowest[f] < limit_m ? 1 : 0;
  }
  r.mean_joint_distance_cm =
      static_cast<float>(100.0 * distance / (static_cast<double>(frames) * n));
  // Under a centimetre of travel there is no pace to compare.
  r.pace = travel_in > 0.01 ? static_cast<float>(travel_out / travel_in) : 1.0f;
  for (int side = 0; side < 2; ++side) {
    r.foot_height_correlation += 0.5f * correlation(ankle_in[side], ankle_out[side]);
  }
  return r;
}

}  // namespace styleerd
