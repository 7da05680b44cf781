#include "core/motion/foot_lock.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/motion/forward_kinematics.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/core/motion/humanoid_rigs.h"

using namespace styleerd;
using namespace styleerd::test;

namespace {

struct Legs {
  LegJoints left, right;
};

Legs legs_of(const Skeleton& s) {
  Legs legs;
  legs.left = {s.find("UpperLeg_L"), s.find("LowerLeg_L"), s.find("Foot_L"), s.find("Toes_L")};
  legs.right = {s.find("UpperLeg_R"), s.find("LowerLeg_R"), s.find("Foot_R"), s.find("Toes_R")};
  return legs;
}

// The model-like skeleton stood up (its bones lie along X at rest), knees bent 30 degrees,
// gliding forward 0.3 m over 30 frames (1 cm a frame) with the legs still: both feet slide.
Clip sliding_clip(int frames = 30) {
  Clip clip;
  clip.name = "sliding";
  clip.skeleton = model_like_skeleton();
  clip.fps = 30.0;
  clip.resize(frames);
  const Legs legs = legs_of(clip.skeleton);
  const glm::quat stand = glm::angleAxis(1.5707964f, glm::vec3(0, 0, 1));  // +X -> +Y
  for (int f = 0; f < clip.num_frames(); ++f) {
    std::span<glm::quat> local = clip.rotations(f);
    local[0] = stand;
    for (const LegJoints& leg : {legs.left, legs.right}) {
      local[leg.hip] = glm::angleAxis(0.25f, glm::vec3(0, 0, 1));
      local[leg.knee] = glm::angleAxis(-0.5f, glm::vec3(0, 0, 1));
    }
    clip.root_translations[f] = glm::vec3(0, 0.85f, 0) + glm::vec3(0.01f * f, 0, 0);
  }
  return clip;
}

// The left (side 0) or right leg of a rig convention: the first joint of each part, so the
// segments of a segmented rig lie between them; no toe where the rig has none.
LegJoints rig_leg(const Rig& rig, int side) {
  auto first = [&](Part part) {
    for (int j = 0; j < rig.skeleton.num_joints(); ++j) {
      if (rig.part[j] == part && rig.side[j] == side) return j;
    }
    return -1;
  };
  return {first(Part::kThigh), first(Part::kCalf), first(Part::kFoot), first(Part::kToe)};
}

glm::vec3 joint_at(const Clip& clip, int frame, int joint) {
  std::vector<glm::vec3> p(clip.num_joints());
  std::vector<glm::quat> r(clip.num_joints());
  forward_kinematics(clip, frame, p, r);
  return p[joint];
}

}  // namespace

TEST_CASE("apply_foot_lock rejects bad leg joints and contact sizes, leaving the clip alone") {
  Clip clip = sliding_clip();
  const Clip before = clip;
  const Legs legs = legs_of(clip.skeleton);
  std::vector<float> contacts(static_cast<size_t>(clip.num_frames()) * 4, 1.0f);

  LegJoints broken = legs.left;
  broken.knee = clip.skeleton.find("LowerLeg_R");
  Status s = apply_foot_lock(clip, broken, legs.right, contacts);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("chain"));

  LegJoints out_of_range = legs.left;
  out_of_range.toe = 99;
  CHECK_FALSE(apply_foot_lock(clip, out_of_range, legs.right, contacts).ok());

  contacts.pop_back();
  s = apply_foot_lock(clip, legs.left, legs.right, contacts);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("contact"));
  CHECK(clip.local_rotations == before.local_rotations);
}

TEST_CASE("A sliding planted foot is held in place, and a free foot is unchanged") {
  Clip clip = sliding_clip();
  const Clip before = clip;
  const Legs legs = legs_of(clip.skeleton);
  const int frames = clip.num_frames();
  // Left heel planted on frames 8..19, nothing else.
  std::vector<float> contacts(static_cast<size_t>(frames) * 4, 0.0f);
  for (int f = 8; f < 20; ++f) contacts[static_cast<size_t>(f) * 4 + 0] = 1.0f;

  const float slide_before = mean_contact_slide_m_s(before, legs.left, legs.right, contacts);
  CHECK(slide_before == Approx(0.3f).epsilon(0.01));  // 1 cm per frame at 30 fps

  FootLockOptions options;
  options.blend_seconds = 0.1f;      // 3 frames
  options.min_knee_bend_deg = 0.0f;  // the body outruns a foot the leg reaches only straight
  REQUIRE(apply_foot_lock(clip, legs.left, legs.right, contacts, options).ok());
  REQUIRE(clip.validate().empty());

  const glm::vec3 held = joint_at(before, 8, legs.left.ankle);
  for (int f = 8; f < 20; ++f) {
    INFO("frame " << f);
    CHECK(glm::length(joint_at(clip, f, legs.left.ankle) - held) < 1e-4f);
  }
  CHECK(mean_contact_slide_m_s(clip, legs.left, legs.right, contacts) < 0.005f);

  // The foot keeps its world orientation.
  std::vector<glm::vec3> p(clip.num_joints());
  std::vector<glm::quat> r0(clip.num_joints()), r1(clip.num_joints());
  forward_kinematics(before, 12, p, r0);
  forward_kinematics(clip, 12, p, r1);
  CHECK(std::abs(glm::dot(r0[legs.left.ankle], r1[legs.left.ankle])) > 1.0f - 1e-5f);

  // Blended out: far from the run nothing changes, in the ramp the foot is in between.
  for (int f : {0, 1, 2, 3, 24, 29}) {
    INFO("frame " << f);
    CHECK(glm::length(joint_at(clip, f, legs.left.ankle) - joint_at(before, f, legs.left.ankle)) <
          1e-6f);
  }
  const float ramp_shift =
      glm::length(joint_at(clip, 21, legs.left.ankle) - joint_at(before, 21, legs.left.ankle));
  const float full_shift = glm::length(joint_at(before, 21, legs.left.ankle) - held);
  CHECK(ramp_shift > 0.05f * full_shift);
  CHECK(ramp_shift < 0.95f * full_shift);

  // The right foot had no contact: its leg is untouched on every frame.
  for (int f = 0; f < frames; ++f) {
    for (int j : {legs.right.hip, legs.right.knee, legs.right.ankle, legs.right.toe}) {
      CHECK(clip.rotations(f)[j] == before.rotations(f)[j]);
    }
  }
}

TEST_CASE("A planted toe is held while the heel lifts") {
  Clip clip = sliding_clip();
  const Clip before = clip;
  const Legs legs = legs_of(clip.skeleton);
  std::vector<float> contacts(static_cast<size_t>(clip.num_frames()) * 4, 0.0f);
  for (int f = 10; f < 16; ++f) contacts[static_cast<size_t>(f) * 4 + 3] = 1.0f;  // right toe
  FootLockOptions options;
  options.min_knee_bend_deg = 0.0f;  // the fixture's knees are bent 29 degrees
  REQUIRE(apply_foot_lock(clip, legs.left, legs.right, contacts, options).ok());
  const glm::vec3 held = joint_at(before, 10, legs.right.toe);
  for (int f = 10; f < 16; ++f) {
    INFO("frame " << f);
    CHECK(glm::length(joint_at(clip, f, legs.right.toe) - held) < 1e-4f);
  }
}

TEST_CASE("With heel and toe planted the whole foot is held, even when the output foot turns") {
  Clip clip = sliding_clip();
  const Legs legs = legs_of(clip.skeleton);
  for (int f = 0; f < clip.num_frames(); ++f) {
    clip.rotations(f)[legs.left.ankle] = glm::angleAxis(0.02f * f, glm::vec3(0, 1, 0));
  }
  const Clip before = clip;
  std::vector<float> contacts(static_cast<size_t>(clip.num_frames()) * 4, 0.0f);
  for (int f = 8; f < 20; ++f) {
    contacts[static_cast<size_t>(f) * 4 + 0] = 1.0f;
    contacts[static_cast<size_t>(f) * 4 + 1] = 1.0f;
  }
  CHECK(mean_contact_slide_m_s(before, legs.left, legs.right, contacts) > 0.2f);
  FootLockOptions options;
  options.min_knee_bend_deg = 0.0f;  // as above: the leg reaches the held foot only straight
  REQUIRE(apply_foot_lock(clip, legs.left, legs.right, contacts, options).ok());
  const glm::vec3 ankle = joint_at(before, 8, legs.left.ankle);
  const glm::vec3 toe = joint_at(before, 8, legs.left.toe);
  for (int f = 8; f < 20; ++f) {
    INFO("frame " << f);
    CHECK(glm::length(joint_at(clip, f, legs.left.ankle) - ankle) < 1e-4f);
    CHECK(glm::length(joint_at(clip, f, legs.left.toe) - toe) < 1e-4f);
  }
  CHECK(mean_contact_slide_m_s(clip, legs.left, legs.right, contacts) < 0.005f);
}

TEST_CASE("apply_foot_lock rejects a reference on another skeleton or frame count") {
  Clip clip = sliding_clip();
  const Clip before = clip;
  const Legs legs = legs_of(clip.skeleton);
  const std::vector<float> contacts(static_cast<size_t>(clip.num_frames()) * 4, 1.0f);
  Clip shorter = clip;
  shorter.resize(10);
  FootLockOptions options;
  options.reference = &shorter;
  Status s = apply_foot_lock(clip, legs.left, legs.right, contacts, options);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("reference") && Catch::Contains("30 frames"));
  Clip other = clip;
  other.skeleton = mixamo_like_skeleton();
  other.resize(clip.num_frames());
  options.reference = &other;
  CHECK_FALSE(apply_foot_lock(clip, legs.left, legs.right, contacts, options).ok());
  CHECK(clip.local_rotations == before.local_rotations);
}

TEST_CASE("With a reference, planted feet follow the reference's and stay above its floor") {
  // The reference stands still; the output glides 0.3 m and sinks 8 cm with its feet.
  Clip reference = sliding_clip();
  for (int f = 0; f < reference.num_frames(); ++f)
    reference.root_translations[f] = glm::vec3(0, 0.85f, 0);
  Clip out = sliding_clip();
  for (int f = 0; f < out.num_frames(); ++f) out.root_translations[f].y -= 0.08f * f / 29.0f;
  const Legs legs = legs_of(out.skeleton);
  // Left foot planted over the whole clip; right foot free, then on its toe from frame 20.
  std::vector<float> contacts(static_cast<size_t>(out.num_frames()) * 4, 0.0f);
  for (int f = 0; f < out.num_frames(); ++f) contacts[f * 4] = contacts[f * 4 + 1] = 1.0f;
  for (int f = 20; f < out.num_frames(); ++f) contacts[f * 4 + 3] = 1.0f;

  // Without the floor option the free right foot sinks with the body.
  Clip plain = out;
  FootLockOptions options;
  options.reference = &reference;
  REQUIRE(apply_foot_lock(plain, legs.left, legs.right, contacts, options).ok());
  const float floor_y = joint_at(reference, 0, legs.right.toe).y;
  CHECK(joint_at(plain, 12, legs.right.toe).y < floor_y - 0.02f);

  options.keep_above_reference_floor = true;
  REQUIRE(apply_foot_lock(out, legs.left, legs.right, contacts, options).ok());
  for (int f = 0; f < out.num_frames(); ++f) {
    INFO("frame " << f);
    // The planted foot is the reference's, not the output's own first position.
    CHECK(glm::length(joint_at(out, f, legs.left.ankle) - joint_at(reference, f, legs.left.ankle)) <
          1e-3f);
    CHECK(glm::length(joint_at(out, f, legs.left.toe) - joint_at(reference, f, legs.left.toe)) <
          2e-3f);
    // The free foot is lifted to the reference's floor, never below it.
    CHECK(joint_at(out, f, legs.right.ankle).y >=
          joint_at(reference, 0, legs.right.ankle).y - 1e-3f);
    CHECK(joint_at(out, f, legs.right.toe).y >= floor_y - 1e-3f);
    // A planted toe brings the whole foot where the reference's is, heel included.
    if (f >= 20) {
      CHECK(glm::length(joint_at(out, f, legs.right.ankle) -
                        joint_at(reference, f, legs.right.ankle)) < 1e-3f);
    }
  }
  CHECK(out.validate().empty());
}

TEST_CASE("Not following the reference, planted feet hold their own places above its floor") {
  // As above: the reference stands still; the output glides 0.3 m and sinks 8 cm.
  Clip reference = sliding_clip();
  for (int f = 0; f < reference.num_frames(); ++f)
    reference.root_translations[f] = glm::vec3(0, 0.85f, 0) + glm::vec3(0, 0, 0.02f * f);
  Clip out = sliding_clip();
  for (int f = 0; f < out.num_frames(); ++f) out.root_translations[f].y -= 0.08f * f / 29.0f;
  const Legs legs = legs_of(out.skeleton);
  std::vector<float> contacts(static_cast<size_t>(out.num_frames()) * 4, 0.0f);
  for (int f = 0; f < out.num_frames(); ++f) contacts[f * 4] = contacts[f * 4 + 1] = 1.0f;

  // Without the floor it is the lock without a reference, to the bit.
  Clip held = out, alone = out;
  FootLockOptions options;
  options.reference = &reference;
  options.follow_reference = false;
  options.shift_with_body = 0;  // moot when not following
  REQUIRE(apply_foot_lock(held, legs.left, legs.right, contacts, options).ok());
  REQUIRE(apply_foot_lock(alone, legs.left, legs.right, contacts).ok());
  CHECK(held.local_rotations == alone.local_rotations);
  CHECK(held.root_translations == alone.root_translations);

  // With the floor: the planted foot stays where it was at frame 0 (the reference's walks
  // away), and the free foot is kept above the reference's floor.
  options.keep_above_reference_floor = true;
  REQUIRE(apply_foot_lock(out, legs.left, legs.right, contacts, options).ok());
  const glm::vec3 start = joint_at(out, 0, legs.left.ankle);
  const float floor_y = joint_at(reference, 0, legs.right.toe).y;
  for (int f = 0; f < out.num_frames(); ++f) {
    INFO("frame " << f);
    CHECK(glm::length(joint_at(out, f, legs.left.ankle) - start) < 2e-3f);
    CHECK(joint_at(out, f, legs.right.toe).y >= floor_y - 1e-3f);
  }
  CHECK(glm::length(joint_at(out, 29, legs.left.ankle) - joint_at(reference, 29, legs.left.ankle)) >
        0.3f);
}

// The floor tests' clips: one standing still at hip height 0.85 m, and one sinking 8 cm over
// its 30 frames (moving forward by `forward` a frame), its feet with it.
Clip standing_clip() {
  Clip c = sliding_clip();
  for (int f = 0; f < c.num_frames(); ++f) c.root_translations[f] = glm::vec3(0, 0.85f, 0);
  return c;
}

Clip sinking_clip(float forward = 0.0f) {
  Clip c = sliding_clip();
  for (int f = 0; f < c.num_frames(); ++f) {
    c.root_translations[f] = glm::vec3(forward * f, 0.85f - 0.08f * f / 29.0f, 0);
  }
  return c;
}

TEST_CASE("The floor's tolerance lifts only a foot further under the reference's floor than it") {
  // The reference stands still; the output sinks 8 cm over the clip, its feet with it.
  const Clip reference = standing_clip();
  const Clip out = sinking_clip();
  const Legs legs = legs_of(out.skeleton);
  const std::vector<float> free_feet(static_cast<size_t>(out.num_frames()) * 4, 0.0f);
  FootLockOptions options;
  options.reference = &reference;
  options.follow_reference = false;
  options.keep_above_reference_floor = true;
  options.floor_tolerance_m = 0.05f;
  Clip tolerant = out, exact = out;
  REQUIRE(apply_foot_lock(tolerant, legs.left, legs.right, free_feet, options).ok());
  options.floor_tolerance_m = 0.0f;
  REQUIRE(apply_foot_lock(exact, legs.left, legs.right, free_feet, options).ok());
  const float ankle_floor = joint_at(reference, 0, legs.right.ankle).y;
  int lifted = 0;
  for (int f = 0; f < out.num_frames(); ++f) {
    INFO("frame " << f);
    const float sunk = ankle_floor - joint_at(out, f, legs.right.ankle).y;
    const float kept = joint_at(tolerant, f, legs.right.ankle).y;
    // Never further under than the tolerance; left as it was while within it.
    CHECK(kept >= ankle_floor - 0.05f - 1e-3f);
    if (sunk < 0.045f) {
      CHECK(tolerant.rotations(f)[legs.right.knee] == out.rotations(f)[legs.right.knee]);
    } else {
      ++lifted;
    }
    // Without it, lifted to the floor itself.
    CHECK(joint_at(exact, f, legs.right.ankle).y >= ankle_floor - 1e-3f);
  }
  CHECK(lifted > 0);
  // A negative tolerance is none.
  Clip negative = out;
  options.floor_tolerance_m = -1.0f;
  REQUIRE(apply_foot_lock(negative, legs.left, legs.right, free_feet, options).ok());
  CHECK(negative.local_rotations == exact.local_rotations);
}

TEST_CASE("Raising the body to the floor: both feet under it stand the body up, one does not") {
  // The reference stands still; the output sinks 8 cm over the clip with both feet.
  const Clip reference = standing_clip();
  const Clip sunk = sinking_clip();
  const Legs legs = legs_of(sunk.skeleton);
  const std::vector<float> free_feet(static_cast<size_t>(sunk.num_frames()) * 4, 0.0f);
  FootLockOptions options;
  options.reference = &reference;
  options.follow_reference = false;
  options.keep_above_reference_floor = true;
  options.raise_body_to_floor = true;
  const float floor_y = joint_at(reference, 0, legs.left.ankle).y;
  Clip raised = sunk;
  REQUIRE(apply_foot_lock(raised, legs.left, legs.right, free_feet, options).ok());
  for (int f = 0; f < sunk.num_frames(); ++f) {
    INFO("frame " << f);
    // Raised at least as far as the feet sank, so the legs keep their shape above the floor.
    const float sank = floor_y - joint_at(sunk, f, legs.left.ankle).y;
    CHECK(raised.root_translations[f].y - sunk.root_translations[f].y >= sank - 1e-4f);
    CHECK(raised.rotations(f)[legs.left.knee] == sunk.rotations(f)[legs.left.knee]);
    CHECK(raised.rotations(f)[legs.right.knee] == sunk.rotations(f)[legs.right.knee]);
    CHECK(joint_at(raised, f, legs.left.ankle).y >= floor_y - 1e-3f);
  }
  // The right foot lifted higher than the body sinks: only the left is under the floor, so
  // the body stays where it is and the IK lifts the left foot.
  Clip one_under = sunk;
  for (int f = 0; f < one_under.num_frames(); ++f) {
    one_under.rotations(f)[legs.right.knee] = glm::angleAxis(-1.4f, glm::vec3(0, 0, 1));
  }
  for (int f = 0; f < one_under.num_frames(); ++f) {
    REQUIRE(joint_at(one_under, f, legs.right.ankle).y > floor_y + 0.01f);
  }
  Clip kept = one_under;
  REQUIRE(apply_foot_lock(kept, legs.left, legs.right, free_feet, options).ok());
  CHECK(kept.root_translations == one_under.root_translations);
  CHECK(joint_at(kept, 29, legs.left.ankle).y >= floor_y - 1e-3f);
  // Without the floor it does nothing.
  options.keep_above_reference_floor = false;
  Clip no_floor = sunk;
  REQUIRE(apply_foot_lock(no_floor, legs.left, legs.right, free_feet, options).ok());
  CHECK(no_floor.root_translations == sunk.root_translations);
}

TEST_CASE("The reference's world positions kept by the caller lock as its forward kinematics") {
  const Clip reference = standing_clip();
  const Clip sunk = sinking_clip(0.01f);
  const Legs legs = legs_of(sunk.skeleton);
  std::vector<float> contacts(static_cast<size_t>(sunk.num_frames()) * 4, 0.0f);
  for (int f = 5; f < 20; ++f) contacts[static_cast<size_t>(f) * 4] = 1.0f;  // left heel
  FootLockOptions options;
  options.reference = &reference;
  options.follow_reference = false;
  options.keep_above_reference_floor = true;
  options.raise_body_to_floor = true;
  auto locked = [&](const FootLockOptions& o) {
    Clip c = sunk;
    REQUIRE(apply_foot_lock(c, legs.left, legs.right, contacts, o).ok());
    return c;
  };
  const Clip expected = locked(options);
  REQUIRE(expected.local_rotations != sunk.local_rotations);
  const std::vector<glm::vec3> positions = world_positions_all_frames(reference);
  options.reference_positions = positions;
  const Clip kept = locked(options);
  CHECK(kept.local_rotations == expected.local_rotations);
  CHECK(kept.root_translations == expected.root_translations);
  // They are what is read: positions 5 cm higher raise the floor.
  std::vector<glm::vec3> higher = positions;
  for (glm::vec3& p : higher) p.y += 0.05f;
  options.reference_positions = higher;
  CHECK(locked(options).root_translations != expected.root_translations);
  // Of another size they are not used; following the reference's feet (which needs its
  // rotations too) does not use them either.
  options.reference_positions = std::span(higher).first(higher.size() - 1);
  CHECK(locked(options).local_rotations == expected.local_rotations);
  options.follow_reference = true;
  options.reference_positions = {};
  const Clip followed = locked(options);
  options.reference_positions = higher;
  CHECK(locked(options).local_rotations == followed.local_rotations);
}

TEST_CASE("limit_to_own_stance holds a foot only while the output's own foot is down") {
  constexpr int T = 60;
  auto channel = [](std::vector<float>& c, int point, int from, int to, float v = 1.0f) {
    for (int f = from; f < to; ++f) c[static_cast<size_t>(f) * 4 + point] = v;
  };
  auto held_frames = [](const std::vector<float>& c, int point) {
    std::vector<int> out;
    for (int f = 0; f < T; ++f) {
      if (c[static_cast<size_t>(f) * 4 + point] > 0.5f) out.push_back(f);
    }
    return out;
  };
  auto range = [](int from, int to) {
    std::vector<int> r;
    for (int f = from; f < to; ++f) r.push_back(f);
    return r;
  };
  std::vector<float> held(T * 4, 0.0f), own(T * 4, 0.0f);
  // Left heel: the input holds 5-20, the output is down 5-12 with a 2-frame flicker at 8-10.
  channel(held, 0, 5, 20);
  channel(own, 0, 5, 8);
  channel(own, 0, 10, 12);
  // Left toe: the output is down only 2 frames (too short to count).
  channel(held, 1, 5, 20);
  channel(own, 1, 6, 8);
  // Right heel: both down, but together only 3 frames (too short to hold).
  channel(held, 2, 30, 33);
  channel(own, 2, 0, T);
  // Right toe: the output down where the input is not: never held.
  channel(own, 3, 40, 50);
  const std::vector<float> out = limit_to_own_stance(held, own);  // 30 fps: gaps 3, runs 4
  CHECK(held_frames(out, 0) == range(5, 12));
  CHECK(held_frames(out, 1).empty());
  CHECK(held_frames(out, 2).empty());
  CHECK(held_frames(out, 3).empty());
  // A gap of 4 frames (more than 0.1 s at 30 fps) is a lift: two held runs. At 120 fps the
  // same frames are a quarter as long, too short to hold.
  std::vector<float> own_gap(T * 4, 0.0f);
  channel(own_gap, 0, 5, 10);
  channel(own_gap, 0, 14, 20);
  CHECK(held_frames(limit_to_own_stance(held, own_gap), 0) == [&] {
    std::vector<int> r = range(5, 10);
    for (int f : range(14, 20)) r.push_back(f);
    return r;
  }());
  CHECK(held_frames(limit_to_own_stance(held, own_gap, {.fps = 120.0}), 0).empty());
  // Sizes that do not match: the held contacts as they are.
  CHECK(limit_to_own_stance(held, std::vector<float>(8, 1.0f)) == held);
}

TEST_CASE(
    "limit_to_own_stance holds a walking step the output's stance misses where the foot "
    "is lowest") {
  constexpr int T = 60;  // 30 fps: min run 4 frames, the fallback for held runs of 6 or more
  auto channel = [](std::vector<float>& c, int point, int from, int to, float v = 1.0f) {
    for (int f = from; f < to; ++f) c[static_cast<size_t>(f) * 4 + point] = v;
  };
  auto held_frames = [](const std::vector<float>& c, int point) {
    std::vector<int> out;
    for (int f = 0; f < T; ++f) {
      if (c[static_cast<size_t>(f) * 4 + point] > 0.5f) out.push_back(f);
    }
    return out;
  };
  auto range = [](int from, int to) {
    std::vector<int> r;
    for (int f = from; f < to; ++f) r.push_back(f);
    return r;
  };
  std::vector<float> held(T * 4, 0.0f), own(T * 4, 0.0f), heights(T * 4, 0.20f);
  // Left heel: a walking step 5-20 that the output's stance misses; its heel is within 2 cm of
  // its lowest (4 cm at frame 11) at 6-8 and again, longer, at 9-15.
  channel(held, 0, 5, 20);
  channel(heights, 0, 6, 8, 0.055f);
  channel(heights, 0, 9, 15, 0.05f);
  channel(heights, 0, 11, 12, 0.04f);
  // Left toe: a run's step, 5 frames (under 0.2 s), the toe low throughout: let go.
  channel(held, 1, 30, 35);
  channel(heights, 1, 0, T, 0.03f);
  // Right heel: the output's stance keeps part of the step: that part only, no fallback.
  channel(held, 2, 30, 50);
  channel(own, 2, 35, 45);
  channel(heights, 2, 30, 50, 0.03f);
  // Right toe: a walking step, the toe near its lowest for 3 frames only: too short to hold.
  channel(held, 3, 5, 20);
  channel(heights, 3, 10, 13, 0.05f);
  const std::vector<float> out = limit_to_own_stance(held, own, {}, heights);
  CHECK(held_frames(out, 0) == range(9, 15));
  CHECK(held_frames(out, 1).empty());
  CHECK(held_frames(out, 2) == range(35, 45));
  CHECK(held_frames(out, 3).empty());
  // The step longer than the fallback's shortest run: held once it is 6 frames.
  std::vector<float> held_run = held, heights_run = heights;
  channel(held_run, 1, 30, 36);
  CHECK(held_frames(limit_to_own_stance(held_run, own, {}, heights_run), 1) == range(30, 36));
  // Without heights, heights of another size, or the fallback off: the steps are let go.
  const std::vector<float> without = limit_to_own_stance(held, own);
  CHECK(held_frames(without, 0).empty());
  CHECK(held_frames(without, 2) == range(35, 45));
  CHECK(limit_to_own_stance(held, own, {}, std::vector<float>(8, 0.0f)) == without);
  CHECK(limit_to_own_stance(held, own, {.fallback_height_m = 0.0f}, heights) == without);
  // Within 5 mm of the lowest, the heel is near it for one frame only: let go.
  CHECK(held_frames(limit_to_own_stance(held, own, {.fallback_height_m = 0.005f}, heights), 0)
            .empty());
}

TEST_CASE("is_leg_chain takes segmented legs and legs without a toe, nothing else") {
  const Rig rigify = build_rig(rigify_spec());
  const LegJoints segmented = rig_leg(rigify, 0);
  REQUIRE(segmented.valid());
  CHECK(rigify.skeleton.parents[segmented.knee] != segmented.hip);  // thigh.001 between
  CHECK(is_leg_chain(rigify.skeleton, segmented));
  const Rig no_toes = build_rig(cgspeed_no_toes_spec());
  const LegJoints toeless = rig_leg(no_toes, 1);
  CHECK(toeless.toe == -1);
  CHECK(is_leg_chain(no_toes.skeleton, toeless));

  LegJoints crossed = segmented;
  crossed.knee = rig_leg(rigify, 1).knee;  // the other leg's knee: not below this hip
  CHECK_FALSE(is_leg_chain(rigify.skeleton, crossed));
  LegJoints from_root = segmented;
  from_root.hip = 0;
  CHECK_FALSE(is_leg_chain(rigify.skeleton, from_root));
  LegJoints reversed{segmented.knee, segmented.hip, segmented.ankle, segmented.toe};
  CHECK_FALSE(is_leg_chain(rigify.skeleton, reversed));
  LegJoints out_of_range = segmented;
  out_of_range.ankle = rigify.skeleton.num_joints();
  CHECK_FALSE(is_leg_chain(rigify.skeleton, out_of_range));
  CHECK_FALSE(is_leg_chain(rigify.skeleton, LegJoints{}));
}

TEST_CASE("Segmented, toeless and Z-up legs are held in place like any other") {
  struct Case {
    const char* name;
    RigSpec spec;
  };
  for (const Case& c :
       {Case{"Rigify (segments)", rigify_spec()}, Case{"cgspeed (no toes)", cgspeed_no_toes_spec()},
        Case{"Unreal (Z up)", unreal_spec()}}) {
    INFO(c.name);
    const Rig rig = build_rig(c.spec);
    Clip clip = walk_clip(rig, 30);
    const Clip before = clip;
    const LegJoints left = rig_leg(rig, 0), right = rig_leg(rig, 1);
    // The left heel planted on frames 6..11 while the body walks on (its foot slides).
    std::vector<float> contacts(static_cast<size_t>(clip.num_frames()) * 4, 0.0f);
    for (int f = 6; f < 12; ++f) contacts[static_cast<size_t>(f) * 4] = 1.0f;
    CHECK(mean_contact_slide_m_s(before, left, right, contacts, rig.up) > 0.1f);
    FootLockOptions options;
    options.up = rig.up;
    REQUIRE(apply_foot_lock(clip, left, right, contacts, options).ok());
    REQUIRE(clip.validate().empty());
    const glm::vec3 held = joint_at(before, 6, left.ankle);
    for (int f = 6; f < 12; ++f) {
      INFO("frame " << f);
      CHECK(glm::length(joint_at(clip, f, left.ankle) - held) < 1e-3f);
    }
    CHECK(mean_contact_slide_m_s(clip, left, right, contacts, rig.up) < 0.01f);
    // The segments between hip, knee and ankle keep their own rotations (they turn with the
    // joint above them); nothing above the hip moves.
    for (int j = 0; j < clip.num_joints(); ++j) {
      if (j == left.hip || j == left.knee || j == left.ankle) continue;
      CHECK(clip.rotations(9)[j] == before.rotations(9)[j]);
    }
  }
}

TEST_CASE("Slide is measured across the up axis: a Z-up foot moving up is not sliding") {
  const Rig rig = build_rig(unreal_spec());
  Clip clip = walk_clip(rig, 10);
  for (int f = 0; f < clip.num_frames(); ++f) {  // standing still, the body rising 1 cm a frame
    std::copy_n(clip.rotations(0).begin(), clip.num_joints(), clip.rotations(f).begin());
    clip.root_translations[f] = clip.skeleton.rest_offsets[0] + rig.up * (0.01f * f);
  }
  const LegJoints left = rig_leg(rig, 0), right = rig_leg(rig, 1);
  std::vector<float> contacts(static_cast<size_t>(clip.num_frames()) * 4, 1.0f);
  CHECK(mean_contact_slide_m_s(clip, left, right, contacts, rig.up) < 1e-4f);
  CHECK(mean_contact_slide_m_s(clip, left, right, contacts) > 0.25f);  // measured across Y
}

TEST_CASE("A held foot out of the leg's reach lowers the body just enough, eased in and out") {
  // Knees bent 30 degrees, standing, then rising 0.5 cm a frame from frame 10 (9.5 cm in all,
  // where the bent legs have about 3 cm to give).
  Clip clip = sliding_clip();
  const Legs legs = legs_of(clip.skeleton);
  const int frames = clip.num_frames();
  for (int f = 0; f < frames; ++f) {
    clip.root_translations[f] = glm::vec3(0, 0.85f + 0.005f * std::max(0, f - 10), 0);
  }
  // The left heel planted from frame 10 to the end.
  std::vector<float> contacts(static_cast<size_t>(frames) * 4, 0.0f);
  for (int f = 10; f < frames; ++f) contacts[static_cast<size_t>(f) * 4] = 1.0f;
  const glm::vec3 held = joint_at(clip, 10, legs.left.ankle);
  FootLockOptions options;
  options.blend_seconds = 0.1f;      // 3 frames
  options.min_knee_bend_deg = 0.0f;  // the bent legs' 3 cm are theirs to give
  Clip stiff = clip;
  REQUIRE(apply_foot_lock(stiff, legs.left, legs.right, contacts, options).ok());
  CHECK(glm::length(joint_at(stiff, frames - 1, legs.left.ankle) - held) > 0.01f);  // trails
  CHECK(stiff.root_translations == clip.root_translations);

  options.lower_hips_to_reach = true;
  Clip lowered = clip;
  REQUIRE(apply_foot_lock(lowered, legs.left, legs.right, contacts, options).ok());
  REQUIRE(lowered.validate().empty());
  const float leg =
      glm::length(joint_at(clip, 0, legs.left.knee) - joint_at(clip, 0, legs.left.hip)) +
      glm::length(joint_at(clip, 0, legs.left.ankle) - joint_at(clip, 0, legs.left.knee));
  float most = 0.0f, steepest = 0.0f;
  for (int f = 0; f < frames; ++f) {
    INFO("frame " << f);
    const glm::vec3 d = lowered.root_translations[f] - clip.root_translations[f];
    CHECK(d.x == 0.0f);
    CHECK(d.z == 0.0f);
    CHECK(d.y <= 0.0f);  // down along up, never up
    most = std::max(most, -d.y);
    if (f > 0) {
      steepest = std::max(
          steepest, std::abs(lowered.root_translations[f].y - lowered.root_translations[f - 1].y));
    }
    if (f >= 10) CHECK(glm::length(joint_at(lowered, f, legs.left.ankle) - held) < 1e-3f);
    if (f < 6) CHECK(d.y == 0.0f);  // before the lock's ramp: untouched
  }
  CHECK(most > 0.005f);
  CHECK(most <= 0.1f * leg + 1e-5f);
  CHECK(steepest < 0.02f);  // no drop from one frame to the next
}

namespace {
// The bend of a leg's knee in degrees (0: straight) in frame f.
float knee_bend_deg(const Clip& clip, int f, const LegJoints& leg) {
  const glm::vec3 a = joint_at(clip, f, leg.hip), b = joint_at(clip, f, leg.knee);
  const glm::vec3 c = joint_at(clip, f, leg.ankle);
  return 180.0f - glm::degrees(std::acos(std::clamp(
                      glm::dot(glm::normalize(a - b), glm::normalize(c - b)), -1.0f, 1.0f)));
}
}  // namespace

TEST_CASE("The IK opens a knee down to min_knee_bend_deg, never past the clip's own bend") {
  // The body glides away from a held left heel (3 cm a frame for 20 frames) on legs bent 57
  // degrees: the leg reaches the heel only by opening its knee further and further, and at
  // the end not even straight.
  Clip clip = sliding_clip();
  const Legs legs = legs_of(clip.skeleton);
  const int frames = clip.num_frames();
  for (int f = 0; f < frames; ++f) {
    for (const LegJoints& leg : {legs.left, legs.right}) {
      clip.rotations(f)[leg.hip] = glm::angleAxis(0.5f, glm::vec3(0, 0, 1));
      clip.rotations(f)[leg.knee] = glm::angleAxis(-1.0f, glm::vec3(0, 0, 1));
    }
    clip.root_translations[f] = glm::vec3(0.03f * f, 0.85f, 0.0f);
  }
  std::vector<float> contacts(static_cast<size_t>(frames) * 4, 0.0f);
  for (int f = 5; f < 25; ++f) contacts[static_cast<size_t>(f) * 4] = 1.0f;
  const glm::vec3 held = joint_at(clip, 5, legs.left.ankle);
  CHECK(knee_bend_deg(clip, 12, legs.left) == Approx(57.3f).margin(0.1f));
  FootLockOptions options;
  options.blend_seconds = 0.1f;

  // By default (30 degrees) the knee opens as far as the heel needs, then no further: the
  // foot is held while the knee has bend to give and trails once it has none.
  Clip held_30 = clip;
  REQUIRE(apply_foot_lock(held_30, legs.left, legs.right, contacts, options).ok());
  float least = 180.0f;
  for (int f = 0; f < frames; ++f) least = std::min(least, knee_bend_deg(held_30, f, legs.left));
  CHECK(least >= 30.0f - 0.05f);
  CHECK(least < 31.0f);  // it did open to the limit
  CHECK(glm::length(joint_at(held_30, 8, legs.left.ankle) - held) < 1e-4f);
  CHECK(glm::length(joint_at(held_30, 24, legs.left.ankle) - held) > 0.01f);

  // 0: the old lock, straight legs where it must.
  Clip straight = clip;
  options.min_knee_bend_deg = 0.0f;
  REQUIRE(apply_foot_lock(straight, legs.left, legs.right, contacts, options).ok());
  float least_0 = 180.0f;
  for (int f = 0; f < frames; ++f)
    least_0 = std::min(least_0, knee_bend_deg(straight, f, legs.left));
  CHECK(least_0 < 25.0f);
  CHECK(glm::length(joint_at(straight, 8, legs.left.ankle) - held) < 1e-4f);

  // 180: never straighter than the clip's own knee; the foot trails at once but the knee may
  // still bend to shorten the leg (a heel held above where the foot would be).
  Clip own = clip;
  options.min_knee_bend_deg = 180.0f;
  REQUIRE(apply_foot_lock(own, legs.left, legs.right, contacts, options).ok());
  for (int f = 0; f < frames; ++f) {
    INFO("frame " << f);
    CHECK(knee_bend_deg(own, f, legs.left) >= knee_bend_deg(clip, f, legs.left) - 0.05f);
  }
  CHECK(glm::length(joint_at(own, 12, legs.left.ankle) - held) > 0.01f);
  // The free right leg is untouched whatever the limit.
  for (int f = 0; f < frames; ++f) {
    CHECK(held_30.rotations(f)[legs.right.knee] == clip.rotations(f)[legs.right.knee]);
  }
}

TEST_CASE("Following a reference between two heel runs, the foot never jumps") {
  // The reference glides 1 cm a frame with the left heel down on frames 4..9 and 16..21 and
  // the toe down throughout; the output is the same body sunk 5 cm. Ramps of 0.15 s overlap
  // between the runs, where the held run frames' targets are 7 cm apart.
  Clip reference = sliding_clip();
  Clip out = sliding_clip();
  for (int f = 0; f < out.num_frames(); ++f) out.root_translations[f].y -= 0.05f;
  const Legs legs = legs_of(out.skeleton);
  std::vector<float> contacts(static_cast<size_t>(out.num_frames()) * 4, 0.0f);
  for (int f = 0; f < out.num_frames(); ++f) {
    contacts[static_cast<size_t>(f) * 4 + 1] = 1.0f;
    if ((f >= 4 && f < 10) || (f >= 16 && f < 22)) contacts[static_cast<size_t>(f) * 4] = 1.0f;
  }
  FootLockOptions options;
  options.reference = &reference;
  REQUIRE(apply_foot_lock(out, legs.left, legs.right, contacts, options).ok());
  float steepest_ref = 0.0f, steepest_out = 0.0f;
  for (int f = 1; f < out.num_frames(); ++f) {
    steepest_ref = std::max(steepest_ref, glm::length(joint_at(reference, f, legs.left.ankle) -
                                                      joint_at(reference, f - 1, legs.left.ankle)));
    steepest_out = std::max(steepest_out, glm::length(joint_at(out, f, legs.left.ankle) -
                                                      joint_at(out, f - 1, legs.left.ankle)));
    INFO("frame " << f);
    CHECK(glm::length(joint_at(out, f, legs.left.ankle) - joint_at(reference, f, legs.left.ankle)) <
          1e-3f);
  }
  CHECK(steepest_out < steepest_ref + 2e-3f);
}

TEST_CASE("apply_foot_lock reports its frames and stops when its job is cancelled") {
  const Clip input = sliding_clip(400);
  const Legs legs = legs_of(input.skeleton);
  const std::vector<float> contacts(static_cast<size_t>(input.num_frames()) * 4, 1.0f);
  Clip plain = input;
  REQUIRE(apply_foot_lock(plain, legs.left, legs.right, contacts).ok());

  // Watched to the end: all its units, in rising reports, and the same clip.
  JobProgress job;
  job.add_total(input.num_frames());
  std::vector<int64_t> seen;
  job.on_report = [&](int64_t done) { seen.push_back(done); };
  FootLockOptions options;
  options.progress = {&job, input.num_frames()};
  Clip watched = input;
  REQUIRE(apply_foot_lock(watched, legs.left, legs.right, contacts, options).ok());
  CHECK(job.done() == input.num_frames());
  CHECK(seen.size() > 10);
  for (size_t i = 1; i < seen.size(); ++i) CHECK(seen[i] > seen[i - 1]);
  CHECK(watched.local_rotations == plain.local_rotations);

  // Cancelled in the second pass (past half its units): stops before the end, says so.
  JobProgress stopped;
  stopped.on_report = [&](int64_t done) {
    if (done >= 300) stopped.cancel();
  };
  options.progress = {&stopped, input.num_frames()};
  Clip partial = input;
  Status s = apply_foot_lock(partial, legs.left, legs.right, contacts, options);
  REQUIRE_FALSE(s.ok());
  CHECK(is_cancelled(s));
  CHECK(stopped.done() < input.num_frames());

  // Cancelled before it starts: the clip is untouched.
  JobProgress before;
  before.cancel();
  options.progress = {&before, input.num_frames()};
  Clip untouched = input;
  CHECK(is_cancelled(apply_foot_lock(untouched, legs.left, legs.right, contacts, options)));
  CHECK(untouched.local_rotations == input.local_rotations);
}

TEST_CASE("With the body on another path than the reference's, planted feet shift with it") {
  // The reference stands still; the output's body glides 0.5 cm a frame (its root walks at
  // another pace). The left foot is planted on frames 0..9 and 20..29.
  Clip reference = sliding_clip();
  for (int f = 0; f < reference.num_frames(); ++f)
    reference.root_translations[f] = glm::vec3(0, 0.85f, 0);
  Clip out = reference;
  for (int f = 0; f < out.num_frames(); ++f) out.root_translations[f].x += 0.005f * f;
  const Legs legs = legs_of(out.skeleton);
  std::vector<float> contacts(static_cast<size_t>(out.num_frames()) * 4, 0.0f);
  for (int f = 0; f < out.num_frames(); ++f) {
    if (f < 10 || f >= 20) contacts[static_cast<size_t>(f) * 4] = 1.0f;
  }
  FootLockOptions options;
  options.reference = &reference;
  options.shift_with_body = 0;
  options.min_knee_bend_deg = 0.0f;  // the fixture's knees are bent 29 degrees
  Clip shifted = out;
  REQUIRE(apply_foot_lock(shifted, legs.left, legs.right, contacts, options).ok());
  const glm::vec3 at_start = joint_at(reference, 0, legs.left.ankle);
  for (int f = 0; f < out.num_frames(); ++f) {
    INFO("frame " << f);
    const glm::vec3 ankle = joint_at(shifted, f, legs.left.ankle);
    // Held where the body was at each run's first frame: 0 cm, then 10 cm along.
    if (f < 10) CHECK(glm::length(ankle - at_start) < 1e-3f);
    if (f >= 20) CHECK(glm::length(ankle - (at_start + glm::vec3(0.10f, 0, 0))) < 1e-3f);
  }
  // Without the shift the second run's foot is pulled back to the reference's.
  options.shift_with_body = -1;
  REQUIRE(apply_foot_lock(out, legs.left, legs.right, contacts, options).ok());
  CHECK(glm::length(joint_at(out, 25, legs.left.ankle) - at_start) < 1e-3f);

  // A body joint that is not one is refused, the clip untouched.
  Clip again = reference;
  options.shift_with_body = again.num_joints();
  const Status s = apply_foot_lock(again, legs.left, legs.right, contacts, options);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("shift_with_body"));
  CHECK(again.local_rotations == reference.local_rotations);
}
