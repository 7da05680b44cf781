#include "core/model/stylizer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/model/fast_generator.h"
#include "core/motion/foot_lock.h"
#include "core/motion/humanoid_match.h"
#include "core/motion/resample.h"
#include "core/motion/stride_speed.h"

namespace styleerd {

// ------------------------------------------------------------------------- controls, curves

std::vector<float> StyleControl::weights(int num_styles, int input_style, int neutral_style) const {
  std::vector<float> w(num_styles, 0.0f);
  fill_weights(input_style, neutral_style, w);
  return w;
}

void StyleControl::fill_weights(int input_style, int neutral_style, std::span<float> w) const {
  std::fill(w.begin(), w.end(), 0.0f);
  w[input_style] += 1.0f - alpha;
  if (style_b < 0 || style_b == style_a) {
    w[style_a] += alpha;
    return;
  }
  float a_share = 1.0f - mix, b_share = mix;
  const auto plain = [&](int s) { return s == neutral_style || s == input_style; };
  if (!plain(style_a) && !plain(style_b)) {
    // Two styles proper: each at full strength until the other's share passes one half.
    a_share = std::min(1.0f, 2.0f * (1.0f - mix));
    b_share = std::min(1.0f, 2.0f * mix);
  }
  w[style_a] += alpha * a_share;
  w[style_b] += alpha * b_share;
}

StyleCurve StyleCurve::constant(const StyleControl& control) {
  StyleCurve curve;
  curve.target = {control.style_a, control.style_b, control.mix};
  curve.keys = {AlphaKey{0.0, control.alpha}};
  return curve;
}

float StyleCurve::alpha_at(double t) const {
  if (keys.empty()) return 1.0f;
  if (t <= keys.front().time_seconds) return keys.front().alpha;
  if (t >= keys.back().time_seconds) return keys.back().alpha;
  const auto next = std::upper_bound(
      keys.begin(), keys.end(), t, [](double v, const AlphaKey& k) { return v < k.time_seconds; });
  const AlphaKey& b = *next;
  const AlphaKey& a = *(next - 1);
  const double u = (t - a.time_seconds) / (b.time_seconds - a.time_seconds);
  return static_cast<float>(a.alpha + u * (b.alpha - a.alpha));
}

StyleControl StyleCurve::at(double t) const { return target.with_alpha(alpha_at(t)); }

Result<std::vector<AlphaKey>> StyleCurve::parse_keys(std::string_view text,
                                                     const std::string& name) {
  std::vector<AlphaKey> keys;
  std::istringstream in{std::string(text)};
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    AlphaKey key;
    std::string extra;
    if (!(fields >> key.time_seconds)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank
      return Error{name + ":" + std::to_string(line_number) +
                   ": expected 'time_seconds alpha', got '" + line + "'"};
    }
    if (!(fields >> key.alpha) || (fields >> extra)) {
      return Error{name + ":" + std::to_string(line_number) +
                   ": expected 'time_seconds alpha', got '" + line + "'"};
    }
    if (!std::isfinite(key.time_seconds) || !std::isfinite(key.alpha)) {
      return Error{name + ":" + std::to_string(line_number) + ": values must be finite"};
    }
    if (!keys.empty() && key.time_seconds <= keys.back().time_seconds) {
      return Error{name + ":" + std::to_string(line_number) + ": times must increase"};
    }
    keys.push_back(key);
  }
  if (keys.empty()) return Error{name + ": no keyframes"};
  return keys;
}

Result<std::vector<AlphaKey>> StyleCurve::load_keys(const std::string& path) {
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return Error{bytes.error()};
  return parse_keys(*bytes, path);
}

const char* input_residual_name(InputResidual residual) {
  switch (residual) {
    case InputResidual::kOff:
      return "off";
    case InputResidual::kFade:
      return "fade";
    case InputResidual::kFull:
      return "full";
  }
  return "full";
}

std::optional<InputResidual> parse_input_residual(std::string_view name) {
  for (InputResidual r : {InputResidual::kOff, InputResidual::kFade, InputResidual::kFull}) {
    if (name == input_residual_name(r)) return r;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------- Impl

struct Stylizer::Impl {
  std::shared_ptr<const StylizerModel> model;
  const ModelFile& file;
  FastGenerator fast;
  std::unique_ptr<GeneratorBackend> custom;  // set_generator(); null: the fast path
  GeneratorBackend* generator = nullptr;     // fast or custom
  StylizeOptions options;
  int frame_dim = 0, latent = 0, num_branches = 0;
  int vel_offset = 0, contact_offset = 0;

  // Online state.
  bool stream_ready = false;
  int stream_style = -1, stream_content = -1;
  std::vector<BranchState> states;   // neutral first, then branches
  std::vector<char> branch_running;  // per branch: stepped on the previous frame
  std::vector<float> x_norm, z, z_prime, branch_out, weights, rotations, velocities;
  // The reconstruction (the input's own style as the target), for the input residual.
  std::vector<float> z_prime_rec, weights_rec, rotations_rec, velocities_rec;

  // Whole-clip state.
  bool prepared = false;
  int input_style = -1, content = -1;
  std::shared_ptr<const Clip> input;       // as given (shared with the pipeline)
  std::shared_ptr<const Clip> model_clip;  // on the model skeleton at fps() (shared too)
  Clip resampled_input, last_model_clip;
  bool resampled = false;  // the input is not at the model's rate: resampled_input holds it
  const Clip& source_at_fps() const { return resampled ? resampled_input : *input; }
  std::optional<Retargeter> retargeter;
  std::vector<glm::quat> canonical;  // canonical_pose of the model file, per model joint
  ClipFeatures features;             // its frames live in `frames` (shared with the pipeline)
  std::shared_ptr<std::vector<float>> frames;  // raw frame vectors, T * frame_dim
  std::vector<float> neutral_out;              // T * latent
  std::vector<float> branches_out;             // branch * T * latent
  // Branches computed on demand (run_cached_branches with every_branch false, the second
  // stage through neutral): the encoder's output kept, and which branches_out are filled.
  std::vector<float> encoded;               // T * latent, empty when every branch was run
  std::vector<char> branch_ready;           // per branch
  std::vector<float> frame_weights;         // T * num_styles, scratch
  std::vector<float> residual_weights;      // T, scratch
  std::vector<float> stylized;              // T * frame_dim, scratch
  std::vector<float> stylized_z_prime;      // T * latent, scratch
  std::vector<float> stylized_z_prime_rec;  // T * latent, scratch: the reconstruction's
  // With cached branches: every frame's reconstruction (rotations 4J, then normalized
  // velocities 3J), decoded once by the first stylization that needs it; it depends on the
  // prepared clip alone, so slider changes only compose it. Empty until then.
  std::vector<float> reconstruction;
  // Without cached branches (StylizeOptions::cache_branches off): the branches' states after
  // frame uncached_next - 1 (neutral first), so that pieces in order continue them.
  bool branches_cached = true;
  int uncached_next = -1;  // -1: not started
  std::vector<BranchState> uncached_states;

  // Fills zp (count * latent) with z' = r_0(z)_t + sum_s w_s(t) r_s(z)_t for frames
  // [first, first + count) by running the encoder and the branches, as prepare() does for the
  // cache and in the same order of operations, so the floats are the cached path's.
  // Fills `reconstruction` from the cached branches.
  void decode_reconstruction();
  // With `zp_rec`, the reconstruction's z' (weight 1 on input_style) into it as well.
  void run_uncached_branches(int first, size_t count, std::vector<float>& zp,
                             std::vector<float>* zp_rec);

  explicit Impl(std::shared_ptr<const StylizerModel> m)
      : model(std::move(m)), file(model->file()), fast(model->weights()), generator(&fast) {
    frame_dim = file.layout.frame_dim();
    latent = file.network.latent_dim;
    num_branches = model->num_branches();
    vel_offset = file.layout.velocity_offset();
    contact_offset = file.layout.contact_offset();
    canonical = canonical_pose(file.normalizer.mean, file.skeleton.num_joints());
    x_norm.assign(frame_dim, 0.0f);
    z.assign(latent, 0.0f);
    z_prime.assign(latent, 0.0f);
    branch_out.assign(latent, 0.0f);
    weights.assign(file.styles.size(), 0.0f);
    rotations.assign(4 * file.layout.num_joints, 0.0f);
    velocities.assign(3 * file.layout.num_joints, 0.0f);
    z_prime_rec.assign(latent, 0.0f);
    weights_rec.assign(file.styles.size(), 0.0f);
    rotations_rec.assign(4 * file.layout.num_joints, 0.0f);
    velocities_rec.assign(3 * file.layout.num_joints, 0.0f);
    states.resize(1 + num_branches);
  }

  // The residual's weight at `alpha` (InputResidual).
  float residual_weight(float alpha) const {
    switch (options.input_residual) {
      case InputResidual::kOff:
        return 0.0f;
      case InputResidual::kFade:
        return std::clamp(1.0f - alpha, 0.0f, 1.0f);
      case InputResidual::kFull:
        return 1.0f;
    }
    return 0.0f;
  }

  // The reconstruction's style weights: all on the input's own style.
  void fill_reconstruction_weights(int input) {
    std::fill(weights_rec.begin(), weights_rec.end(), 0.0f);
    weights_rec[input] = 1.0f;
  }

  // Composes the residual from the reconstruction (rec_rot, rec_vel: decoded, velocities
  // normalized) to the input (a raw frame vector) onto the decoded rot and vel at weight w.
  void apply_residual(const float* rec_rot, const float* rec_vel, const float* input_raw, float w,
                      float* rot, float* vel) const {
    if (w == 0.0f) return;
    const int J = file.layout.num_joints;
    const float* in_rot = input_raw + file.layout.rotation_offset();
    for (int j = 0; j < J; ++j) {
      const float* r = rec_rot + 4 * j;
      const float* i = in_rot + 4 * j;
      const glm::quat q_rec(r[0], r[1], r[2], r[3]);
      const glm::quat q_in(i[0], i[1], i[2], i[3]);
      glm::quat c = glm::conjugate(q_rec) * q_in;
      if (c.w < 0.0f) c = -c;
      if (w != 1.0f) c = glm::slerp(glm::quat(1.0f, 0.0f, 0.0f, 0.0f), c, w);
      float* o = rot + 4 * j;
      const glm::quat q_style(o[0], o[1], o[2], o[3]);
      glm::quat q = glm::normalize(q_style * c);
      // The stylized rotation's hemisphere, as the decoder gave it.
      if (glm::dot(q, q_style) < 0.0f) q = -q;
      o[0] = q.w;
      o[1] = q.x;
      o[2] = q.y;
      o[3] = q.z;
    }
    for (int k = 0; k < 3 * J; ++k) {
      const float in_norm = (input_raw[vel_offset + k] - file.normalizer.mean[vel_offset + k]) /
                            file.normalizer.std[vel_offset + k];
      vel[k] += w * (in_norm - rec_vel[k]);
    }
  }

  Status check_control(const StyleControl& c) const {
    const int n = static_cast<int>(file.styles.size());
    if (c.style_a < 0 || c.style_a >= n) {
      return Error{"style index " + std::to_string(c.style_a) + " out of range"};
    }
    if (c.style_b < -1 || c.style_b >= n) {
      return Error{"style index " + std::to_string(c.style_b) + " out of range"};
    }
    if (!std::isfinite(c.alpha) || !std::isfinite(c.mix)) {
      return Error{"alpha and mix must be finite"};
    }
    return Status::Ok();
  }
  Status check_labels(int style, int content) const {
    if (style < 0 || style >= static_cast<int>(file.styles.size())) {
      return Error{"input style index " + std::to_string(style) + " out of range"};
    }
    if (content < 0 || content >= static_cast<int>(file.contents.size())) {
      return Error{"content index " + std::to_string(content) + " out of range"};
    }
    return Status::Ok();
  }

  // Rotations (4J, unit) -> root-relative positions in the heading frame (as
  // ForwardKinematicsImpl: the root's rotation applied, root at the origin).
  void positions_from_rotations(const float* rot, float* pos) const {
    const Skeleton& s = file.skeleton;
    const int J = s.num_joints();
    glm::quat world[64];
    glm::vec3 p[64];
    for (int j = 0; j < J; ++j) {
      const glm::quat q(rot[4 * j], rot[4 * j + 1], rot[4 * j + 2], rot[4 * j + 3]);
      const int parent = s.parents[j];
      if (parent < 0) {
        world[j] = q;
        p[j] = glm::vec3(0);
      } else {
        world[j] = world[parent] * q;
        p[j] = p[parent] + world[parent] * s.rest_offsets[j];
      }
      pos[3 * j] = p[j].x;
      pos[3 * j + 1] = p[j].y;
      pos[3 * j + 2] = p[j].z;
    }
  }

  // Decoded rotations and normalized velocities -> a raw frame vector; contacts copied.
  void assemble(const float* rot, const float* vel_norm, const float* input_raw, float* out) const {
    const int J = file.layout.num_joints;
    std::copy_n(rot, 4 * J, out);
    positions_from_rotations(rot, out + file.layout.position_offset());
    for (int k = 0; k < 3 * J; ++k) {
      out[vel_offset + k] =
          vel_norm[k] * file.normalizer.std[vel_offset + k] + file.normalizer.mean[vel_offset + k];
    }
    std::copy_n(input_raw + contact_offset, FeatureLayout::kNumContacts, out + contact_offset);
  }

  // The encoder, the neutral branch and every branch over `frames`, kept in neutral_out and
  // branches_out; with every_branch false the style branches are left for ensure_branch()
  // (the encoder's output kept in `encoded`).
  Status run_cached_branches(ProgressPart branches_part, bool every_branch = true);
  // Branch b's outputs over the frames from `encoded`, if not yet run (the same floats as
  // run_cached_branches makes: the branch reads the encoder's output only).
  void ensure_branch(int b);

  // Frames [first, first + out.size() / frame_dim) of the prepared clip into `out`: through
  // the neutral style when the curve's target asks for it (goes_via_neutral), else direct.
  Status run_stylize_features(const StyleCurve& curve, std::span<float> out, int first);
  // The same by the model alone, for any target.
  Status run_direct(const StyleCurve& curve, std::span<float> out, int first);

  // Online: reset() and step() of this stream, the latter for any target.
  void reset_stream(int input_style, int content);
  void step_direct(std::span<const float> frame, const StyleControl& control, std::span<float> out);

  // Style to style through the neutral style (StylizeOptions::via_neutral): for a styled
  // input and a target of other styles, this stream's transfer to the neutral style (at the
  // control's alpha) is the neutral input of a second stream on the same model, `pivot`,
  // which transfers it to the target. Made on first use; it runs on the fast path.
  bool goes_via_neutral(const StyleTarget& target, int input) const {
    const int neutral = model->neutral_style();
    const auto proper = [&](int s) { return s != input && s != neutral; };
    if (!options.via_neutral || input == neutral || !proper(target.style_a)) return false;
    return target.style_b < 0 || target.style_b == target.style_a || target.mix == 0.0f ||
           proper(target.style_b);
  }
  Impl& pivot_impl() {
    if (!pivot) {
      pivot = std::make_unique<Impl>(model);
      pivot->options = options;  // set_options() keeps them the same
    }
    return *pivot;
  }
  // Whole clip: forgets the pivot's frames (a new clip, options or generator).
  void drop_pivot_frames() {
    pivot_filled = 0;
    pivot_keys.clear();
    if (pivot) pivot->release_frames();
  }
  // The first stage's frame as the second stage's input: the decoder's velocities replaced by
  // the input's world velocities plus the change of the first stage's root-relative positions
  // against the input's (backward differences, as extract_features makes an input's; the
  // turning of the heading frame between the two frames is left out). `prev_*` are frame f-1
  // (nullptr at a stream's first frame: the input's velocities).
  void first_stage_velocities(const float* in, const float* prev_in, const float* prev_stage,
                              float* stage) const {
    const int J = file.layout.num_joints;
    const int pos = file.layout.position_offset();
    const float fps = static_cast<float>(file.fps);
    for (int k = 0; k < 3 * J; ++k) {
      float v = in[vel_offset + k];
      if (prev_in != nullptr && prev_stage != nullptr) {
        v += ((stage[pos + k] - in[pos + k]) - (prev_stage[pos + k] - prev_in[pos + k])) * fps;
      }
      stage[vel_offset + k] = v;
    }
  }
  // The pivot's frames [0, need) made for `curve`'s first stage (the pivot set up for it first
  // when it holds another's): fill_first_stage() from what it holds.
  Status first_stage(const StyleCurve& curve, int need);
  Status fill_first_stage(const StyleCurve& curve, int need);
  // Stylizer::lock_contacts.
  Status lock_contacts(const StyleCurve& curve, std::vector<float>& out);
  // Frees what release_prepared_frames() frees.
  void release_frames();
  std::unique_ptr<Impl> pivot;
  std::vector<AlphaKey> pivot_keys;  // the first stage's alpha keys, whose frames pivot holds
  int pivot_filled = 0;              // of them, frames [0, pivot_filled) are made
  bool pivot_streaming = false;      // online: the pivot's stream runs since its reset
  std::vector<float> pivot_frame;    // online: the first stage's output frame
  std::vector<float> pivot_prev_in, pivot_prev_frame;  // online: both of the frame before
  // `stylized` frames -> clip on the model skeleton (trajectory of the input), foot lock,
  // back onto the source skeleton.
  Result<Clip> finish_clip(const StyleCurve& curve);
};

Stylizer::Stylizer(std::shared_ptr<const StylizerModel> model)
    : impl_(std::make_unique<Impl>(std::move(model))) {}
Stylizer::~Stylizer() = default;

Result<std::unique_ptr<Stylizer>> Stylizer::load(const std::string& path) {
  Result<std::shared_ptr<const StylizerModel>> model = StylizerModel::load(path);
  if (!model) return Error{model.error()};
  return std::make_unique<Stylizer>(std::move(model).value());
}

const std::vector<std::string>& Stylizer::styles() const { return impl_->file.styles; }
const std::vector<std::string>& Stylizer::contents() const { return impl_->file.contents; }
int Stylizer::neutral_style() const { return impl_->model->neutral_style(); }
int Stylizer::find_style(std::string_view name) const { return impl_->model->find_style(name); }
int Stylizer::find_content(std::string_view name) const { return impl_->model->find_content(name); }
const Skeleton& Stylizer::model_skeleton() const { return impl_->file.skeleton; }
const FeatureLayout& Stylizer::layout() const { return impl_->file.layout; }
double Stylizer::fps() const { return impl_->file.fps; }
const StylizerModel& Stylizer::model() const { return *impl_->model; }
const std::shared_ptr<const StylizerModel>& Stylizer::shared_model() const { return impl_->model; }
void Stylizer::set_generator(std::unique_ptr<GeneratorBackend> generator) {
  Impl& m = *impl_;
  m.custom = std::move(generator);
  m.generator = m.custom ? m.custom.get() : &m.fast;
  m.stream_ready = false;
  m.prepared = false;
  m.drop_pivot_frames();
}
bool Stylizer::uses_fast_path() const { return impl_->generator == &impl_->fast; }
void Stylizer::set_options(const StylizeOptions& options) {
  Impl& m = *impl_;
  // The pivot's prepared input is the first stage's output, which the residual shapes.
  if (options.input_residual != m.options.input_residual) m.drop_pivot_frames();
  m.options = options;
  if (m.pivot) m.pivot->options = options;
}
const StylizeOptions& Stylizer::options() const { return impl_->options; }

// ------------------------------------------------------------------------------- online

Status Stylizer::reset(int input_style, int content) {
  Impl& m = *impl_;
  if (Status s = m.check_labels(input_style, content); !s) return s;
  m.reset_stream(input_style, content);
  // A styled stream may go through the neutral style (step()): its second stream and buffers
  // made here, so that step() allocates nothing.
  if (m.options.via_neutral && input_style != m.model->neutral_style()) {
    m.pivot_impl().reset_stream(m.model->neutral_style(), content);  // sizes its states
    m.pivot_frame.resize(static_cast<size_t>(m.frame_dim));
    m.pivot_prev_in.resize(static_cast<size_t>(m.frame_dim));
    m.pivot_prev_frame.resize(static_cast<size_t>(m.frame_dim));
  }
  return Status::Ok();
}

void Stylizer::Impl::reset_stream(int input_style, int content) {
  stream_style = input_style;
  stream_content = content;
  generator->set_labels(input_style, content);
  generator->init_state(-1, content, states[0]);
  branch_running.assign(num_branches, 1);
  for (int b = 0; b < num_branches; ++b) generator->init_state(b, 0, states[1 + b]);
  stream_ready = true;
  pivot_streaming = false;
}

Status Stylizer::step(std::span<const float> frame, const StyleControl& control,
                      std::span<float> out) {
  Impl& m = *impl_;
  if (!m.stream_ready) return Error{"stylizer: step() before reset()"};
  if (frame.size() != static_cast<size_t>(m.frame_dim) ||
      out.size() != static_cast<size_t>(m.frame_dim)) {
    return Error{"stylizer: a frame has " + std::to_string(m.frame_dim) + " values, got " +
                 std::to_string(frame.size()) + " in and " + std::to_string(out.size()) + " out"};
  }
  if (Status s = m.check_control(control); !s) return s;
  const StyleTarget target{control.style_a, control.style_b, control.mix};
  if (!m.goes_via_neutral(target, m.stream_style)) {
    m.pivot_streaming = false;
    m.step_direct(frame, control, out);
    return Status::Ok();
  }
  // To the neutral style here, from it to the target in the pivot's stream, which starts
  // from its learned initial states whenever it was not running on the frame before.
  Impl& p = m.pivot_impl();
  const bool first = !m.pivot_streaming;
  if (first) p.reset_stream(m.model->neutral_style(), m.stream_content);
  m.pivot_streaming = true;
  m.pivot_frame.resize(static_cast<size_t>(m.frame_dim));
  m.step_direct(frame,
                StyleControl{m.model->neutral_style(), std::clamp(control.alpha, 0.0f, 1.0f)},
                m.pivot_frame);
  m.first_stage_velocities(frame.data(), first ? nullptr : m.pivot_prev_in.data(),
                           first ? nullptr : m.pivot_prev_frame.data(), m.pivot_frame.data());
  p.step_direct(m.pivot_frame, control, out);
  m.pivot_prev_in.assign(frame.begin(), frame.end());
  m.pivot_prev_frame.assign(m.pivot_frame.begin(), m.pivot_frame.end());
  return Status::Ok();
}

void Stylizer::Impl::step_direct(std::span<const float> frame, const StyleControl& control,
                                 std::span<float> out) {
  Impl& m = *this;
  control.fill_weights(m.stream_style, m.model->neutral_style(), m.weights);
  for (int k = 0; k < m.frame_dim; ++k) {
    m.x_norm[k] = (frame[k] - m.file.normalizer.mean[k]) / m.file.normalizer.std[k];
  }
  GeneratorBackend& g = *m.generator;
  const float residual = m.residual_weight(control.alpha);
  const int input_branch = m.model->branch_of_style(m.stream_style);
  g.encode(m.x_norm.data(), m.z.data());
  g.branch_step(-1, m.z.data(), m.states[0], m.z_prime.data());
  if (residual != 0.0f) std::copy(m.z_prime.begin(), m.z_prime.end(), m.z_prime_rec.begin());
  // Every branch advances, so a style change later in the stream finds its state current
  // (unless the options ask for active branches only; the input's own style's branch is
  // active while the residual needs it).
  for (int b = 0; b < m.num_branches; ++b) {
    const float w = m.weights[m.model->style_of_branch(b)];
    const bool for_residual = residual != 0.0f && b == input_branch;
    if (m.options.online_active_branches_only) {
      if (w == 0.0f && !for_residual) {
        if (m.branch_running[b]) g.init_state(b, 0, m.states[1 + b]);
        m.branch_running[b] = false;
        continue;
      }
      m.branch_running[b] = true;
    }
    g.branch_step(b, m.z.data(), m.states[1 + b], m.branch_out.data());
    for (int k = 0; k < m.latent; ++k) m.z_prime[k] += w * m.branch_out[k];
    if (for_residual) {
      for (int k = 0; k < m.latent; ++k) m.z_prime_rec[k] += m.branch_out[k];
    }
  }
  g.decode(m.z_prime.data(), m.weights.data(), m.rotations.data(), m.velocities.data());
  if (residual != 0.0f) {
    m.fill_reconstruction_weights(m.stream_style);
    g.decode(m.z_prime_rec.data(), m.weights_rec.data(), m.rotations_rec.data(),
             m.velocities_rec.data());
    m.apply_residual(m.rotations_rec.data(), m.velocities_rec.data(), frame.data(), residual,
                     m.rotations.data(), m.velocities.data());
  }
  m.assemble(m.rotations.data(), m.velocities.data(), frame.data(), out.data());
}

// ---------------------------------------------------------------------------- whole clip

Status Stylizer::prepare(const Clip& input, int input_style, int content, const JointMap* map,
                         ProgressPart progress) {
  return prepare(std::make_shared<const Clip>(input), input_style, content, map, progress);
}

Status Stylizer::prepare(std::shared_ptr<const Clip> shared_input, int input_style, int content,
                         const JointMap* map, ProgressPart progress) {
  Impl& m = *impl_;
  m.prepared = false;
  m.drop_pivot_frames();
  const Clip& input = *shared_input;
  const std::string where = input.source.path.empty() ? input.name : input.source.path;
  if (Status s = m.check_labels(input_style, content); !s) return s;
  if (input.num_frames() < 2) return Error{where + ": needs at least 2 frames"};
  if (std::string problem = input.validate(); !problem.empty())
    return Error{where + ": " + problem};
  // The clip's first frame decides where its rest pose says nothing of the body (bandai2).
  Result<HumanoidMatch> matched = match_humanoid(input.skeleton, m.file.skeleton, map, &input);
  if (!matched) return Error{where + ": " + matched.error()};
  m.input = std::move(shared_input);
  m.resampled = std::abs(input.fps - m.file.fps) > 1e-6;
  m.resampled_input = m.resampled ? resample(input, m.file.fps) : Clip{};
  // A foreign rig goes onto the model skeleton posed as its data stands (canonical_rest), its
  // knees and toes as the data's hinges; a clip on the model's own joints as it is.
  const bool foreign = !on_model_joints(input.skeleton, m.file.skeleton);
  Skeleton target = m.file.skeleton;
  if (foreign && m.options.canonical_rest &&
      static_cast<int>(m.canonical.size()) == target.num_joints()) {
    target.rest_rotations = m.canonical;
  }
  Result<Retargeter> rt =
      Retargeter::create(input.skeleton, target, matched->map, &m.source_at_fps());
  if (!rt) return Error{where + ": " + rt.error()};
  if (foreign && m.options.hinges) {
    rt->set_hinge_axes(hinge_axes(m.file.normalizer, m.file.skeleton.num_joints()));
  }
  m.retargeter = std::move(rt).value();
  Result<Clip> on_model = m.retargeter->to_model(m.source_at_fps());
  if (!on_model) return Error{where + ": " + on_model.error()};
  on_model->skeleton = m.file.skeleton;  // the local rotations are whole, whatever the rest
  m.model_clip = std::make_shared<const Clip>(std::move(on_model).value());
  Result<ClipFeatures> features = extract_features(*m.model_clip);
  if (!features) return Error{where + ": " + features.error()};
  m.features = std::move(features).value();
  m.frames = std::make_shared<std::vector<float>>(std::move(m.features.frames));
  m.features.frames.clear();
  // Half the part for the retarget and the features, half for the encoder and the branches.
  const ProgressPart features_part = progress.sub(progress.units / 2);
  const ProgressPart branches_part = progress.sub(progress.units - features_part.units);
  ProgressSteps features_steps(features_part, 1);
  if (!features_steps.finish()) return cancelled_error();

  m.input_style = input_style;
  m.content = content;
  m.stylized.clear();  // sized by stylize() and stylize_online(), which need it
  m.reconstruction.clear();
  m.branches_cached = m.options.cache_branches;
  m.uncached_next = -1;
  if (!m.branches_cached) {
    std::vector<float>().swap(m.neutral_out);
    std::vector<float>().swap(m.branches_out);
    ProgressSteps(branches_part, 1).finish();
    m.prepared = true;
    return Status::Ok();
  }
  // The style branches as stylizations weight them (ensure_branch).
  if (Status s = m.run_cached_branches(branches_part, false); !s) return s;
  m.prepared = true;
  return Status::Ok();
}

// The encoder, the neutral branch and every style branch over the prepared frames, once; their
// outputs kept for stylize().
Status Stylizer::Impl::run_cached_branches(ProgressPart branches_part, bool every_branch) {
  const int T = features.num_frames, F = frame_dim, L = latent;
  const std::vector<float>& raw = *frames;
  neutral_out.assign(static_cast<size_t>(T) * L, 0.0f);
  branches_out.assign(static_cast<size_t>(num_branches) * T * L, 0.0f);
  // Ready (zeros) until the encoder's output is kept below: a cancelled run leaves nothing
  // for ensure_branch() to read.
  branch_ready.assign(static_cast<size_t>(num_branches), 1);
  std::vector<float>().swap(encoded);
  GeneratorBackend& g = *generator;
  std::vector<float> z(static_cast<size_t>(T) * L);
  g.set_labels(input_style, content);
  // The encoder, the neutral branch and every style branch: T steps each.
  const int run_branches = every_branch ? num_branches : 0;
  ProgressSteps steps(branches_part, static_cast<int64_t>(2 + run_branches) * T);
  int64_t step = 0;
  // False once the job is cancelled (the stream's labels put back first).
  auto go_on = [&] {
    if (steps.step(step++)) return true;
    if (stream_ready) g.set_labels(stream_style, stream_content);
    return false;
  };
  // Normalized a frame at a time into the stream's buffer (no second copy of the clip).
  for (int f = 0; f < T; ++f) {
    std::copy_n(&raw[static_cast<size_t>(f) * F], F, x_norm.begin());
    file.normalizer.normalize(x_norm);
    g.encode(x_norm.data(), &z[static_cast<size_t>(f) * L]);
    if (!go_on()) return cancelled_error();
  }
  BranchState state;
  g.init_state(-1, content, state);
  for (int f = 0; f < T; ++f) {
    g.branch_step(-1, &z[f * L], state, &neutral_out[static_cast<size_t>(f) * L]);
    if (!go_on()) return cancelled_error();
  }
  for (int b = 0; b < run_branches; ++b) {
    g.init_state(b, 0, state);
    float* out = &branches_out[static_cast<size_t>(b) * T * L];
    for (int f = 0; f < T; ++f) {
      g.branch_step(b, &z[f * L], state, out + f * L);
      if (!go_on()) return cancelled_error();
    }
  }
  if (!every_branch) {
    encoded = std::move(z);
    branch_ready.assign(static_cast<size_t>(num_branches), 0);
  }
  // The encoder's labels belong to the stream, if one runs.
  if (stream_ready) g.set_labels(stream_style, stream_content);
  return Status::Ok();
}

void Stylizer::Impl::ensure_branch(int b) {
  if (b < 0 || b >= static_cast<int>(branch_ready.size()) || branch_ready[b]) return;
  const int T = features.num_frames, L = latent;
  BranchState state;
  generator->init_state(b, 0, state);
  float* out = &branches_out[static_cast<size_t>(b) * T * L];
  for (int f = 0; f < T; ++f) generator->branch_step(b, &encoded[f * L], state, out + f * L);
  branch_ready[b] = 1;
}

void Stylizer::Impl::run_uncached_branches(int first, size_t count, std::vector<float>& zp,
                                           std::vector<float>* zp_rec) {
  const int F = frame_dim, L = latent;
  const int S = static_cast<int>(file.styles.size());
  GeneratorBackend& g = *generator;
  g.set_labels(input_style, content);
  if (uncached_next < 0 || first < uncached_next) {
    uncached_states.resize(static_cast<size_t>(1 + num_branches));
    g.init_state(-1, content, uncached_states[0]);
    for (int b = 0; b < num_branches; ++b) g.init_state(b, 0, uncached_states[1 + b]);
    uncached_next = 0;
  }
  zp.resize(count * L);
  if (zp_rec) zp_rec->resize(count * L);
  const int input_branch = model->branch_of_style(input_style);
  const int end = first + static_cast<int>(count);
  for (int f = uncached_next; f < end; ++f) {
    std::copy_n(&(*frames)[static_cast<size_t>(f) * F], F, x_norm.begin());
    file.normalizer.normalize(x_norm);
    g.encode(x_norm.data(), z.data());
    // Frames before the piece only advance the states (z_prime is the stream's scratch).
    const bool in_piece = f >= first;
    float* out = in_piece ? &zp[static_cast<size_t>(f - first) * L] : z_prime.data();
    g.branch_step(-1, z.data(), uncached_states[0], out);
    float* rec = in_piece && zp_rec ? &(*zp_rec)[static_cast<size_t>(f - first) * L] : nullptr;
    if (rec) std::copy_n(out, L, rec);
    for (int b = 0; b < num_branches; ++b) {
      g.branch_step(b, z.data(), uncached_states[1 + b], branch_out.data());
      if (!in_piece) continue;
      if (rec && b == input_branch) {
        for (int k = 0; k < L; ++k) rec[k] += branch_out[k];
      }
      const float w = frame_weights[static_cast<size_t>(f - first) * S + model->style_of_branch(b)];
      if (w == 0.0f) continue;
      for (int k = 0; k < L; ++k) out[k] += w * branch_out[k];
    }
  }
  uncached_next = end;
  if (stream_ready) g.set_labels(stream_style, stream_content);
}

void Stylizer::Impl::decode_reconstruction() {
  const int T = features.num_frames, L = latent, J = file.layout.num_joints;
  const int b = model->branch_of_style(input_style);
  fill_reconstruction_weights(input_style);
  reconstruction.resize(static_cast<size_t>(T) * 7 * J);
  for (int f = 0; f < T; ++f) {
    const size_t at = static_cast<size_t>(f) * L;
    std::copy_n(&neutral_out[at], L, z_prime_rec.begin());
    if (b >= 0) {
      ensure_branch(b);
      const float* o = &branches_out[static_cast<size_t>(b) * T * L + at];
      for (int k = 0; k < L; ++k) z_prime_rec[k] += o[k];
    }
    float* rot = &reconstruction[static_cast<size_t>(f) * 7 * J];
    generator->decode(z_prime_rec.data(), weights_rec.data(), rot, rot + 4 * J);
  }
}

bool Stylizer::prepared() const { return impl_->prepared; }
int Stylizer::prepared_num_frames() const {
  return impl_->prepared ? impl_->features.num_frames : 0;
}
std::shared_ptr<const Clip> Stylizer::shared_prepared_input() const { return impl_->input; }
const Clip& Stylizer::prepared_model_clip() const { return *impl_->model_clip; }
std::shared_ptr<const Clip> Stylizer::shared_prepared_model_clip() const {
  return impl_->model_clip;
}
const Retargeter& Stylizer::prepared_retargeter() const { return *impl_->retargeter; }
const Clip& Stylizer::last_model_clip() const { return impl_->last_model_clip; }
std::span<const float> Stylizer::prepared_features() const {
  return impl_->frames ? std::span<const float>(*impl_->frames) : std::span<const float>();
}
std::shared_ptr<const std::vector<float>> Stylizer::shared_prepared_features() const {
  return impl_->frames;
}

void Stylizer::release_prepared() {
  release_prepared_frames();
  Impl& m = *impl_;
  m.input.reset();
  m.last_model_clip = Clip{};
  m.retargeter.reset();
}

void Stylizer::release_prepared_frames() { impl_->release_frames(); }

void Stylizer::Impl::release_frames() {
  Impl& m = *this;
  m.drop_pivot_frames();
  m.prepared = false;
  m.resampled_input = Clip{};
  m.model_clip.reset();
  m.features = ClipFeatures{};
  m.frames.reset();
  m.uncached_next = -1;
  std::vector<BranchState>().swap(m.uncached_states);
  for (std::vector<float>* v :
       {&m.neutral_out, &m.branches_out, &m.frame_weights, &m.residual_weights, &m.stylized,
        &m.stylized_z_prime, &m.stylized_z_prime_rec, &m.reconstruction, &m.encoded}) {
    std::vector<float>().swap(*v);
  }
  std::vector<char>().swap(m.branch_ready);
}

Status Stylizer::Impl::run_stylize_features(const StyleCurve& curve, std::span<float> out,
                                            int first) {
  if (!prepared) return Error{"stylizer: stylize() before prepare()"};
  if (!goes_via_neutral(curve.target, input_style)) return run_direct(curve, out, first);
  if (curve.keys.empty()) return Error{"stylizer: the alpha curve has no keys"};
  if (Status s = check_control(curve.at(0.0)); !s) return s;
  const int T = features.num_frames, F = frame_dim;
  const size_t count = out.size() / F;
  if (out.size() % F != 0 || first < 0 || first + count > static_cast<size_t>(T)) {
    return Error{"stylizer: output buffer of " + std::to_string(out.size()) +
                 " floats from frame " + std::to_string(first) + ", the clip has " +
                 std::to_string(T) + " frames of " + std::to_string(F)};
  }
  if (Status s = first_stage(curve, branches_cached ? T : first + static_cast<int>(count)); !s)
    return s;
  return pivot->run_direct(curve, out, first);
}

Status Stylizer::Impl::first_stage(const StyleCurve& curve, int need) {
  const int T = features.num_frames, F = frame_dim;
  // The first stage, the transfer to the neutral style at the curve's alpha, is the pivot's
  // prepared input: all of it at once with cached branches, else as far as this piece needs
  // (pieces in order continue it; the pivot's branches restart where a piece goes back).
  const auto same_keys = [](const std::vector<AlphaKey>& x, const std::vector<AlphaKey>& y) {
    return x.size() == y.size() &&
           std::equal(x.begin(), x.end(), y.begin(), [](const AlphaKey& a, const AlphaKey& b) {
             return a.time_seconds == b.time_seconds && a.alpha == b.alpha;
           });
  };
  Impl& p = pivot_impl();
  if (!p.prepared || !same_keys(pivot_keys, curve.keys)) {
    p.features = features;  // its metadata: the frames live in p.frames
    p.frames = std::make_shared<std::vector<float>>(static_cast<size_t>(T) * F, 0.0f);
    p.input_style = model->neutral_style();
    p.content = content;
    p.reconstruction.clear();
    p.branches_cached = branches_cached;
    p.uncached_next = -1;
    p.prepared = true;
    pivot_keys = curve.keys;
    pivot_filled = 0;
  }
  return fill_first_stage(curve, need);
}

Status Stylizer::Impl::fill_first_stage(const StyleCurve& curve, int need) {
  if (pivot_filled >= need) return Status::Ok();
  Impl& p = *pivot;
  const int F = frame_dim;
  StyleCurve to_neutral;
  to_neutral.target = StyleTarget{model->neutral_style()};
  // No further than neutral: an alpha outside [0, 1] extrapolates in the second stage only.
  to_neutral.keys = curve.keys;
  for (AlphaKey& k : to_neutral.keys) k.alpha = std::clamp(k.alpha, 0.0f, 1.0f);
  const size_t from = static_cast<size_t>(pivot_filled) * F;
  std::vector<float>& stage = *p.frames;
  const std::span<float> part(stage.data() + from, static_cast<size_t>(need) * F - from);
  if (Status s = run_direct(to_neutral, part, pivot_filled); !s) return s;
  for (int f = pivot_filled; f < need; ++f) {
    const size_t at = static_cast<size_t>(f) * F;
    first_stage_velocities(&(*frames)[at], f > 0 ? &(*frames)[at - F] : nullptr,
                           f > 0 ? &stage[at - F] : nullptr, &stage[at]);
  }
  pivot_filled = need;
  // The second stage's branches as its targets need them: a new alpha runs the encoder, the
  // neutral branch and the target's branch, not all seven (docs/PERFORMANCE.md).
  if (branches_cached) return p.run_cached_branches({}, false);
  return Status::Ok();
}

Status Stylizer::Impl::run_direct(const StyleCurve& curve, std::span<float> out, int first) {
  if (!prepared) return Error{"stylizer: stylize() before prepare()"};
  if (curve.keys.empty()) return Error{"stylizer: the alpha curve has no keys"};
  if (Status s = check_control(curve.at(0.0)); !s) return s;
  const int T = features.num_frames, F = frame_dim, L = latent;
  const int S = static_cast<int>(file.styles.size());
  const size_t count = out.size() / F;
  if (out.size() % F != 0 || first < 0 || first + count > static_cast<size_t>(T)) {
    return Error{"stylizer: output buffer of " + std::to_string(out.size()) +
                 " floats from frame " + std::to_string(first) + ", the clip has " +
                 std::to_string(T) + " frames of " + std::to_string(F)};
  }
  frame_weights.resize(count * S);
  residual_weights.resize(count);
  bool any_residual = false;
  for (size_t i = 0; i < count; ++i) {
    const StyleControl c = curve.at((first + static_cast<double>(i)) / features.fps);
    if (!std::isfinite(c.alpha)) return Error{"stylizer: the alpha curve is not finite"};
    c.fill_weights(input_style, model->neutral_style(), std::span(frame_weights).subspan(i * S, S));
    // The residual's weight; the reconstruction is decoded where it is not 0.
    residual_weights[i] = residual_weight(c.alpha);
    any_residual = any_residual || residual_weights[i] != 0.0f;
  }
  // z'_t = r_0(z)_t + sum_s w_s(t) r_s(z)_t over the cached branch outputs.
  std::vector<float>& zp = stylized_z_prime;
  std::vector<float>& zp_rec = stylized_z_prime_rec;
  if (!branches_cached) {
    run_uncached_branches(first, count, zp, any_residual ? &zp_rec : nullptr);
  } else {
    const size_t at = static_cast<size_t>(first) * L;
    zp.assign(neutral_out.begin() + at, neutral_out.begin() + at + count * L);
    for (int b = 0; b < num_branches; ++b) {
      const int s = model->style_of_branch(b);
      const float* o = &branches_out[static_cast<size_t>(b) * T * L + at];
      for (size_t i = 0; i < count; ++i) {
        const float w = frame_weights[i * S + s];
        if (w == 0.0f) continue;
        ensure_branch(b);
        for (int k = 0; k < L; ++k) zp[i * L + k] += w * o[i * L + k];
      }
    }
    if (any_residual && reconstruction.empty()) decode_reconstruction();
  }
  if (any_residual) fill_reconstruction_weights(input_style);
  const size_t R = 7 * static_cast<size_t>(file.layout.num_joints);
  for (size_t i = 0; i < count; ++i) {
    const float* input_raw = &(*frames)[(first + i) * F];
    generator->decode(&zp[i * L], &frame_weights[i * S], rotations.data(), velocities.data());
    if (residual_weights[i] != 0.0f) {
      const float* rec_rot = rotations_rec.data();
      const float* rec_vel = velocities_rec.data();
      if (branches_cached) {
        rec_rot = &reconstruction[(first + i) * R];
        rec_vel = rec_rot + 4 * file.layout.num_joints;
      } else {
        generator->decode(&zp_rec[i * L], weights_rec.data(), rotations_rec.data(),
                          velocities_rec.data());
      }
      apply_residual(rec_rot, rec_vel, input_raw, residual_weights[i], rotations.data(),
                     velocities.data());
    }
    assemble(rotations.data(), velocities.data(), input_raw, &out[i * F]);
  }
  return Status::Ok();
}

Status Stylizer::stylize_features(const StyleCurve& curve, std::span<float> out) {
  if (prepared() &&
      out.size() != static_cast<size_t>(prepared_num_frames()) * layout().frame_dim()) {
    return Error{"stylizer: output buffer of " + std::to_string(out.size()) + " floats, expected " +
                 std::to_string(static_cast<size_t>(prepared_num_frames()) * layout().frame_dim())};
  }
  return impl_->run_stylize_features(curve, out, 0);
}

Status Stylizer::stylize_features(const StyleCurve& curve, std::span<float> out, int first_frame) {
  return impl_->run_stylize_features(curve, out, first_frame);
}

Result<Clip> Stylizer::stylize(const StyleControl& control) {
  return stylize(StyleCurve::constant(control));
}

Result<Clip> Stylizer::stylize(const StyleCurve& curve) {
  Impl& m = *impl_;
  m.stylized.resize(static_cast<size_t>(m.features.num_frames) * m.frame_dim);
  if (Status s = m.run_stylize_features(curve, m.stylized, 0); !s) return Error{s.error()};
  return m.finish_clip(curve);
}

Result<Clip> Stylizer::stylize_online(const StyleCurve& curve) {
  Impl& m = *impl_;
  if (!m.prepared) return Error{"stylizer: stylize_online() before prepare()"};
  if (Status s = reset(m.input_style, m.content); !s) return Error{s.error()};
  const int F = m.frame_dim;
  m.stylized.resize(static_cast<size_t>(m.features.num_frames) * F);
  for (int f = 0; f < m.features.num_frames; ++f) {
    Status s = step(std::span<const float>(*m.frames).subspan(static_cast<size_t>(f) * F, F),
                    curve.at(f / m.features.fps),
                    std::span(m.stylized).subspan(static_cast<size_t>(f) * F, F));
    if (!s) return Error{s.error()};
  }
  return m.finish_clip(curve);
}

Status Stylizer::Impl::lock_contacts(const StyleCurve& curve, std::vector<float>& out) {
  if (!prepared) return Error{"stylizer: lock_contacts() before prepare()"};
  if (!goes_via_neutral(curve.target, input_style)) {
    out = frame_contacts(*frames, file.layout);
    return Status::Ok();
  }
  // The first stage's steps, found as an input's are (extract_features) on it with the input's
  // root path.
  if (Status s = first_stage(curve, features.num_frames); !s) return s;
  ClipFeatures stage = features;
  stage.frames = *pivot->frames;
  Result<ClipFeatures> again = extract_features(features_to_clip(stage, file.skeleton));
  if (!again) return Error{again.error()};
  out = frame_contacts(again->frames, file.layout);
  return Status::Ok();
}

bool Stylizer::goes_via_neutral(const StyleTarget& target) const {
  return impl_->prepared && impl_->goes_via_neutral(target, impl_->input_style);
}

Result<std::vector<float>> Stylizer::lock_contacts(const StyleCurve& curve) {
  std::vector<float> out;
  if (Status s = impl_->lock_contacts(curve, out); !s) return Error{s.error()};
  return out;
}

Result<Clip> Stylizer::Impl::finish_clip(const StyleCurve& curve) {
  Impl& m = *this;
  if (m.options.smooth_output) {
    RotationFilter filter(m.file.skeleton.num_joints(), m.features.fps, m.options.smoothing);
    for (int f = 0; f < m.features.num_frames; ++f) {
      filter.step(m.stylized.data() + static_cast<size_t>(f) * m.frame_dim +
                      m.features.layout.rotation_offset(),
                  m.file.skeleton.num_joints());
    }
  }
  ClipFeatures out = m.features;
  out.frames = m.stylized;
  Clip model_clip = features_to_clip(out, m.file.skeleton);
  model_clip.name = m.input->name;
  const int T = m.features.num_frames;
  std::vector<float> contacts;
  if (Status s = m.lock_contacts(curve, contacts); !s) return Error{s.error()};
  if (m.options.follow_stride && m.model_clip) {
    std::vector<float> alpha(static_cast<size_t>(T));
    for (int f = 0; f < T; ++f) alpha[f] = curve.at(f / m.features.fps).alpha;
    if (Status s = follow_stride(model_clip, *m.model_clip, m.model->left_leg(),
                                 m.model->right_leg(), contacts, alpha);
        !s) {
      return Error{s.error()};
    }
  }
  if (m.options.foot_lock && m.options.lock_own_stance) {
    Result<ClipFeatures> own = extract_features(model_clip);
    if (!own) return Error{own.error()};
    const std::vector<float> own_contacts = frame_contacts(own->frames, m.file.layout);
    contacts = limit_to_own_stance(contacts, own_contacts, {.fps = m.features.fps},
                                   contact_heights(*own, model_clip.skeleton));
  }
  if (m.options.foot_lock) {
    FootLockOptions lock;
    lock.min_knee_bend_deg = m.options.min_knee_bend_deg;
    if (Status s =
            apply_foot_lock(model_clip, m.model->left_leg(), m.model->right_leg(), contacts, lock);
        !s) {
      return Error{s.error()};
    }
  }
  Result<Clip> back = m.retargeter->to_source(model_clip, m.source_at_fps());
  if (!back) return Error{back.error()};
  m.last_model_clip = std::move(model_clip);
  return back;
}

}  // namespace styleerd
