#include "app/studio/playback.h"

#include <catch2/catch.hpp>

using styleerd::studio::Playback;

TEST_CASE("Playback rejects bad rates, speeds and seeks", "[playback]") {
  Playback p;
  p.set_clip(10, 0.0);
  CHECK(p.fps() == 30.0);
  p.set_clip(-5, 30.0);
  CHECK(p.num_frames() == 0);
  CHECK(p.frame_index() == 0);
  p.step(3);  // empty clip: nothing to step to
  CHECK(p.frame_index() == 0);
  p.set_clip(10, 30.0);
  p.set_speed(100.0f);
  CHECK(p.speed() == Playback::kMaxSpeed);
  p.set_speed(0.0f);
  CHECK(p.speed() == Playback::kMinSpeed);
  p.set_speed(std::numeric_limits<float>::quiet_NaN());
  CHECK(p.speed() == 1.0f);
  p.seek_frame(99);
  CHECK(p.frame_index() == 9);
  p.seek_frame(-4);
  CHECK(p.frame_index() == 0);
  p.seek_time(std::numeric_limits<double>::infinity());
  CHECK(p.time_seconds() == 0.0);
  p.advance(-1.0);  // paused and negative: no change
  CHECK(p.frame_index() == 0);
}

TEST_CASE("Playback runs at the clip's rate whatever the render rate", "[playback]") {
  Playback p;
  p.set_clip(91, 30.0);  // 3 s
  p.set_loop(false);
  p.play();
  // 1 s in 7 ms steps and in one 1 s step reach the same frame.
  for (int i = 0; i < 1000 / 7; ++i) p.advance(0.007);
  p.advance(1.0 - (1000 / 7) * 0.007);
  CHECK(p.frame_index() == 30);
  Playback q;
  q.set_clip(91, 30.0);
  q.play();
  q.advance(1.0);
  CHECK(q.frame_index() == 30);
  // Speed scales time.
  q.seek_frame(0);
  q.set_speed(0.5f);
  q.advance(1.0);
  CHECK(q.time_seconds() == Approx(0.5).margin(1e-9));
  CHECK(q.frame_index() == 15);
}

TEST_CASE("Playback stops at the end or loops", "[playback]") {
  Playback p;
  p.set_clip(31, 30.0);
  p.set_loop(false);
  p.play();
  p.advance(5.0);
  CHECK_FALSE(p.playing());
  CHECK(p.frame_index() == 30);
  p.play();  // from the end, play starts over
  CHECK(p.frame_index() == 0);
  p.set_loop(true);
  p.advance(31.0 / 30.0 + 0.5 / 30.0);  // one period plus half a frame
  CHECK(p.frame_index() == 0);
  CHECK(p.playing());
  p.step(-1);
  CHECK(p.frame_index() == 30);
  CHECK_FALSE(p.playing());
  p.step(2);
  CHECK(p.frame_index() == 1);
}
