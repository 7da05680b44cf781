#include "core/motion/retarget.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/io/motion_file.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/humanoid_match.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/core/motion/humanoid_rigs.h"
#include "tests/test_paths.h"

using namespace styleerd;
using namespace styleerd::test;

namespace {

// Largest distance between the same joint in two clips on the same skeleton, metres.
float max_joint_distance(const Clip& a, const Clip& b) {
  const std::vector<glm::vec3> pa = world_positions_all_frames(a);
  const std::vector<glm::vec3> pb = world_positions_all_frames(b);
  REQUIRE(pa.size() == pb.size());
  float worst = 0;
  for (size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, glm::length(pa[i] - pb[i]));
  return worst;
}

// The retargeter of `input`'s skeleton onto `model`, by the matched map, its floor from `input`.
Retargeter retargeter_for(const Clip& input, const Skeleton& model) {
  Result<JointMap> map = match_joints(input.skeleton, model);
  REQUIRE(map.ok());
  Result<Retargeter> rt = Retargeter::create(input.skeleton, model, *map, &input);
  REQUIRE(rt.ok());
  return std::move(rt).value();
}

Clip round_trip(const Clip& input, const Skeleton& model) {
  const Retargeter rt = retargeter_for(input, model);
  Result<Clip> on_model = rt.to_model(input);
  REQUIRE(on_model.ok());
  REQUIRE(on_model->validate().empty());
  Result<Clip> back = rt.to_source(*on_model, input);
  REQUIRE(back.ok());
  return *back;
}

glm::vec3 world_of(const Clip& clip, int frame, const std::string& joint) {
  std::vector<glm::vec3> p(clip.num_joints());
  std::vector<glm::quat> r(clip.num_joints());
  forward_kinematics(clip, frame, p, r);
  const int j = clip.skeleton.find(joint);
  REQUIRE(j >= 0);
  return p[j];
}

}  // namespace

TEST_CASE("match_joints refuses a skeleton that is not a humanoid biped") {
  Skeleton torso;  // a spine and a head, no legs
  const int hips = torso.add_joint("Hips", kNoParent, {0, 1, 0});
  const int spine = torso.add_joint("Spine", hips, {0, 0.2f, 0});
  torso.add_joint("Head", spine, {0, 0.3f, 0});
  Result<JointMap> map = match_joints(torso, model_like_skeleton());
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error(), Catch::StartsWith("not a humanoid biped: it has 3 joints"));
}

TEST_CASE("match_joints names the model joints a partial joint map leaves out") {
  // A rig the matcher refuses, with a map that forgets the feet.
  Skeleton odd = build_rig(mixamo_spec("")).skeleton;
  for (glm::vec3& o : odd.rest_offsets) o = glm::vec3(0);  // every joint at one place
  JointMap given;
  for (const char* pair : {"Hips=Hips", "Chest=Spine2", "Head=Head", "UpperArm_L=LeftArm",
                           "LowerArm_L=LeftForeArm", "Hand_L=LeftHand", "UpperArm_R=RightArm",
                           "LowerArm_R=RightForeArm", "Hand_R=RightHand", "UpperLeg_L=LeftUpLeg",
                           "LowerLeg_L=LeftLeg", "UpperLeg_R=RightUpLeg", "LowerLeg_R=RightLeg"}) {
    const std::string p = pair;
    given.model_to_source[p.substr(0, p.find('='))] = p.substr(p.find('=') + 1);
  }
  Result<JointMap> map = match_joints(odd, model_like_skeleton(), &given);
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error(), Catch::StartsWith("not a humanoid biped"));
  given.model_to_source["Foot_L"] = "LeftFoot";
  given.model_to_source["Foot_R"] = "RightFoot";
  map = match_joints(odd, model_like_skeleton(), &given);
  REQUIRE(map.ok());
  // The retargeter still needs legs with a length.
  Result<Retargeter> rt = Retargeter::create(odd, model_like_skeleton(), *map);
  REQUIRE_FALSE(rt.ok());
  CHECK_THAT(rt.error(), Catch::Contains("no length"));
}

TEST_CASE("match_joints rejects overrides naming joints that do not exist") {
  JointMap overrides;
  overrides.model_to_source["Hips"] = "NoSuchJoint";
  overrides.model_to_source["Tail"] = "mixamorig:Hips";
  Result<JointMap> map = match_joints(mixamo_like_skeleton(), model_like_skeleton(), &overrides);
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error(), Catch::Contains("NoSuchJoint"));
  CHECK_THAT(map.error(), Catch::Contains("Tail"));
}

TEST_CASE("Retargeter rejects clips on another skeleton and frame count mismatches") {
  const Skeleton model = model_like_skeleton();
  const Clip input = swinging_clip(mixamo_like_skeleton(), 5);
  Retargeter rt = retargeter_for(input, model);
  const Clip other = swinging_clip(cmu_like_skeleton(), 5);
  CHECK_FALSE(rt.to_model(other).ok());
  Result<Clip> on_model = rt.to_model(input);
  REQUIRE(on_model.ok());
  const Clip shorter = swinging_clip(input.skeleton, 4);
  Result<Clip> back = rt.to_source(*on_model, shorter);
  REQUIRE_FALSE(back.ok());
  CHECK_THAT(back.error(), Catch::Contains("frames"));
  CHECK_FALSE(rt.to_source(input, input).ok());
  // Kept input poses must be the input's: another frame count or skeleton is refused.
  const Retargeter::InputPoses of_shorter = rt.input_poses(shorter);
  CHECK(of_shorter.num_frames == 4);
  Result<Clip> mismatched = rt.to_source(*on_model, input, of_shorter);
  REQUIRE_FALSE(mismatched.ok());
  CHECK_THAT(mismatched.error(), Catch::Contains("input poses"));
  CHECK(rt.input_poses(other).num_frames == 0);
  CHECK_FALSE(rt.to_source(*on_model, input, rt.input_poses(other)).ok());
  CHECK(rt.to_source(*on_model, input, rt.input_poses(input)).ok());
}

TEST_CASE("match_joints finds Mixamo, CMU and generic names") {
  const Skeleton model = model_like_skeleton();
  Result<JointMap> mixamo = match_joints(mixamo_like_skeleton(), model);
  REQUIRE(mixamo.ok());
  const auto& m = mixamo->model_to_source;
  CHECK(m.at("Hips") == "mixamorig:Hips");
  CHECK(m.at("Spine") == "mixamorig:Spine");
  CHECK(m.at("Chest") == "mixamorig:Spine2");
  CHECK(m.at("Neck") == "mixamorig:Neck");
  CHECK(m.at("Shoulder_L") == "mixamorig:LeftShoulder");
  CHECK(m.at("UpperArm_L") == "mixamorig:LeftArm");
  CHECK(m.at("Hand_R") == "mixamorig:RightHand");
  CHECK(m.at("UpperLeg_R") == "mixamorig:RightUpLeg");
  CHECK(m.at("Toes_L") == "mixamorig:LeftToeBase");

  Result<JointMap> cmu = match_joints(cmu_like_skeleton(), model);
  REQUIRE(cmu.ok());
  const auto& c = cmu->model_to_source;
  CHECK(c.at("Spine") == "Spine");
  CHECK(c.at("Chest") == "Spine1");
  CHECK(c.at("Neck") == "Neck1");
  CHECK(c.at("UpperLeg_L") == "LeftUpLeg");
  CHECK(c.at("LowerArm_R") == "RightForeArm");

  Result<JointMap> generic = match_joints(gltf_like_skeleton(), model);
  INFO((generic.ok() ? std::string() : generic.error()));
  REQUIRE(generic.ok());
  const auto& g = generic->model_to_source;
  CHECK(g.at("Hips") == "torso_joint_1");
  CHECK(g.at("Chest") == "torso_joint_3");
  CHECK(g.at("Head") == "neck_joint_2");
  CHECK(g.at("Foot_L") == "leg_joint_L_3");
  CHECK(g.at("Toes_R") == "leg_joint_R_5");
  CHECK(g.at("Hand_L") == "arm_joint_L_3");
  CHECK(g.count("Shoulder_L") == 0);

  // cgspeed names: collar, shoulder = upper arm, elbow, wrist
  Skeleton cg;
  const int hips = cg.add_joint("Hips", kNoParent, {0, 0.9f, 0});
  for (const char* side : {"Left", "Right"}) {
    const float x = side[0] == 'L' ? 1.0f : -1.0f;
    const int hip = cg.add_joint(std::string(side) + "Hip", hips, {0.1f * x, -0.05f, 0});
    const int knee = cg.add_joint(std::string(side) + "Knee", hip, {0, -0.4f, 0});
    const int ankle = cg.add_joint(std::string(side) + "Ankle", knee, {0, -0.4f, 0});
    cg.add_joint(std::string(side) + "Toe", ankle, {0, -0.05f, 0.1f});
  }
  const int back = cg.add_joint("lowerback", hips, {0, 0, 0});
  const int chest = cg.add_joint("Chest", back, {0, 0.2f, 0});
  const int chest2 = cg.add_joint("Chest2", chest, {0, 0.2f, 0});
  const int neck = cg.add_joint("Neck", chest2, {0, 0.15f, 0});
  cg.add_joint("Head", neck, {0, 0.15f, 0});
  for (const char* side : {"Left", "Right"}) {
    const float x = side[0] == 'L' ? 1.0f : -1.0f;
    const int collar = cg.add_joint(std::string(side) + "Collar", chest2, {0, 0, 0});
    const int sh = cg.add_joint(std::string(side) + "Shoulder", collar, {0.18f * x, 0.1f, 0});
    const int elbow = cg.add_joint(std::string(side) + "Elbow", sh, {0, -0.28f, 0});
    const int wrist = cg.add_joint(std::string(side) + "Wrist", elbow, {0, -0.25f, 0});
    cg.add_joint(side[0] == 'L' ? "lhand" : "rhand", wrist, {0, 0, 0});
  }
  Result<JointMap> cgm = match_joints(cg, model);
  REQUIRE(cgm.ok());
  CHECK(cgm->model_to_source.at("Spine") == "Chest");
  CHECK(cgm->model_to_source.at("Chest") == "Chest2");
  CHECK(cgm->model_to_source.at("Shoulder_L") == "LeftCollar");
  CHECK(cgm->model_to_source.at("UpperArm_L") == "LeftShoulder");
  CHECK(cgm->model_to_source.at("Hand_L") == "LeftWrist");
  CHECK(cgm->model_to_source.at("Foot_R") == "RightAnkle");
}

TEST_CASE("JointMap overrides win") {
  const Skeleton model = model_like_skeleton();
  JointMap overrides;
  overrides.model_to_source["Chest"] = "mixamorig:Spine1";
  overrides.model_to_source["Shoulder_L"] = "";  // no source joint: synthesized
  Result<JointMap> map = match_joints(mixamo_like_skeleton(), model, &overrides);
  REQUIRE(map.ok());
  CHECK(map->model_to_source.at("Chest") == "mixamorig:Spine1");
  CHECK(map->model_to_source.count("Shoulder_L") == 0);

  // A joint given to one model joint no longer drives the one it was matched to.
  overrides.model_to_source.clear();
  overrides.model_to_source["Spine"] = "mixamorig:Spine2";
  // Here that leaves the chest, which is required, without a joint: the error names it.
  map = match_joints(mixamo_like_skeleton(), model, &overrides);
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error(), Catch::Contains("Chest") && Catch::Contains("joint map"));
  overrides.model_to_source["Chest"] = "mixamorig:Spine1";
  map = match_joints(mixamo_like_skeleton(), model, &overrides);
  REQUIRE(map.ok());
  CHECK(map->model_to_source.at("Spine") == "mixamorig:Spine2");
  REQUIRE(Retargeter::create(mixamo_like_skeleton(), model, *map).ok());
}

TEST_CASE("Round trip source -> model -> source keeps every joint within 1 cm") {
  const Skeleton model = model_like_skeleton();
  // Expected: float rounding only, far below the 1 cm the issue asks for.
  constexpr float kToleranceM = 0.01f;
  SECTION("Mixamo-like T-pose with fingers") {
    const Clip input = swinging_clip(mixamo_like_skeleton(), 40);
    CHECK(max_joint_distance(input, round_trip(input, model)) < kToleranceM);
  }
  SECTION("CMU-like A-pose with zero-length helpers") {
    const Clip input = swinging_clip(cmu_like_skeleton(), 40);
    CHECK(max_joint_distance(input, round_trip(input, model)) < kToleranceM);
  }
  SECTION("glTF-like Z-up armature with rest rotations") {
    const Clip input = swinging_clip(gltf_like_skeleton(), 40);
    CHECK(max_joint_distance(input, round_trip(input, model)) < kToleranceM);
  }
  SECTION("the model skeleton onto itself") {
    const Clip input = swinging_clip(model, 40);
    CHECK(max_joint_distance(input, round_trip(input, model)) < 1e-4f);
  }
}

TEST_CASE("Retargeting a skeleton onto itself changes nothing") {
  const Skeleton model = model_like_skeleton();
  const Clip input = swinging_clip(model, 10);
  Result<JointMap> map = match_joints(model, model);
  REQUIRE(map.ok());
  Result<Retargeter> rt = Retargeter::create(model, model, *map);
  REQUIRE(rt.ok());
  CHECK(rt->scale() == Approx(1.0f));
  Result<Clip> out = rt->to_model(input);
  REQUIRE(out.ok());
  CHECK(max_joint_distance(input, *out) < 1e-5f);
}

TEST_CASE("Retargeted bones point where the source bones point, scaled by leg length") {
  const Skeleton model = model_like_skeleton();
  // Single bones only, each moved by the joint mapped to its start. (In the CMU skeleton the
  // chest -> neck bone is moved by the zero-length Neck helper, not by the mapped Spine1.)
  for (const Skeleton& source :
       {mixamo_like_skeleton(), cmu_like_skeleton(), gltf_like_skeleton()}) {
    const bool chest_moves_neck = source.find("Neck1") < 0;
    const Clip input = swinging_clip(source, 12);
    Result<JointMap> map = match_joints(source, model);
    REQUIRE(map.ok());
    Result<Retargeter> rt = Retargeter::create(source, model, *map);  // floor at y = 0
    REQUIRE(rt.ok());
    Result<Clip> out = rt->to_model(input);
    REQUIRE(out.ok());
    // Bone directions: upper arm -> forearm, thigh -> knee, foot -> toe, hips -> neck.
    const std::vector<std::pair<std::string, std::string>> bones = {
        {"UpperArm_L", "LowerArm_L"}, {"LowerArm_R", "Hand_R"}, {"UpperLeg_L", "LowerLeg_L"},
        {"Foot_R", "Toes_R"},         {"Chest", "Neck"},        {"Neck", "Head"}};
    for (int f : {0, 5, 11}) {
      for (const auto& [a, b] : bones) {
        if (a == "Chest" && !chest_moves_neck) continue;
        const glm::vec3 dm = world_of(*out, f, b) - world_of(*out, f, a);
        const glm::vec3 ds = world_of(input, f, map->model_to_source.at(b)) -
                             world_of(input, f, map->model_to_source.at(a));
        INFO(a << " -> " << b << " at frame " << f);
        CHECK(glm::dot(glm::normalize(dm), glm::normalize(ds)) > 0.9999f);
      }
      // The root path is the source's hips path times the scale (floor at 0).
      const glm::vec3 hips_s = world_of(input, f, map->model_to_source.at("Hips"));
      const glm::vec3 hips_m = world_of(*out, f, "Hips");
      CHECK(glm::length(hips_m - rt->scale() * hips_s) < 1e-5f);
    }
  }
}

TEST_CASE("The source floor comes from the reference clip's lowest foot") {
  const Skeleton model = model_like_skeleton();
  Clip input = swinging_clip(mixamo_like_skeleton(), 10);
  for (glm::vec3& t : input.root_translations) t.y += 0.5f;  // standing on a floor at ~0.5
  Result<JointMap> map = match_joints(input.skeleton, model);
  REQUIRE(map.ok());
  Result<Retargeter> rt = Retargeter::create(input.skeleton, model, *map, &input);
  REQUIRE(rt.ok());
  float lowest = 1e9f;
  for (int f = 0; f < input.num_frames(); ++f) {
    for (const char* j : {"mixamorig:LeftFoot", "mixamorig:LeftToeBase", "mixamorig:RightFoot",
                          "mixamorig:RightToeBase"}) {
      lowest = std::min(lowest, world_of(input, f, j).y);
    }
  }
  CHECK(rt->source_floor_y_m() == Approx(lowest).margin(1e-6));
  Result<Clip> out = rt->to_model(input);
  REQUIRE(out.ok());
  float model_lowest = 1e9f;
  for (int f = 0; f < out->num_frames(); ++f) {
    for (const char* j : {"Foot_L", "Toes_L", "Foot_R", "Toes_R"}) {
      model_lowest = std::min(model_lowest, world_of(*out, f, j).y);
    }
  }
  // Bone directions agree, so the model's feet come down to the floor too; within 5 cm, as
  // foot proportions differ between the skeletons.
  CHECK(std::abs(model_lowest) < 0.05f);
}

TEST_CASE("Round trip keeps every joint within 1 cm on the interchange files") {
  SKIP_WITHOUT_SHARED_DATA("interchange");
  const Skeleton model = model_like_skeleton();
  for (const char* name : {"131_01.bvh", "neutral_01_000.bvh", "old_13_000.bvh",
                           "strutting_01_000.bvh", "m21_walk.bvh", "CesiumMan.gltf"}) {
    INFO(name);
    Result<Clip> input = read_motion((shared_data() / "interchange" / name).string());
    REQUIRE(input.ok());
    const Clip back = round_trip(*input, model);
    CHECK(max_joint_distance(*input, back) < 0.01f);
    // On the model the character stands at the model's size: hips at leg height over the
    // floor, feet on it (sane scale and up axis).
    Result<JointMap> map = match_joints(input->skeleton, model);
    REQUIRE(map.ok());
    Result<Retargeter> rt = Retargeter::create(input->skeleton, model, *map, &*input);
    REQUIRE(rt.ok());
    Result<Clip> on_model = rt->to_model(*input);
    REQUIRE(on_model.ok());
    const glm::vec3 hips = world_of(*on_model, 0, "Hips");
    CHECK(hips.y > 0.6f);
    CHECK(hips.y < 1.1f);
    float lowest = 1e9f;
    for (const char* foot : {"Toes_L", "Toes_R", "Foot_L", "Foot_R"}) {
      lowest = std::min(lowest, world_of(*on_model, 0, foot).y);
    }
    CHECK(lowest > -0.05f);
    CHECK(lowest < 0.2f);
  }
}

namespace {

// World position of a model joint, and of the same joint's forward coordinate.
float lowest_foot_y(const Clip& model_clip) {
  float lowest = 1e9f;
  for (int f = 0; f < model_clip.num_frames(); ++f) {
    for (const char* foot : {"Toes_L", "Toes_R", "Foot_L", "Foot_R"}) {
      lowest = std::min(lowest, world_of(model_clip, f, foot).y);
    }
  }
  return lowest;
}

}  // namespace

TEST_CASE("Every rig convention walks on the model and comes back within 1 cm") {
  const Skeleton model = model_like_skeleton();
  for (const Convention& c : conventions()) {
    INFO(c.name);
    const Rig rig = build_rig(c.spec);
    const Clip walk = walk_clip(rig, 30);
    REQUIRE(walk.validate().empty());
    Result<JointMap> map = match_joints(rig.skeleton, model);
    INFO((map.ok() ? std::string() : map.error()));
    REQUIRE(map.ok());
    Result<Retargeter> rt = Retargeter::create(rig.skeleton, model, *map, &walk);
    REQUIRE(rt.ok());
    Result<Clip> on_model = rt->to_model(walk);
    REQUIRE(on_model.ok());
    REQUIRE(on_model->validate().empty());
    // Standing upright on the model (Z-up rigs turned), at the model's size, feet down.
    const glm::vec3 hips = world_of(*on_model, 0, "Hips");
    CHECK(hips.y > 0.7f);
    CHECK(hips.y < 1.1f);
    CHECK(world_of(*on_model, 0, "Head").y > hips.y + 0.4f);
    CHECK(std::abs(lowest_foot_y(*on_model)) < 0.05f);
    // The walk goes forward on the model as in the source; the left foot leads where the
    // source's left foot leads (a quarter stride in: left thigh forward).
    const glm::vec3 travel = on_model->root_translations.back() - on_model->root_translations[0];
    const glm::vec3 source_travel =
        rt->source_up_rotation() * (walk.root_translations.back() - walk.root_translations[0]);
    CHECK(glm::dot(glm::normalize(travel), glm::normalize(source_travel)) > 0.999f);
    const glm::vec3 ahead = glm::normalize(source_travel);
    const float lead =
        glm::dot(world_of(*on_model, 7, "Foot_L") - world_of(*on_model, 7, "Foot_R"), ahead);
    CHECK(lead > 0.1f);
    const glm::vec3 left_hand = world_of(*on_model, 0, "Hand_L") - hips;
    const glm::vec3 left_axis = glm::cross(glm::vec3(0, 1, 0), ahead);
    CHECK(glm::dot(left_hand, left_axis) > 0.1f);

    Result<Clip> back = rt->to_source(*on_model, walk);
    REQUIRE(back.ok());
    CHECK(max_joint_distance(walk, *back) < 0.01f);
    // With the input's poses kept (the editor's slider), the same to the bit, Z-up rigs too.
    Result<Clip> kept = rt->to_source(*on_model, walk, rt->input_poses(walk));
    REQUIRE(kept.ok());
    CHECK(kept->local_rotations == back->local_rotations);
    CHECK(kept->root_translations == back->root_translations);
    CHECK(kept->local_translations == back->local_translations);
  }
}

TEST_CASE("Synthesized toes sit ahead of the foot on the floor and are never written back") {
  const Skeleton model = model_like_skeleton();
  const Rig rig = build_rig(neuron_spec());
  const Clip walk = walk_clip(rig, 10);
  Result<JointMap> map = match_joints(rig.skeleton, model);
  REQUIRE(map.ok());
  CHECK(map->model_to_source.count("Toes_L") == 0);
  Result<Retargeter> rt = Retargeter::create(rig.skeleton, model, *map, &walk);
  REQUIRE(rt.ok());
  CHECK(rt->source_of(model.find("Toes_L")) < 0);
  Result<Clip> on_model = rt->to_model(walk);
  REQUIRE(on_model.ok());
  const glm::vec3 toe = world_of(*on_model, 0, "Toes_L"), foot = world_of(*on_model, 0, "Foot_L");
  CHECK(toe.z - foot.z > 0.05f);  // the rig faces +Z
  CHECK(toe.y < foot.y);
  // Changing the model's toes changes nothing on the source: there is no joint to take it.
  Clip changed = *on_model;
  const int toes = model.find("Toes_L");
  for (int f = 0; f < changed.num_frames(); ++f) {
    changed.rotations(f)[toes] = glm::angleAxis(1.0f, glm::vec3(1, 0, 0));
  }
  Result<Clip> a = rt->to_source(*on_model, walk), b = rt->to_source(changed, walk);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(max_joint_distance(*a, *b) == 0.0f);
}

TEST_CASE("A Z-up rig stands along +Y on the model and keeps Z up when written back") {
  const Skeleton model = model_like_skeleton();
  const Rig rig = build_rig(reallusion_spec(true));
  const Clip walk = walk_clip(rig, 12);
  Result<JointMap> map = match_joints(rig.skeleton, model);
  REQUIRE(map.ok());
  Result<Retargeter> rt = Retargeter::create(rig.skeleton, model, *map, &walk);
  REQUIRE(rt.ok());
  CHECK(glm::length(rt->source_up_rotation() * glm::vec3(0, 0, 1) - glm::vec3(0, 1, 0)) < 1e-5f);
  Result<Clip> on_model = rt->to_model(walk);
  REQUIRE(on_model.ok());
  Result<Clip> back = rt->to_source(*on_model, walk);
  REQUIRE(back.ok());
  CHECK(world_of(*back, 5, "CC_Base_Head").z > 1.4f);
  // A Y-up rig is left as it is.
  const Rig y_up = build_rig(mixamo_spec(""));
  Result<Retargeter> plain =
      Retargeter::create(y_up.skeleton, model, *match_joints(y_up.skeleton, model));
  REQUIRE(plain.ok());
  CHECK(plain->source_up_rotation() == glm::quat(1, 0, 0, 0));
}

TEST_CASE("upright_rotation turns a Z-up body to stand along +Y, and nothing else") {
  for (const Convention& c : conventions()) {
    INFO(c.name);
    const Rig rig = build_rig(c.spec);
    const Clip walk = walk_clip(rig, 12);
    const glm::quat upright = upright_rotation(walk);
    CHECK(glm::length(upright * rig.up - glm::vec3(0, 1, 0)) < 1e-5f);
    // The same from the rest pose alone, given the hips and the head.
    Result<HumanoidRoles> roles = find_humanoid_roles(rig.skeleton);
    REQUIRE(roles.ok());
    const glm::quat at_rest =
        upright_rotation(rig.skeleton, roles->joint[kRoleHips], roles->joint[kRoleHead], nullptr);
    CHECK(glm::length(at_rest * rig.up - glm::vec3(0, 1, 0)) < 1e-5f);
  }
  // Head below the hips along Z (upside down in a Z-up file): turned the other way.
  Rig rig = build_rig(unreal_spec());
  Clip flipped = walk_clip(rig, 4);
  const glm::quat half = glm::angleAxis(3.14159265f, glm::vec3(1, 0, 0));
  for (int f = 0; f < flipped.num_frames(); ++f) {
    flipped.rotations(f)[0] = half * flipped.rotations(f)[0];
    flipped.root_translations[f] = half * flipped.root_translations[f];
  }
  CHECK(glm::length(upright_rotation(flipped) * glm::vec3(0, 0, -1) - glm::vec3(0, 1, 0)) < 1e-5f);
  // Not a humanoid, or roles out of range: identity.
  CHECK(upright_rotation(Clip{}) == glm::quat(1, 0, 0, 0));
  CHECK(upright_rotation(rig.skeleton, -1, 3, nullptr) == glm::quat(1, 0, 0, 0));
  CHECK(upright_rotation(rig.skeleton, 0, rig.skeleton.num_joints(), nullptr) ==
        glm::quat(1, 0, 0, 0));
}

namespace {

// The model-like skeleton's knees and toes as hinges about their local Z (its left at rest).
std::vector<glm::vec3> model_like_hinges(const Skeleton& model) {
  std::vector<glm::vec3> axes(model.num_joints(), glm::vec3(0.0f));
  for (const char* name : {"LowerLeg_L", "LowerLeg_R", "Toes_L", "Toes_R"}) {
    axes[model.find(name)] = glm::vec3(0, 0, 1);
  }
  return axes;
}

// A rig's walk whose knees also turn a little about the shin and about the forward axis, as a
// foreign rig's knees do (the data's never do), and whose toes turn about the shin.
Clip walk_with_loose_knees(const Rig& rig, int frames) {
  Clip walk = walk_clip(rig, frames);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < walk.num_joints(); ++j) {
      const Part part = rig.part[j];
      if (part != Part::kCalf && part != Part::kToe) continue;
      const float t = static_cast<float>(f) / frames;
      const glm::quat loose =
          glm::angleAxis(0.09f + 0.05f * std::sin(7.0f * t), glm::vec3(0, 1, 0)) *
          glm::angleAxis(0.06f, glm::vec3(0, 0, 1));
      walk.rotations(f)[j] = glm::normalize(walk.rotations(f)[j] * loose);
    }
  }
  return walk;
}

float bend_deg(const std::vector<glm::vec3>& p, int hip, int knee, int ankle) {
  const glm::vec3 a = glm::normalize(p[hip] - p[knee]), b = glm::normalize(p[ankle] - p[knee]);
  return 180.0f - glm::degrees(std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f)));
}

}  // namespace

TEST_CASE(
    "Hinge joints turn about their axis only, and hip, knee and ankle land where they would have") {
  const Skeleton model = model_like_skeleton();
  const std::vector<glm::vec3> axes = model_like_hinges(model);
  for (const Convention& c : conventions()) {
    INFO(c.name);
    const Rig rig = build_rig(c.spec);
    const Clip walk = walk_with_loose_knees(rig, 30);
    const Retargeter loose = retargeter_for(walk, model);
    Retargeter hinged = loose;
    REQUIRE(hinged.set_hinge_axes(axes));
    Result<Clip> as_turned = loose.to_model(walk);
    Result<Clip> as_hinges = hinged.to_model(walk);
    REQUIRE(as_turned.ok());
    REQUIRE(as_hinges.ok());
    REQUIRE(as_hinges->validate().empty());
    const int nm = model.num_joints();
    std::vector<glm::vec3> pa(nm), pb(nm);
    std::vector<glm::quat> ra(nm), rb(nm);
    float off_axis_before = 0.0f;
    int bent_frames = 0;
    for (int f = 0; f < walk.num_frames(); ++f) {
      forward_kinematics(*as_turned, f, pa, ra);
      forward_kinematics(*as_hinges, f, pb, rb);
      for (const char* side : {"_L", "_R"}) {
        const int hip = model.find(std::string("UpperLeg") + side);
        const int knee = model.find(std::string("LowerLeg") + side);
        const int ankle = model.find(std::string("Foot") + side);
        const int toes = model.find(std::string("Toes") + side);
        for (int j : {knee, toes}) {
          const glm::quat q = as_hinges->rotations(f)[j], before = as_turned->rotations(f)[j];
          CHECK(std::abs(q.x) < 1e-5f);
          CHECK(std::abs(q.y) < 1e-5f);
          off_axis_before = std::max({off_axis_before, std::abs(before.x), std::abs(before.y)});
        }
        // The ankle keeps its place and its turn; the knee its place where the leg bends.
        CHECK(glm::length(pb[ankle] - pa[ankle]) < 1e-4f);
        CHECK(glm::length(pb[hip] - pa[hip]) < 1e-5f);
        CHECK(std::abs(glm::dot(rb[ankle], ra[ankle])) > 1.0f - 1e-6f);
        if (bend_deg(pa, hip, knee, ankle) > 15.0f) {
          ++bent_frames;
          CHECK(glm::length(pb[knee] - pa[knee]) < 1e-4f);
        }
      }
    }
    CHECK(off_axis_before > 0.02f);  // the loose knees and toes did turn off their axes
    CHECK(bent_frames > 10);

    // The way back: the input itself again, and a change on the model reaches the source.
    Result<Clip> back = hinged.to_source(*as_hinges, walk);
    REQUIRE(back.ok());
    CHECK(max_joint_distance(walk, *back) < 1e-4f);
    Clip bent = *as_hinges;
    const int knee_l = model.find("LowerLeg_L");
    for (int f = 0; f < bent.num_frames(); ++f) {
      bent.rotations(f)[knee_l] =
          glm::normalize(bent.rotations(f)[knee_l] * glm::angleAxis(0.35f, glm::vec3(0, 0, 1)));
    }
    Result<Clip> bent_back = hinged.to_source(bent, walk);
    REQUIRE(bent_back.ok());
    // With the input's poses kept (the editor's slider), the same to the bit.
    Result<Clip> kept = hinged.to_source(bent, walk, hinged.input_poses(walk));
    REQUIRE(kept.ok());
    CHECK(kept->local_rotations == bent_back->local_rotations);
    CHECK(kept->root_translations == bent_back->root_translations);
    // The source's shin (through a segmented one's undriven half too) turns by the same 20 degrees.
    const int s_knee = hinged.source_of(knee_l), s_ankle = hinged.source_of(model.find("Foot_L"));
    REQUIRE(s_knee >= 0);
    REQUIRE(s_ankle >= 0);
    std::vector<glm::vec3> ps(walk.num_joints()), pt(walk.num_joints());
    std::vector<glm::quat> rs(walk.num_joints()), rt(walk.num_joints());
    forward_kinematics(walk, 5, ps, rs);
    forward_kinematics(*bent_back, 5, pt, rt);
    const glm::vec3 shin_in = ps[s_ankle] - ps[s_knee], shin_out = pt[s_ankle] - pt[s_knee];
    const float turned = glm::degrees(std::acos(
        std::clamp(glm::dot(glm::normalize(shin_in), glm::normalize(shin_out)), -1.0f, 1.0f)));
    CHECK(turned == Approx(20.05f).margin(1.0f));
  }
}

TEST_CASE("set_hinge_axes refuses the root and a size other than the model's") {
  const Skeleton model = model_like_skeleton();
  const Clip input = swinging_clip(mixamo_like_skeleton(), 5);
  Retargeter rt = retargeter_for(input, model);
  Result<Clip> before = rt.to_model(input);
  REQUIRE(before.ok());
  CHECK_FALSE(rt.set_hinge_axes(std::vector<glm::vec3>(3, glm::vec3(0, 0, 1))));
  std::vector<glm::vec3> root(model.num_joints(), glm::vec3(0.0f));
  root[0] = glm::vec3(0, 0, 1);
  CHECK_FALSE(rt.set_hinge_axes(root));
  // Refused: nothing changed.
  Result<Clip> after = rt.to_model(input);
  REQUIRE(after.ok());
  CHECK(max_joint_distance(*before, *after) == 0.0f);
  CHECK(rt.set_hinge_axes({}));
}

TEST_CASE(
    "The hips twist by the thighs' left and the chest by the shoulders' when the two differ at "
    "rest") {
  // bandai2's model skeleton at rest has its thighs beside the hips along one axis and its
  // shoulders beside the chest along another, a quarter turn apart (its data's spine always
  // turns that quarter). This one does the same: thighs along -+Y, shoulders along +-Z.
  Skeleton model = model_like_skeleton();
  for (const char* side : {"_L", "_R"}) {
    const int thigh = model.find(std::string("UpperLeg") + side);
    const float s = side[1] == 'L' ? 1.0f : -1.0f;
    model.rest_offsets[thigh] = glm::vec3(-0.05f, -0.09f * s, 0.0f);
  }
  const Rig rig = build_rig(conventions()[0].spec);  // Mixamo, T-pose, Y up, facing +Z
  const Clip walk = walk_clip(rig, 10);
  Retargeter rt = retargeter_for(walk, model);
  Result<Clip> on_model = rt.to_model(walk);
  REQUIRE(on_model.ok());
  const glm::vec3 left = glm::cross(rig.up, rig.forward);
  for (int f = 0; f < on_model->num_frames(); f += 3) {
    INFO("frame " << f);
    const glm::vec3 hips = world_of(*on_model, f, "Hips");
    // Each thigh and upper arm sits on its own side, across the body, as in the source.
    for (const char* joint : {"UpperLeg_L", "UpperArm_L"}) {
      INFO(joint);
      glm::vec3 d = world_of(*on_model, f, joint) - hips;
      d.y = 0.0f;
      CHECK(glm::dot(glm::normalize(d), left) > 0.97f);
    }
    Result<Clip> back = rt.to_source(*on_model, walk);
    REQUIRE(back.ok());
    CHECK(max_joint_distance(walk, *back) < 1e-4f);
  }
}
