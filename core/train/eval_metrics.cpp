#include "core/train/eval_metrics.h"

#include <torch/torch.h>

#include <algorithm>
#include <limits>

#include "core/model/torch_util.h"
#include "core/motion/forward_kinematics.h"

namespace styleerd {
namespace {

// Square root of a symmetric positive semi-definite matrix by its eigen decomposition;
// eigenvalues below zero (rounding) are clamped.
torch::Tensor sqrt_psd(const torch::Tensor& m) {
  auto [values, vectors] = torch::linalg_eigh(m);
  return vectors.matmul(torch::diag(values.clamp_min(0.0).sqrt())).matmul(vectors.t());
}

}  // namespace

Result<double> frechet_distance(const FeatureRows& a, const FeatureRows& b) {
  if (a.dim <= 0 || a.dim != b.dim) {
    return Error{"frechet distance: feature sizes differ (" + std::to_string(a.dim) + " vs " +
                 std::to_string(b.dim) + ")"};
  }
  if (a.num_rows() < 2 || b.num_rows() < 2) {
    return Error{"frechet distance: needs at least 2 feature rows per set, got " +
                 std::to_string(a.num_rows()) + " and " + std::to_string(b.num_rows())};
  }
  double distance = 0.0;
  Status status = guard_torch("frechet distance", [&] {
    auto to_tensor = [](const FeatureRows& s) {
      return torch::from_blob(const_cast<float*>(s.rows.data()), {s.num_rows(), s.dim},
                              torch::kFloat)
          .to(torch::kDouble);
    };
    auto xa = to_tensor(a);
    auto xb = to_tensor(b);
    auto mu_a = xa.mean(0);
    auto mu_b = xb.mean(0);
    auto cov = [](const torch::Tensor& x, const torch::Tensor& mu) {
      auto centred = x - mu;
      return centred.t().matmul(centred) / static_cast<double>(x.size(0) - 1);
    };
    auto cov_a = cov(xa, mu_a);
    auto cov_b = cov(xb, mu_b);
    // tr((S_a S_b)^1/2) = tr((S_a^1/2 S_b S_a^1/2)^1/2), the symmetric form, so eigh applies.
    auto root_a = sqrt_psd(cov_a);
    auto middle = root_a.matmul(cov_b).matmul(root_a);
    middle = 0.5 * (middle + middle.t());
    auto tr_sqrt = torch::linalg_eigvalsh(middle).clamp_min(0.0).sqrt().sum();
    distance =
        ((mu_a - mu_b).pow(2).sum() + cov_a.trace() + cov_b.trace() - 2.0 * tr_sqrt).item<double>();
  });
  if (!status) return Error{status.error()};
  return std::max(0.0, distance);
}

Result<FootSlide> foot_slide(const Clip& model_clip, float contact_height_m) {
  const std::string where = model_clip.name.empty() ? std::string("clip") : model_clip.name;
  const FootJoints feet = find_foot_joints(model_clip.skeleton);
  if (!feet.valid()) return Error{where + ": foot slide needs the model skeleton's feet"};
  const int n = model_clip.num_joints();
  const int frames = model_clip.num_frames();
  FootSlide out;
  if (frames < 2) return out;
  const std::vector<glm::vec3> world = world_positions_all_frames(model_clip);
  double total_m_per_frame = 0.0;
  for (int j : {feet.left_heel, feet.left_toe, feet.right_heel, feet.right_toe}) {
    float lowest = std::numeric_limits<float>::max();
    for (int f = 0; f < frames; ++f) lowest = std::min(lowest, world[size_t(f) * n + j].y);
    auto in_contact = [&](int f) { return world[size_t(f) * n + j].y < lowest + contact_height_m; };
    for (int f = 1; f < frames; ++f) {
      if (!in_contact(f) || !in_contact(f - 1)) continue;
      const glm::vec3 d = world[size_t(f) * n + j] - world[size_t(f - 1) * n + j];
      total_m_per_frame += std::sqrt(double(d.x) * d.x + double(d.z) * d.z);
      ++out.contact_steps;
    }
  }
  if (out.contact_steps > 0) {
    out.slide_cm_s = 100.0 * total_m_per_frame * model_clip.fps / out.contact_steps;
  }
  return out;
}

Smoothness smoothness(const Clip& clip, const SpikeRule& rule) {
  Smoothness out;
  const int n = clip.num_joints();
  const int frames = clip.num_frames();
  out.frames = frames;
  if (frames < 3 || n <= 0) return out;
  const std::vector<glm::vec3> world = world_positions_all_frames(clip);
  const double fps = clip.fps;
  auto at = [&](int f, int j) { return world[size_t(f) * n + j]; };
  // speed[f]: the step into frame f (f >= 1), m/s.
  std::vector<double> speed(size_t(frames), 0.0);
  std::vector<char> spiking(size_t(frames), 0);
  for (int j = 0; j < n; ++j) {
    for (int f = 1; f < frames; ++f) speed[size_t(f)] = glm::length(at(f, j) - at(f - 1, j)) * fps;
    for (int f = 1; f + 1 < frames; ++f) {
      const glm::vec3 a = at(f + 1, j) - 2.0f * at(f, j) + at(f - 1, j);
      const double accel = glm::length(a) * fps * fps;
      if (accel > out.peak_accel_m_s2) {
        out.peak_accel_m_s2 = accel;
        out.peak_joint = j;
        out.peak_frame = f;
      }
    }
    // Neighbours outside the clip do not exist: a spike needs both of its neighbours.
    for (int f = 2; f + 1 < frames; ++f) {
      const double s = speed[size_t(f)];
      if (s < rule.min_speed_m_s) continue;
      const double before = speed[size_t(f - 1)];
      if (s > rule.ratio * before && s > rule.ratio * speed[size_t(f + 1)]) {
        spiking[size_t(f)] = 1;
        continue;
      }
      if (f + 2 < frames) {
        const double back = speed[size_t(f + 1)];
        const double after = speed[size_t(f + 2)];
        const double slow = std::max(before, after);
        if (back >= rule.min_speed_m_s && s > rule.ratio * slow && back > rule.ratio * slow) {
          spiking[size_t(f)] = 1;
        }
      }
    }
  }
  for (char c : spiking) out.spike_frames += c;
  return out;
}

}  // namespace styleerd
