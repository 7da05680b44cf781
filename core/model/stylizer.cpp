#include "core/model/stylizer.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/model/fast_generator.h"
#include "core/model/networks.h"
#include "core/model/torch_util.h"
#include "core/motion/foot_lock.h"
#include "core/motion/humanoid_match.h"
#include "core/motion/resample.h"

namespace styleerd {

// ------------------------------------------------------------------------- controls, curves

std::vector<float> StyleControl::weights(int num_styles, int neutral_style) const {
  std::vector<float> w(num_styles, 0.0f);
  const float b_share = style_b >= 0 ? mix : 0.0f;
  w[neutral_style] += 1.0f - alpha;
  w[style_a] += alpha * (1.0f - b_share);
  if (style_b >= 0) w[style_b] += alpha * b_share;
  return w;
}

float StyleCurve::alpha_at(double t) const {
  if (keys.empty()) return control.alpha;
  if (t <= keys.front().time_seconds) return keys.front().alpha;
  if (t >= keys.back().time_seconds) return keys.back().alpha;
  const auto next = std::upper_bound(
      keys.begin(), keys.end(), t, [](double v, const AlphaKey& k) { return v < k.time_seconds; });
  const AlphaKey& b = *next;
  const AlphaKey& a = *(next - 1);
  const double u = (t - a.time_seconds) / (b.time_seconds - a.time_seconds);
  return static_cast<float>(a.alpha + u * (b.alpha - a.alpha));
}

StyleControl StyleCurve::at(double t) const {
  StyleControl c = control;
  c.alpha = alpha_at(t);
  return c;
}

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

// ---------------------------------------------------------------------------------- Impl

namespace {

std::vector<float> to_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

// torch Linear [out, in] -> transposed layout.
DenseWeights dense_from(const torch::OrderedDict<std::string, torch::Tensor>& p,
                        const std::string& prefix) {
  const torch::Tensor w = p[prefix + ".weight"].detach().contiguous();
  DenseWeights d;
  d.out = static_cast<int>(w.size(0));
  d.in = static_cast<int>(w.size(1));
  d.w = to_vector(w.t().contiguous());
  d.b = to_vector(p[prefix + ".bias"]);
  return d;
}

BranchWeights branch_from(const torch::OrderedDict<std::string, torch::Tensor>& p,
                          const std::string& prefix, int num_layers) {
  BranchWeights b;
  for (int l = 0; l < num_layers; ++l) {
    const std::string k = std::to_string(l);
    const torch::Tensor wih = p[prefix + ".lstm.weight_ih_l" + k];
    const torch::Tensor whh = p[prefix + ".lstm.weight_hh_l" + k];
    LstmWeights layer;
    layer.hidden = static_cast<int>(whh.size(1));
    layer.in = static_cast<int>(wih.size(1));
    layer.w = to_vector(torch::cat({wih, whh}, 1).t().contiguous());
    layer.b = to_vector(p[prefix + ".lstm.bias_ih_l" + k] + p[prefix + ".lstm.bias_hh_l" + k]);
    b.layers.push_back(std::move(layer));
  }
  if (p.contains(prefix + ".h0")) {
    const torch::Tensor h0 = p[prefix + ".h0"];
    b.num_initial_states = static_cast<int>(h0.size(0));
    b.h0 = to_vector(h0);
    b.c0 = to_vector(p[prefix + ".c0"]);
  }
  return b;
}

FastWeights fast_weights_from(StyleErd& g) {
  torch::OrderedDict<std::string, torch::Tensor> p = g->named_parameters(true);
  for (const auto& item : g->named_buffers(true)) p.insert(item.key(), item.value());
  const GeneratorShape& s = g->shape();
  FastWeights w;
  w.frame_dim = s.frame_dim;
  w.num_styles = s.num_styles;
  w.num_contents = s.num_contents;
  w.num_joints = s.num_joints;
  w.latent = s.config.latent_dim;
  w.encoder1 = dense_from(p, "encoder.fc1");
  w.encoder2 = dense_from(p, "encoder.fc2");
  w.neutral = branch_from(p, "neutral_branch", s.config.neutral_layers);
  for (int b = 0; b < s.num_branches(); ++b) {
    w.styles.push_back(
        branch_from(p, "style_branches." + std::to_string(b), s.config.style_layers));
  }
  w.decoder1 = dense_from(p, "decoder.fc1");
  w.decoder2 = dense_from(p, "decoder.fc2");
  w.decoder3 = dense_from(p, "decoder.fc3");
  w.decoder4 = dense_from(p, "decoder.fc4");
  w.rotation_mean = to_vector(p["decoder.rotation_mean"]);
  w.rotation_std = to_vector(p["decoder.rotation_std"]);
  return w;
}

}  // namespace

struct Stylizer::Impl {
  ModelFile file;
  StyleErd generator{nullptr};
  FastGenerator fast;
  GeneratorShape shape;
  Backend backend = Backend::kFast;
  StylizeOptions options;
  int frame_dim = 0, latent = 0, num_branches = 0;
  int vel_offset = 0, contact_offset = 0;
  LegJoints left_leg, right_leg;

  // Online state.
  bool stream_ready = false;
  int stream_style = -1, stream_content = -1;
  std::vector<LstmState> torch_states;   // neutral first, then branches
  std::vector<BranchState> fast_states;  // same order
  std::vector<char> branch_running;      // per branch: stepped on the previous frame
  std::vector<float> x_norm, z, z_prime, branch_out, weights, rotations, velocities;

  // Whole-clip state.
  bool prepared = false;
  int input_style = -1, content = -1;
  Clip input, source_at_fps, model_clip, last_model_clip;
  std::optional<Retargeter> retargeter;
  ClipFeatures features;
  std::vector<float> neutral_out;       // T * latent
  std::vector<float> branches_out;      // branch * T * latent
  std::vector<float> frame_weights;     // T * num_styles, scratch
  std::vector<float> stylized;          // T * frame_dim, scratch
  std::vector<float> stylized_z_prime;  // T * latent, scratch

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

  torch::Tensor onehot(int index, int size) const {
    torch::Tensor t = torch::zeros({1, size});
    t[0][index] = 1.0f;
    return t;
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

  Status run_stylize_features(const StyleCurve& curve, std::span<float> out);
  // `stylized` frames -> clip on the model skeleton (trajectory of the input), foot lock,
  // back onto the source skeleton.
  Result<Clip> finish_clip();
};

Stylizer::Stylizer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Stylizer::~Stylizer() = default;

Result<std::unique_ptr<Stylizer>> Stylizer::load(const std::string& path) {
  Result<LoadedModel> loaded = load_model(path);
  if (!loaded) return Error{loaded.error()};
  auto impl = std::make_unique<Impl>();
  impl->file = std::move(loaded->file);
  impl->generator = loaded->generator;
  Status built = guard_torch(path, [&] {
    impl->shape = impl->generator->shape();
    impl->fast = FastGenerator(fast_weights_from(impl->generator));
  });
  if (!built) return Error{built.error()};
  Impl& m = *impl;
  if (m.file.skeleton.num_joints() > 64) return Error{path + ": more than 64 model joints"};
  m.frame_dim = m.file.layout.frame_dim();
  m.latent = m.shape.config.latent_dim;
  m.num_branches = m.shape.num_branches();
  m.vel_offset = m.file.layout.velocity_offset();
  m.contact_offset = m.file.layout.contact_offset();
  const FootJoints feet = find_foot_joints(m.file.skeleton);
  if (!feet.valid()) return Error{path + ": the model skeleton has no Foot/Toes joints"};
  auto leg = [&](int ankle, int toe) {
    LegJoints l;
    l.ankle = ankle;
    l.toe = toe;
    l.knee = m.file.skeleton.parents[ankle];
    l.hip = l.knee >= 0 ? m.file.skeleton.parents[l.knee] : -1;
    return l;
  };
  m.left_leg = leg(feet.left_heel, feet.left_toe);
  m.right_leg = leg(feet.right_heel, feet.right_toe);
  m.x_norm.assign(m.frame_dim, 0.0f);
  m.z.assign(m.latent, 0.0f);
  m.z_prime.assign(m.latent, 0.0f);
  m.branch_out.assign(m.latent, 0.0f);
  m.weights.assign(m.file.styles.size(), 0.0f);
  m.rotations.assign(4 * m.file.layout.num_joints, 0.0f);
  m.velocities.assign(3 * m.file.layout.num_joints, 0.0f);
  m.fast_states.resize(1 + m.num_branches);
  return std::unique_ptr<Stylizer>(new Stylizer(std::move(impl)));
}

const std::vector<std::string>& Stylizer::styles() const { return impl_->file.styles; }
const std::vector<std::string>& Stylizer::contents() const { return impl_->file.contents; }
int Stylizer::neutral_style() const { return impl_->file.neutral_index(); }
int Stylizer::find_style(std::string_view name) const {
  return impl_->file.style_index(std::string(name));
}
int Stylizer::find_content(std::string_view name) const {
  return impl_->file.content_index(std::string(name));
}
const Skeleton& Stylizer::model_skeleton() const { return impl_->file.skeleton; }
const FeatureLayout& Stylizer::layout() const { return impl_->file.layout; }
double Stylizer::fps() const { return impl_->file.fps; }
void Stylizer::set_backend(Backend backend) { impl_->backend = backend; }
Backend Stylizer::backend() const { return impl_->backend; }
void Stylizer::set_options(const StylizeOptions& options) { impl_->options = options; }
const StylizeOptions& Stylizer::options() const { return impl_->options; }

// ------------------------------------------------------------------------------- online

Status Stylizer::reset(int input_style, int content) {
  Impl& m = *impl_;
  if (Status s = m.check_labels(input_style, content); !s) return s;
  m.stream_style = input_style;
  m.stream_content = content;
  m.fast.set_labels(input_style, content);
  m.fast.init_state(-1, content, m.fast_states[0]);
  m.branch_running.assign(m.num_branches, 1);
  for (int b = 0; b < m.num_branches; ++b) m.fast.init_state(b, 0, m.fast_states[1 + b]);
  Status s = guard_torch("stylizer", [&] {
    torch::NoGradGuard no_grad;
    m.torch_states.clear();
    m.torch_states.push_back(
        m.generator->neutral_branch->initial_state(torch::tensor({int64_t{content}})));
    for (int b = 0; b < m.num_branches; ++b) {
      m.torch_states.push_back(
          m.generator->style_branch(b)->initial_state(torch::zeros({1}, torch::kInt64)));
    }
  });
  if (!s) return s;
  m.stream_ready = true;
  return Status::Ok();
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
  // Weights into the preallocated buffer (StyleControl::weights would allocate).
  std::fill(m.weights.begin(), m.weights.end(), 0.0f);
  {
    const float b_share = control.style_b >= 0 ? control.mix : 0.0f;
    m.weights[m.shape.neutral_style] += 1.0f - control.alpha;
    m.weights[control.style_a] += control.alpha * (1.0f - b_share);
    if (control.style_b >= 0) m.weights[control.style_b] += control.alpha * b_share;
  }
  for (int k = 0; k < m.frame_dim; ++k) {
    m.x_norm[k] = (frame[k] - m.file.normalizer.mean[k]) / m.file.normalizer.std[k];
  }
  if (m.backend == Backend::kFast) {
    m.fast.encode(m.x_norm.data(), m.z.data());
    m.fast.branch_step(-1, m.z.data(), m.fast_states[0], m.z_prime.data());
    // Every branch advances, so a style change later in the stream finds its state current
    // (unless the options ask for active branches only).
    for (int b = 0; b < m.num_branches; ++b) {
      const float w = m.weights[m.shape.style_of_branch(b)];
      if (m.options.online_active_branches_only) {
        const bool active = w != 0.0f;
        if (!active) {
          if (m.branch_running[b]) m.fast.init_state(b, 0, m.fast_states[1 + b]);
          m.branch_running[b] = false;
          continue;
        }
        m.branch_running[b] = true;
      }
      m.fast.branch_step(b, m.z.data(), m.fast_states[1 + b], m.branch_out.data());
      for (int k = 0; k < m.latent; ++k) m.z_prime[k] += w * m.branch_out[k];
    }
    m.fast.decode(m.z_prime.data(), m.weights.data(), m.rotations.data(), m.velocities.data());
  } else {
    Status s = guard_torch("stylizer", [&] {
      torch::NoGradGuard no_grad;
      const torch::Tensor x =
          torch::from_blob(m.x_norm.data(), {1, 1, m.frame_dim}, torch::kFloat32);
      const torch::Tensor z =
          m.generator->encoder(x, m.onehot(m.stream_style, m.shape.num_styles),
                               m.onehot(m.stream_content, m.shape.num_contents));
      BranchOutput n = m.generator->neutral_branch(z, m.torch_states[0]);
      m.torch_states[0] = n.state;
      torch::Tensor zp = n.output;
      for (int b = 0; b < m.num_branches; ++b) {
        if (m.options.online_active_branches_only &&
            m.weights[m.shape.style_of_branch(b)] == 0.0f) {
          if (m.branch_running[b]) {
            m.torch_states[1 + b] =
                m.generator->style_branch(b)->initial_state(torch::zeros({1}, torch::kInt64));
          }
          m.branch_running[b] = false;
          continue;
        }
        m.branch_running[b] = true;
        BranchOutput o = m.generator->style_branch(b)(z, m.torch_states[1 + b]);
        m.torch_states[1 + b] = o.state;
        zp = zp + m.weights[m.shape.style_of_branch(b)] * o.output;
      }
      const torch::Tensor w = torch::from_blob(
          m.weights.data(), {1, static_cast<int64_t>(m.weights.size())}, torch::kFloat32);
      DecoderOutput d = m.generator->decoder(zp, w);
      const torch::Tensor rot = d.rotations.contiguous();
      const torch::Tensor vel = d.velocities_norm.contiguous();
      std::copy_n(rot.data_ptr<float>(), m.rotations.size(), m.rotations.data());
      std::copy_n(vel.data_ptr<float>(), m.velocities.size(), m.velocities.data());
    });
    if (!s) return s;
  }
  m.assemble(m.rotations.data(), m.velocities.data(), frame.data(), out.data());
  return Status::Ok();
}

// ---------------------------------------------------------------------------- whole clip

Status Stylizer::prepare(const Clip& input, int input_style, int content, const JointMap* map) {
  Impl& m = *impl_;
  m.prepared = false;
  const std::string where = input.source.path.empty() ? input.name : input.source.path;
  if (Status s = m.check_labels(input_style, content); !s) return s;
  if (input.num_frames() < 2) return Error{where + ": needs at least 2 frames"};
  if (std::string problem = input.validate(); !problem.empty())
    return Error{where + ": " + problem};
  // The clip's first frame decides where its rest pose says nothing of the body (bandai2).
  Result<HumanoidMatch> matched = match_humanoid(input.skeleton, m.file.skeleton, map, &input);
  if (!matched) return Error{where + ": " + matched.error()};
  m.input = input;
  m.source_at_fps = std::abs(input.fps - m.file.fps) > 1e-6 ? resample(input, m.file.fps) : input;
  Result<Retargeter> rt =
      Retargeter::create(input.skeleton, m.file.skeleton, matched->map, &m.source_at_fps);
  if (!rt) return Error{where + ": " + rt.error()};
  m.retargeter = std::move(rt).value();
  Result<Clip> on_model = m.retargeter->to_model(m.source_at_fps);
  if (!on_model) return Error{where + ": " + on_model.error()};
  m.model_clip = std::move(on_model).value();
  Result<ClipFeatures> features = extract_features(m.model_clip);
  if (!features) return Error{where + ": " + features.error()};
  m.features = std::move(features).value();

  const int T = m.features.num_frames, F = m.frame_dim, L = m.latent;
  std::vector<float> x_norm(m.features.frames);
  for (int f = 0; f < T; ++f) {
    m.file.normalizer.normalize(std::span(x_norm).subspan(static_cast<size_t>(f) * F, F));
  }
  m.neutral_out.assign(static_cast<size_t>(T) * L, 0.0f);
  m.branches_out.assign(static_cast<size_t>(m.num_branches) * T * L, 0.0f);
  if (m.backend == Backend::kFast) {
    std::vector<float> z(static_cast<size_t>(T) * L);
    m.fast.set_labels(input_style, content);
    for (int f = 0; f < T; ++f) m.fast.encode(&x_norm[static_cast<size_t>(f) * F], &z[f * L]);
    BranchState state;
    m.fast.init_state(-1, content, state);
    for (int f = 0; f < T; ++f) {
      m.fast.branch_step(-1, &z[f * L], state, &m.neutral_out[static_cast<size_t>(f) * L]);
    }
    for (int b = 0; b < m.num_branches; ++b) {
      m.fast.init_state(b, 0, state);
      float* out = &m.branches_out[static_cast<size_t>(b) * T * L];
      for (int f = 0; f < T; ++f) m.fast.branch_step(b, &z[f * L], state, out + f * L);
    }
  } else {
    Status s = guard_torch(where, [&] {
      torch::NoGradGuard no_grad;
      const torch::Tensor x = torch::from_blob(x_norm.data(), {1, T, F}, torch::kFloat32);
      const torch::Tensor z = m.generator->encoder(x, m.onehot(input_style, m.shape.num_styles),
                                                   m.onehot(content, m.shape.num_contents));
      const torch::Tensor n =
          m.generator
              ->neutral_branch(
                  z, m.generator->neutral_branch->initial_state(torch::tensor({int64_t{content}})))
              .output.contiguous();
      std::copy_n(n.data_ptr<float>(), m.neutral_out.size(), m.neutral_out.data());
      for (int b = 0; b < m.num_branches; ++b) {
        RecurrentBranch branch = m.generator->style_branch(b);
        const torch::Tensor o =
            branch(z, branch->initial_state(torch::zeros({1}, torch::kInt64))).output.contiguous();
        std::copy_n(o.data_ptr<float>(), static_cast<size_t>(T) * L,
                    &m.branches_out[static_cast<size_t>(b) * T * L]);
      }
    });
    if (!s) return s;
  }
  // The fast encoder's label bias belongs to the stream, if one runs.
  if (m.stream_ready) m.fast.set_labels(m.stream_style, m.stream_content);
  m.input_style = input_style;
  m.content = content;
  m.frame_weights.assign(static_cast<size_t>(T) * m.file.styles.size(), 0.0f);
  m.stylized.assign(static_cast<size_t>(T) * F, 0.0f);
  m.prepared = true;
  return Status::Ok();
}

bool Stylizer::prepared() const { return impl_->prepared; }
int Stylizer::prepared_num_frames() const {
  return impl_->prepared ? impl_->features.num_frames : 0;
}
const Clip& Stylizer::prepared_input() const { return impl_->input; }
const Clip& Stylizer::prepared_model_clip() const { return impl_->model_clip; }
const Retargeter& Stylizer::prepared_retargeter() const { return *impl_->retargeter; }
const Clip& Stylizer::last_model_clip() const { return impl_->last_model_clip; }
std::span<const float> Stylizer::prepared_features() const { return impl_->features.frames; }

Status Stylizer::Impl::run_stylize_features(const StyleCurve& curve, std::span<float> out) {
  if (!prepared) return Error{"stylizer: stylize() before prepare()"};
  if (Status s = check_control(curve.control); !s) return s;
  const int T = features.num_frames, F = frame_dim, L = latent;
  const int S = static_cast<int>(file.styles.size());
  if (out.size() != static_cast<size_t>(T) * F) {
    return Error{"stylizer: output buffer of " + std::to_string(out.size()) + " floats, expected " +
                 std::to_string(static_cast<size_t>(T) * F)};
  }
  for (int f = 0; f < T; ++f) {
    const StyleControl c = curve.at(f / features.fps);
    if (!std::isfinite(c.alpha)) return Error{"stylizer: the alpha curve is not finite"};
    float* w = &frame_weights[static_cast<size_t>(f) * S];
    std::fill(w, w + S, 0.0f);
    const float b_share = c.style_b >= 0 ? c.mix : 0.0f;
    w[shape.neutral_style] += 1.0f - c.alpha;
    w[c.style_a] += c.alpha * (1.0f - b_share);
    if (c.style_b >= 0) w[c.style_b] += c.alpha * b_share;
  }
  // z'_t = r_0(z)_t + sum_s w_s(t) r_s(z)_t over the cached branch outputs.
  std::vector<float>& zp = stylized_z_prime;
  zp.assign(neutral_out.begin(), neutral_out.end());
  for (int b = 0; b < num_branches; ++b) {
    const int s = shape.style_of_branch(b);
    const float* o = &branches_out[static_cast<size_t>(b) * T * L];
    for (int f = 0; f < T; ++f) {
      const float w = frame_weights[static_cast<size_t>(f) * S + s];
      if (w == 0.0f) continue;
      for (int k = 0; k < L; ++k) zp[f * L + k] += w * o[f * L + k];
    }
  }
  const int J = file.layout.num_joints;
  if (backend == Backend::kFast) {
    for (int f = 0; f < T; ++f) {
      fast.decode(&zp[static_cast<size_t>(f) * L], &frame_weights[static_cast<size_t>(f) * S],
                  rotations.data(), velocities.data());
      assemble(rotations.data(), velocities.data(), &features.frames[static_cast<size_t>(f) * F],
               &out[static_cast<size_t>(f) * F]);
    }
    return Status::Ok();
  }
  return guard_torch("stylizer", [&] {
    torch::NoGradGuard no_grad;
    // One sample per frame, so every frame has its own weights.
    const torch::Tensor z = torch::from_blob(zp.data(), {T, 1, L}, torch::kFloat32);
    const torch::Tensor w = torch::from_blob(frame_weights.data(), {T, S}, torch::kFloat32);
    DecoderOutput d = generator->decoder(z, w);
    const torch::Tensor rot = d.rotations.contiguous();
    const torch::Tensor vel = d.velocities_norm.contiguous();
    for (int f = 0; f < T; ++f) {
      assemble(rot.data_ptr<float>() + static_cast<size_t>(f) * 4 * J,
               vel.data_ptr<float>() + static_cast<size_t>(f) * 3 * J,
               &features.frames[static_cast<size_t>(f) * F], &out[static_cast<size_t>(f) * F]);
    }
  });
}

Status Stylizer::stylize_features(const StyleCurve& curve, std::span<float> out) {
  return impl_->run_stylize_features(curve, out);
}

Result<Clip> Stylizer::stylize(const StyleControl& control) {
  StyleCurve curve;
  curve.control = control;
  curve.keys = {{0.0, control.alpha}};
  return stylize(curve);
}

Result<Clip> Stylizer::stylize(const StyleCurve& curve) {
  Impl& m = *impl_;
  if (Status s = m.run_stylize_features(curve, m.stylized); !s) return Error{s.error()};
  return m.finish_clip();
}

Result<Clip> Stylizer::stylize_online(const StyleCurve& curve) {
  Impl& m = *impl_;
  if (!m.prepared) return Error{"stylizer: stylize_online() before prepare()"};
  if (Status s = reset(m.input_style, m.content); !s) return Error{s.error()};
  const int F = m.frame_dim;
  for (int f = 0; f < m.features.num_frames; ++f) {
    Status s = step(m.features.frame(f), curve.at(f / m.features.fps),
                    std::span(m.stylized).subspan(static_cast<size_t>(f) * F, F));
    if (!s) return Error{s.error()};
  }
  return m.finish_clip();
}

Result<Clip> Stylizer::Impl::finish_clip() {
  Impl& m = *this;
  ClipFeatures out = m.features;
  out.frames = m.stylized;
  Clip model_clip = features_to_clip(out, m.file.skeleton);
  model_clip.name = m.input.name;
  if (m.options.foot_lock) {
    const int T = m.features.num_frames;
    std::vector<float> contacts(static_cast<size_t>(T) * FeatureLayout::kNumContacts);
    for (int f = 0; f < T; ++f) {
      std::copy_n(&m.features.frames[static_cast<size_t>(f) * m.frame_dim + m.contact_offset],
                  FeatureLayout::kNumContacts, &contacts[static_cast<size_t>(f) * 4]);
    }
    if (Status s = apply_foot_lock(model_clip, m.left_leg, m.right_leg, contacts); !s) {
      return Error{s.error()};
    }
  }
  Result<Clip> back = m.retargeter->to_source(model_clip, m.source_at_fps);
  if (!back) return Error{back.error()};
  m.last_model_clip = std::move(model_clip);
  return back;
}

}  // namespace styleerd
