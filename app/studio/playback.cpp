#include "app/studio/playback.h"

#include <algorithm>
#include <cmath>

namespace styleerd::studio {

void Playback::set_clip(int num_frames, double fps) {
  num_frames_ = std::max(num_frames, 0);
  fps_ = fps > 0.0 && std::isfinite(fps) ? fps : 30.0;
  time_seconds_ = std::clamp(time_seconds_, 0.0, duration_seconds());
}

double Playback::duration_seconds() const {
  return num_frames_ > 1 ? (num_frames_ - 1) / fps_ : 0.0;
}

int Playback::frame_index() const {
  if (num_frames_ <= 0) return 0;
  // A small epsilon keeps k / fps on frame k despite rounding.
  const int k = static_cast<int>(std::floor(time_seconds_ * fps_ + 1e-6));
  return std::clamp(k, 0, num_frames_ - 1);
}

void Playback::advance(double dt_seconds) {
  if (!playing_ || num_frames_ <= 1 || !(dt_seconds > 0.0)) return;
  time_seconds_ += dt_seconds * speed_;
  // The loop period includes the last frame's display time, so every frame shows equally.
  const double period = num_frames_ / fps_;
  if (loop_) {
    time_seconds_ = std::fmod(time_seconds_, period);
  } else if (time_seconds_ > duration_seconds()) {
    time_seconds_ = duration_seconds();
    playing_ = false;
  }
}

void Playback::play() {
  if (!loop_ && frame_index() >= num_frames_ - 1) time_seconds_ = 0.0;
  playing_ = true;
}
void Playback::pause() { playing_ = false; }
void Playback::toggle() { playing_ ? pause() : play(); }

void Playback::step(int frames) {
  playing_ = false;
  if (num_frames_ <= 0) return;
  int k = frame_index() + frames;
  if (loop_) {
    k %= num_frames_;
    if (k < 0) k += num_frames_;
  }
  seek_frame(k);
}

void Playback::seek_frame(int frame_index) {
  if (num_frames_ <= 0) {
    time_seconds_ = 0.0;
    return;
  }
  time_seconds_ = std::clamp(frame_index, 0, num_frames_ - 1) / fps_;
}

void Playback::seek_time(double time_seconds) {
  time_seconds_ =
      std::isfinite(time_seconds) ? std::clamp(time_seconds, 0.0, duration_seconds()) : 0.0;
}

void Playback::set_speed(float speed) {
  speed_ = std::isfinite(speed) ? std::clamp(speed, kMinSpeed, kMaxSpeed) : 1.0f;
}

}  // namespace styleerd::studio
