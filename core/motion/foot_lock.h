// Foot lock: where the input's foot is planted, hold the output's foot in place with two-bone
// leg IK, blended in and out, so that stylization adds no foot sliding.
//
// Contract:
// - Contacts come from the input, per frame and per contact point, in the feature order of
//   core/model/features.h: left heel, left toe, right heel, right toe (0 or 1; values > 0.5
//   count as planted). `contacts` holds num_frames * 4 floats.
// - For every run of planted frames the contact point's output position at the run's first
//   frame becomes the target (heel point = the ankle joint, toe point = the toe joint); it is
//   held through the run and released over blend_seconds on both sides (a toe run starting
//   while the heel is held takes the toe's place on the held foot). The heel wins over the
//   toe where both are planted.
// - The hip and knee rotations are changed (analytic two-bone IK, the knee staying in its
//   bending plane); the foot keeps its world orientation, except where heel and toe are both
//   planted: then it turns so the toe points at its target too. The rest of the body is
//   untouched.
//   The IK bends a knee as far as a target needs, but opens it only down to a bend of
//   min_knee_bend_deg (30 degrees by default), or to the clip's own bend where the clip's
//   knee is straighter: reaching held feet with legs straightened to 0-5 degrees gave knees
//   straighter than any real take's and cost most of the style the judges read
//   (docs/RESULTS.md, "The foot lock straightened the knees").
//   Unreachable targets are approached as far as the leg reaches; with lower_hips_to_reach the
//   whole body is first lowered (the root's translation, along `up`, eased in and out over
//   blend_seconds) by as much as the held legs lack at that widest knee, up to a tenth of the
//   leg's length.
// - A leg is hip -> knee -> ankle -> toe where each joint is an ancestor of the next (rigs
//   with thigh or shin segments, Rigify's ".001" bones, have joints between), and may have no
//   toe (toe = -1: a toe contact then holds the ankle, and no toe is lifted off the floor).
// - `up` is the world's up axis (Y, or Z for Z-up rigs): heights and the floor are along it,
//   slide is measured across it.
// - Positions in metres.
#pragma once

#include <span>

#include "core/motion/clip.h"
#include "core/motion/job_progress.h"
#include "core/motion/result.h"

namespace styleerd {

struct LegJoints {
  int hip = -1, knee = -1, ankle = -1, toe = -1;  // joint indices in the clip's skeleton
  // The toe may be missing (-1): rigs without toe joints.
  bool valid() const { return hip >= 0 && knee >= 0 && ankle >= 0; }
};

// True when `leg` is a leg of `s` (see the contract: each joint a proper ancestor of the next,
// the hip not the root, indices in range; the toe optional).
bool is_leg_chain(const Skeleton& s, const LegJoints& leg);

struct FootLockOptions {
  float blend_seconds = 0.15f;  // ramp of the lock weight before and after a planted run
  // With a reference (a clip on the same skeleton with as many frames, usually the input the
  // output was made from): a planted contact point follows the reference's point frame by
  // frame instead of holding its own position from the run's first frame, and the foot takes
  // the reference's orientation, so a planted foot (heel, toe or both) is where the
  // reference's is. Ramp frames follow the reference frame by frame too, blended by the lock
  // weight: a foot passing from one run's ramp to the next never jumps (held run frames' targets
  // would differ where the reference's foot rolls between runs).
  const Clip* reference = nullptr;
  // The reference's world positions, frames * joints (world_positions_all_frames), when the
  // caller keeps them for many locks against one reference: read instead of forward
  // kinematics where the reference's feet are not followed (the same to the bit). Empty or of
  // another size: not used.
  std::span<const glm::vec3> reference_positions;
  // With a reference, false: planted feet hold their own positions from each run's first
  // frame, as without one, and the reference gives only its floor (keep_above_reference_floor).
  // For contacts that are not the reference's own steps (a transfer through the neutral style
  // holds the steps of its first stage, Stylizer::lock_contacts): following the reference's
  // feet on them would drag planted feet along the reference's swinging ones.
  bool follow_reference = true;
  // With a reference: in every frame the ankle and each joint below it (toe, toe end) are kept
  // at or above the lowest height the reference's same joint reaches over the clip (the
  // reference's floor), the ankle by the leg IK, the others by turning the foot about the
  // ankle.
  bool keep_above_reference_floor = false;
  // The reference's floor taken this much lower (metres): a foot within it of the floor is
  // left as the clip has it, so the floor lifts a foot that goes through the ground, not one
  // a few millimetres lower than the reference's lowest point (lifting those bends the knees
  // in most frames of a stylized walk and costs its judged style: docs/RESULTS.md).
  float floor_tolerance_m = 0.0f;
  // With keep_above_reference_floor: where both feet are under the floor (past the
  // tolerance), the body is first raised by the lesser of the two feet's depths, eased in and
  // out over the ramp, so a stylized pose with straighter legs than the reference's stands
  // taller instead of having its knees bent back; the IK then lifts what is left of the
  // deeper foot.
  bool raise_body_to_floor = false;
  // With a reference whose body travels another path than this clip's (StrideSpeed moved this
  // clip's root, stride_speed.h): the body joint (the source's hips). A followed foot then
  // takes the reference's foot motion shifted, on each planted stretch of that foot (heel or
  // toe down), by how far this clip's body is from the reference's across `up` at the
  // stretch's first frame, so a planted foot stays planted under a body that walks slower or
  // faster; between stretches the shift goes linearly from one stretch's to the next. -1: no
  // shift (the feet are where the reference's are).
  int shift_with_body = -1;
  // The IK opens a knee no further than this bend (degrees; 0 is a straight leg), or than the
  // clip's own bend in that frame where that is straighter (see the contract). 0: as straight
  // as a held foot needs; 180: never straighter than the clip's own knee.
  float min_knee_bend_deg = 30.0f;
  // Lower the body where a held foot is out of the leg's reach (see the contract).
  bool lower_hips_to_reach = false;
  glm::vec3 up{0.0f, 1.0f, 0.0f};  // unit length
  // Reported as the lock's two passes over the frames go (job_progress.h). Once the job is
  // cancelled the lock stops with cancelled_error(), the clip partly locked: drop it.
  ProgressPart progress;
};

// Locks both feet of `clip` in place. Fails (clip untouched) when the joints are not a leg
// of the clip's skeleton (is_leg_chain), `contacts` has the wrong size,
// the reference is on another skeleton or has another frame count, or shift_with_body is not
// a joint.
Status apply_foot_lock(Clip& clip, const LegJoints& left, const LegJoints& right,
                       std::span<const float> contacts, const FootLockOptions& options = {});

// How long the output's own stance may flicker (StanceLimit).
struct StanceLimitOptions {
  double max_gap_seconds = 0.1;   // gaps in the output's own contact this short are filled
  double min_run_seconds = 0.13;  // runs shorter than this are dropped (own, and the result)
  double fps = 30.0;              // of the contacts
  // With the output's heights given: a held run at least fallback_min_run_seconds long of
  // which the output's own stance keeps nothing (the stylized foot never slows down enough
  // through the input's contact, as on files far from the training data) is held on its
  // longest stretch where the output's contact point is within fallback_height_m of its lowest
  // in the run (if that stretch is min_run_seconds or longer). Shorter runs (a run's steps) are
  // let go: the lock's ramps would reshape the whole stride (docs/RESULTS.md). 0: let go.
  float fallback_height_m = 0.02f;
  double fallback_min_run_seconds = 0.2;
};

// The held contacts (4 per frame, the input's steps) cut to the output's own stance: a contact
// point is held only where the output's own contact (`own`, as extract_features finds it on
// the output, its short gaps filled and short runs dropped) has it down too, and runs of the
// result shorter than min_run_seconds are dropped. A held foot is let go where the output's
// foot would lift, so a slower or shorter-stepping style is not dragged through the input's
// longer stance (docs/RESULTS.md, "The lock lets go where the output's stance ends"). Sizes
// must match (else the held contacts are returned as they are). `own_heights` (4 per frame,
// the heights of the output's contact points, metres) turns on the fallback of
// StanceLimitOptions; empty or of another size, it is off.
std::vector<float> limit_to_own_stance(std::span<const float> held, std::span<const float> own,
                                       const StanceLimitOptions& options = {},
                                       std::span<const float> own_heights = {});

// Mean horizontal speed (m/s, across `up`) of the contact points while planted according to
// `contacts`, over both feet: the foot slide measure of DESIGN.md (a leg without a toe counts
// its ankle for the toe). 0 when nothing is planted.
float mean_contact_slide_m_s(const Clip& clip, const LegJoints& left, const LegJoints& right,
                             std::span<const float> contacts,
                             glm::vec3 up = glm::vec3(0.0f, 1.0f, 0.0f));

// The same measure taken a frame at a time, for a caller that already walks the frames with
// forward kinematics (mean_contact_slide_m_s is one pass of it).
class ContactSlide {
 public:
  ContactSlide(const LegJoints& left, const LegJoints& right, double fps,
               glm::vec3 up = glm::vec3(0.0f, 1.0f, 0.0f));
  // The next frame's world positions (every joint) and its 4 contacts; a step counts where a
  // point is planted in this frame and the one before.
  void add(std::span<const glm::vec3> world_positions, std::span<const float> contacts);
  float mean_m_s() const;  // 0 when nothing was planted

 private:
  int points_[4];
  double fps_;
  glm::vec3 up_;
  glm::vec3 previous_[4];
  float previous_contacts_[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  bool started_ = false;
  double total_ = 0.0;
  int count_ = 0;
};

}  // namespace styleerd
