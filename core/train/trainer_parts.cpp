#include "core/train/trainer_parts.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "core/train/losses.h"

namespace styleerd::train_parts {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string format_duration(double seconds) {
  const int s = static_cast<int>(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%02d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

Tensors make_tensors(const Dataset& data) {
  Tensors t;
  t.J = data.layout.num_joints;
  t.F = data.layout.frame_dim();
  t.T = data.window_frames;
  t.nS = static_cast<int>(data.styles.size());
  t.nC = static_cast<int>(data.contents.size());
  t.neutral = data.neutral_index;
  const int64_t n = data.num_frames();
  t.raw =
      torch::from_blob(const_cast<float*>(data.frames.data()), {n, t.F}, torch::kFloat32).clone();
  t.mean = torch::from_blob(const_cast<float*>(data.normalizer.mean.data()), {t.F}).clone();
  t.std = torch::from_blob(const_cast<float*>(data.normalizer.std.data()), {t.F}).clone();
  t.norm = (t.raw - t.mean) / t.std;
  const int64_t w = static_cast<int64_t>(data.windows.size());
  t.window_start = torch::empty({w}, torch::kInt64);
  t.window_style = torch::empty({w}, torch::kInt64);
  t.window_content = torch::empty({w}, torch::kInt64);
  auto start = t.window_start.accessor<int64_t, 1>();
  auto style = t.window_style.accessor<int64_t, 1>();
  auto content = t.window_content.accessor<int64_t, 1>();
  for (int64_t i = 0; i < w; ++i) {
    const DatasetWindow& win = data.windows[i];
    start[i] = win.first_frame;
    style[i] = data.clips[win.clip].style;
    content[i] = data.clips[win.clip].content;
  }
  return t;
}

torch::Tensor transfer_targets(const Tensors& t, const torch::Tensor& style,
                               double styled_to_styled) {
  const torch::Tensor r = torch::randint(0, t.nS - 1, style.sizes(), torch::kInt64);
  const torch::Tensor other = r + (r >= t.neutral).to(torch::kInt64);
  const torch::Tensor neutral = torch::full_like(style, t.neutral);
  if (styled_to_styled <= 0.0 || t.nS < 3) return torch::where(style == t.neutral, other, neutral);
  // Among the nS - 2 styles that are neither neutral nor the input's own: skip the two in
  // order (for a neutral input `own` is the neutral style itself; its draw is not used).
  const torch::Tensor r2 = torch::randint(0, t.nS - 2, style.sizes(), torch::kInt64);
  const torch::Tensor lo = torch::minimum(style, neutral), hi = torch::maximum(style, neutral);
  torch::Tensor styled = r2 + (r2 >= lo).to(torch::kInt64);
  styled = styled + (styled >= hi).to(torch::kInt64);
  const torch::Tensor use =
      torch::rand(style.sizes(), torch::kFloat32) < static_cast<float>(styled_to_styled);
  return torch::where(style == t.neutral, other, torch::where(use, styled, neutral));
}

torch::Tensor epoch_window_order(const Tensors& t, bool balance_styles) {
  const int64_t windows = t.window_style.size(0);
  if (!balance_styles) return torch::randperm(windows, torch::kInt64);
  const torch::Tensor counts = torch::bincount(t.window_style, {}, t.nS).to(torch::kFloat64);
  const torch::Tensor weights = (1.0 / counts.clamp_min(1.0)).index_select(0, t.window_style);
  return torch::multinomial(weights, windows, /*replacement=*/true);
}

Batch make_batch(const Tensors& t, const torch::Tensor& window_indices) {
  Batch b;
  const int64_t batch = window_indices.size(0);
  const torch::Tensor starts = t.window_start.index_select(0, window_indices);
  const torch::Tensor rows =
      (starts.unsqueeze(1) + torch::arange(t.T, torch::kInt64).unsqueeze(0)).reshape({-1});
  b.x_raw = t.raw.index_select(0, rows).reshape({batch, t.T, t.F});
  b.x_norm = t.norm.index_select(0, rows).reshape({batch, t.T, t.F});
  b.style = t.window_style.index_select(0, window_indices);
  b.content = t.window_content.index_select(0, window_indices);
  b.style_onehot = torch::one_hot(b.style, t.nS).to(torch::kFloat32);
  b.content_onehot = torch::one_hot(b.content, t.nC).to(torch::kFloat32);
  return b;
}

// Slices of normalized frame vectors [..., F].
torch::Tensor rotations_part(const Tensors& t, const torch::Tensor& x) {
  return x.slice(-1, 0, 4 * t.J);
}
torch::Tensor positions_part(const Tensors& t, const torch::Tensor& x) {
  return x.slice(-1, 4 * t.J, 7 * t.J);
}
torch::Tensor velocities_part(const Tensors& t, const torch::Tensor& x) {
  return x.slice(-1, 7 * t.J, 10 * t.J);
}

// Normalizes generator output with the training statistics of the matching slice.
torch::Tensor normalize_slice(const Tensors& t, const torch::Tensor& values, int begin, int end) {
  return (values - t.mean.slice(0, begin, end)) / t.std.slice(0, begin, end);
}

torch::Tensor normalized_positions(const Tensors& t, const GeneratorOutput& out) {
  const int64_t batch = out.positions_m.size(0);
  return normalize_slice(t, out.positions_m.reshape({batch, t.T, 3 * t.J}), 4 * t.J, 7 * t.J);
}

RecLoss reconstruction_loss(const Tensors& t, const Batch& b, const GeneratorOutput& rec,
                            const torch::Tensor& rec_positions_norm) {
  RecLoss l;
  const int64_t batch = b.style.size(0);
  const torch::Tensor target_rot = rotations_part(t, b.x_raw).reshape({batch, t.T, t.J, 4});
  l.quat = quat_angle_loss(rec.rotations, target_rot);
  l.pos = (rec_positions_norm - positions_part(t, b.x_norm)).pow(2).mean();
  l.vel = (rec.velocities_norm - velocities_part(t, b.x_norm)).pow(2).mean();
  l.total = l.quat + 0.5 * l.pos + l.vel;
  return l;
}

// The transferred frames for the content classifier: rotations, positions, velocities, all
// normalized, [B, T, 10J].
torch::Tensor classifier_input(const Tensors& t, const GeneratorOutput& out,
                               const torch::Tensor& positions_norm) {
  const int64_t batch = out.rotations.size(0);
  const torch::Tensor rot =
      normalize_slice(t, out.rotations.reshape({batch, t.T, 4 * t.J}), 0, 4 * t.J);
  return torch::cat({rot, positions_norm, out.velocities_norm}, -1);
}

void set_requires_grad(torch::nn::Module& m, bool on) {
  for (torch::Tensor& p : m.parameters()) p.set_requires_grad(on);
}

namespace {

uint64_t mix64(uint64_t z) {  // splitmix64's finalizer
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

uint64_t stream_seed(uint64_t seed, uint64_t stage, uint64_t epoch, uint64_t batch) {
  return mix64(mix64(mix64(mix64(seed) ^ stage) ^ epoch) ^ batch);
}

Progress::Progress(bool enabled) : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0) {}

void Progress::update(const std::string& line, bool force) {
  if (!enabled_) return;
  const double since = seconds_since(last_);
  if (!force && since < (tty_ ? 0.5 : 30.0)) return;
  last_ = Clock::now();
  if (tty_) {
    std::fprintf(stderr, "\r%-130s", line.c_str());
    if (force) std::fprintf(stderr, "\n");
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

}  // namespace styleerd::train_parts
