#include "app/studio/alpha_curve.h"

#include <algorithm>
#include <cmath>

namespace styleerd::studio {

int add_key(std::vector<AlphaKey>& keys, double time_seconds, float alpha) {
  alpha = std::clamp(alpha, 0.0f, 1.0f);
  time_seconds = std::max(time_seconds, 0.0);
  for (size_t i = 0; i < keys.size(); ++i) {
    if (std::abs(keys[i].time_seconds - time_seconds) < kKeyMergeSeconds) {
      keys[i].alpha = alpha;
      return static_cast<int>(i);
    }
  }
  auto it = std::lower_bound(keys.begin(), keys.end(), time_seconds,
                             [](const AlphaKey& k, double t) { return k.time_seconds < t; });
  it = keys.insert(it, AlphaKey{time_seconds, alpha});
  return static_cast<int>(it - keys.begin());
}

int move_key(std::vector<AlphaKey>& keys, int index, double time_seconds, float alpha) {
  if (index < 0 || index >= static_cast<int>(keys.size())) return -1;
  keys.erase(keys.begin() + index);
  return add_key(keys, time_seconds, alpha);
}

bool remove_key(std::vector<AlphaKey>& keys, int index) {
  if (index < 0 || index >= static_cast<int>(keys.size())) return false;
  keys.erase(keys.begin() + index);
  return true;
}

int find_key(const std::vector<AlphaKey>& keys, double time_seconds, double max_distance_seconds) {
  int best = -1;
  double best_distance = max_distance_seconds;
  for (size_t i = 0; i < keys.size(); ++i) {
    const double d = std::abs(keys[i].time_seconds - time_seconds);
    if (d <= best_distance) {
      best = static_cast<int>(i);
      best_distance = d;
    }
  }
  return best;
}

float evaluate_keys(const std::vector<AlphaKey>& keys, double time_seconds, float fallback) {
  if (keys.empty()) return fallback;
  if (time_seconds <= keys.front().time_seconds) return keys.front().alpha;
  if (time_seconds >= keys.back().time_seconds) return keys.back().alpha;
  for (size_t i = 1; i < keys.size(); ++i) {
    if (time_seconds <= keys[i].time_seconds) {
      const AlphaKey& a = keys[i - 1];
      const AlphaKey& b = keys[i];
      const double span = b.time_seconds - a.time_seconds;
      const double u = span > 0.0 ? (time_seconds - a.time_seconds) / span : 1.0;
      return static_cast<float>(a.alpha + u * (b.alpha - a.alpha));
    }
  }
  return keys.back().alpha;
}

}  // namespace styleerd::studio
