// Playback: the editor's clock over a clip. Time advances at the clip's rate times `speed`,
// whatever the render rate; the displayed frame is the one at or before the current time.
#pragma once

namespace styleerd::studio {

class Playback {
 public:
  static constexpr float kMinSpeed = 0.1f;
  static constexpr float kMaxSpeed = 4.0f;

  // A clip of num_frames (>= 0) at fps (> 0; other values become 30). Keeps play state,
  // clamps the time into the new clip.
  void set_clip(int num_frames, double fps);

  // Moves time forward by dt_seconds * speed when playing. At the end it wraps when looping,
  // else it stops on the last frame.
  void advance(double dt_seconds);

  void play();
  void pause();
  void toggle();
  // Moves by whole frames (negative: back) and pauses; wraps when looping.
  void step(int frames);
  void seek_frame(int frame_index);
  void seek_time(double time_seconds);

  bool playing() const { return playing_; }
  bool loop() const { return loop_; }
  void set_loop(bool loop) { loop_ = loop; }
  float speed() const { return speed_; }
  void set_speed(float speed);  // clamped to [kMinSpeed, kMaxSpeed]

  int num_frames() const { return num_frames_; }
  double fps() const { return fps_; }
  double time_seconds() const { return time_seconds_; }
  double duration_seconds() const;  // time of the last frame
  int frame_index() const;          // in [0, num_frames - 1], 0 for an empty clip

 private:
  int num_frames_ = 0;
  double fps_ = 30.0;
  double time_seconds_ = 0.0;
  float speed_ = 1.0f;
  bool playing_ = false;
  bool loop_ = true;
};

}  // namespace styleerd::studio
