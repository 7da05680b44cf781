#include "core/motion/humanoid_match.h"

#include <catch2/catch.hpp>

#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/core/motion/humanoid_rigs.h"

using namespace styleerd;
using namespace styleerd::test;

namespace {

HumanoidRoles roles_of(const Skeleton& s) {
  Result<HumanoidRoles> roles = find_humanoid_roles(s);
  INFO((roles.ok() ? std::string() : roles.error()));
  REQUIRE(roles.ok());
  return *roles;
}

std::string joint_of(const Skeleton& s, const HumanoidRoles& r, int role) {
  return r.joint[role] >= 0 ? s.names[r.joint[role]] : std::string("(none)");
}

}  // namespace

TEST_CASE("find_humanoid_roles refuses what is not a humanoid biped") {
  SECTION("a prop with one joint") {
    Skeleton prop;
    prop.add_joint("Cube", kNoParent, {0, 0, 0});
    Result<HumanoidRoles> r = find_humanoid_roles(prop);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::StartsWith("not a humanoid biped: it has 1 joint;"));
  }
  SECTION("a two-bone rig (RiggedSimple-like)") {
    Skeleton two;
    const int bone = two.add_joint("Bone", kNoParent, {0, 0, 0});
    two.add_joint("Bone.001", bone, {0, 0, 2});
    Result<HumanoidRoles> r = find_humanoid_roles(two);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::StartsWith("not a humanoid biped: it has 2 joints;"));
  }
  SECTION("a quadruped named like the Khronos Fox, and one with human names") {
    for (bool human : {false, true}) {
      INFO("human names " << human);
      Result<HumanoidRoles> r = find_humanoid_roles(quadruped_skeleton(human));
      REQUIRE_FALSE(r.ok());
      CHECK_THAT(r.error(), Catch::StartsWith("not a humanoid biped: its legs are at 9") &&
                                Catch::Contains("four legs"));
    }
  }
  SECTION("a torso without legs") {
    Skeleton torso = build_rig(mixamo_spec("")).skeleton;
    Skeleton cut;
    for (int j = 0; j < torso.num_joints(); ++j) {
      const std::string& n = torso.names[j];
      if (n.find("Leg") != std::string::npos || n.find("Foot") != std::string::npos ||
          n.find("Toe") != std::string::npos) {
        continue;
      }
      cut.add_joint(n, torso.parents[j] < 0 ? kNoParent : cut.find(torso.names[torso.parents[j]]),
                    torso.rest_offsets[j]);
    }
    Result<HumanoidRoles> r = find_humanoid_roles(cut);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::StartsWith("not a humanoid biped: no two legs"));
  }
  SECTION("arms that hang to the feet") {
    Skeleton ape = build_rig(mixamo_spec("")).skeleton;
    for (int j = 0; j < ape.num_joints(); ++j) {
      if (ape.names[j] == "LeftForeArm" || ape.names[j] == "RightForeArm")
        ape.rest_offsets[j] = {0, -0.6f, 0};
      if (ape.names[j] == "LeftHand" || ape.names[j] == "RightHand")
        ape.rest_offsets[j] = {0, -0.55f, 0};
      if (ape.names[j] == "LeftArm" || ape.names[j] == "RightArm") {
        ape.rest_offsets[j].y = -0.1f;
      }
    }
    Result<HumanoidRoles> r = find_humanoid_roles(ape);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::StartsWith("not a humanoid biped: its arms reach down"));
  }
}

TEST_CASE("find_humanoid_roles maps Mixamo with any prefix, eyes and HeadTop_End") {
  for (const std::string prefix : {"", "mixamorig:", "mixamorig7:", "Armature|mixamorig1:"}) {
    INFO(prefix);
    const Skeleton s = build_rig(mixamo_spec(prefix)).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleHips) == prefix + "Hips");
    CHECK(joint_of(s, r, kRoleSpine) == prefix + "Spine");
    CHECK(joint_of(s, r, kRoleChest) == prefix + "Spine2");  // not the head (the eyes)
    CHECK(joint_of(s, r, kRoleNeck) == prefix + "Neck");
    CHECK(joint_of(s, r, kRoleHead) == prefix + "Head");
    CHECK(joint_of(s, r, kRoleShoulderL) == prefix + "LeftShoulder");
    CHECK(joint_of(s, r, kRoleUpperArmL) == prefix + "LeftArm");
    CHECK(joint_of(s, r, kRoleLowerArmR) == prefix + "RightForeArm");
    CHECK(joint_of(s, r, kRoleHandR) == prefix + "RightHand");
    CHECK(joint_of(s, r, kRoleUpperLegL) == prefix + "LeftUpLeg");
    CHECK(joint_of(s, r, kRoleLowerLegR) == prefix + "RightLeg");
    CHECK(joint_of(s, r, kRoleToesL) == prefix + "LeftToeBase");
    CHECK(r.method[kRoleHandL] == MatchMethod::kName);
    CHECK(r.method[kRoleChest] == MatchMethod::kName);  // "Spine2" says spine
  }
}

TEST_CASE("find_humanoid_roles maps Reallusion CC3 and CC4 past twist and share bones, Z up") {
  for (bool cc4 : {false, true}) {
    INFO("cc4 " << cc4);
    const Skeleton s = build_rig(reallusion_spec(cc4)).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleHips) == "CC_Base_Hip");
    CHECK(joint_of(s, r, kRoleSpine) == "CC_Base_Spine01");
    CHECK(joint_of(s, r, kRoleChest) == "CC_Base_Spine02");
    CHECK(joint_of(s, r, kRoleNeck) == "CC_Base_NeckTwist01");
    CHECK(joint_of(s, r, kRoleHead) == "CC_Base_Head");
    CHECK(joint_of(s, r, kRoleShoulderR) == "CC_Base_R_Clavicle");
    CHECK(joint_of(s, r, kRoleUpperArmL) == "CC_Base_L_Upperarm");
    CHECK(joint_of(s, r, kRoleLowerArmL) == "CC_Base_L_Forearm");
    CHECK(joint_of(s, r, kRoleUpperLegR) == "CC_Base_R_Thigh");
    CHECK(joint_of(s, r, kRoleLowerLegL) == "CC_Base_L_Calf");
    CHECK(joint_of(s, r, kRoleFootL) == "CC_Base_L_Foot");
    CHECK(joint_of(s, r, kRoleToesR) == "CC_Base_R_ToeBase");
  }
}

TEST_CASE("find_humanoid_roles maps the Unreal mannequin, ignoring its IK bones") {
  const Skeleton s = build_rig(unreal_spec()).skeleton;
  const HumanoidRoles r = roles_of(s);
  CHECK(joint_of(s, r, kRoleHips) == "pelvis");
  CHECK(joint_of(s, r, kRoleSpine) == "spine_01");
  CHECK(joint_of(s, r, kRoleChest) == "spine_05");
  CHECK(joint_of(s, r, kRoleNeck) == "neck_01");
  CHECK(joint_of(s, r, kRoleShoulderL) == "clavicle_l");
  CHECK(joint_of(s, r, kRoleUpperArmL) == "upperarm_l");
  CHECK(joint_of(s, r, kRoleLowerArmR) == "lowerarm_r");
  CHECK(joint_of(s, r, kRoleHandL) == "hand_l");
  CHECK(joint_of(s, r, kRoleUpperLegL) == "thigh_l");
  CHECK(joint_of(s, r, kRoleLowerLegL) == "calf_l");
  CHECK(joint_of(s, r, kRoleFootR) == "foot_r");
  CHECK(joint_of(s, r, kRoleToesR) == "ball_r");
}

TEST_CASE("find_humanoid_roles maps VRM, Rigify, HumanIK, Rokoko and Xsens") {
  {
    const Skeleton s = build_rig(vrm_spec()).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleHips) == "J_Bip_C_Hips");
    CHECK(joint_of(s, r, kRoleChest) == "J_Bip_C_UpperChest");
    CHECK(joint_of(s, r, kRoleUpperLegL) == "J_Bip_L_UpperLeg");
    CHECK(joint_of(s, r, kRoleShoulderR) == "J_Bip_R_Shoulder");
    CHECK(joint_of(s, r, kRoleToesL) == "J_Bip_L_ToeBase");
  }
  {
    const Skeleton s = build_rig(rigify_spec()).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleHips) == "DEF-spine");
    CHECK(joint_of(s, r, kRoleSpine) == "DEF-spine.001");
    CHECK(joint_of(s, r, kRoleChest) == "DEF-spine.003");
    CHECK(joint_of(s, r, kRoleNeck) == "DEF-spine.004");
    CHECK(joint_of(s, r, kRoleHead) == "DEF-spine.006");
    CHECK(r.method[kRoleHead] == MatchMethod::kStructure);
    CHECK(joint_of(s, r, kRoleUpperArmL) == "DEF-upper_arm.L");  // not its .001 segment
    CHECK(joint_of(s, r, kRoleLowerArmL) == "DEF-forearm.L");
    CHECK(joint_of(s, r, kRoleUpperLegR) == "DEF-thigh.R");
    CHECK(joint_of(s, r, kRoleLowerLegR) == "DEF-shin.R");
    CHECK(joint_of(s, r, kRoleFootR) == "DEF-foot.R");
  }
  {
    const Skeleton s = build_rig(humanik_spec()).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleHips) == "Character1_Hips");
    CHECK(joint_of(s, r, kRoleChest) == "Character1_Spine3");
    CHECK(joint_of(s, r, kRoleUpperArmL) == "Character1_LeftArm");  // not LeftArmRoll
    CHECK(joint_of(s, r, kRoleLowerLegR) == "Character1_RightLeg");
  }
  {
    const Skeleton s = build_rig(rokoko_spec()).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleUpperLegL) == "LeftThigh");
    CHECK(joint_of(s, r, kRoleLowerLegL) == "LeftShin");
    CHECK(joint_of(s, r, kRoleToesL) == "LeftToe");
    CHECK(joint_of(s, r, kRoleChest) == "Spine4");
  }
  {
    const Skeleton s = build_rig(xsens_spec()).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleHips) == "Pelvis");
    CHECK(joint_of(s, r, kRoleSpine) == "L5");  // a vertebra, not a left joint
    CHECK(joint_of(s, r, kRoleChest) == "T8");
    CHECK(joint_of(s, r, kRoleUpperLegR) == "RightUpperLeg");
  }
}

TEST_CASE("find_humanoid_roles leaves missing toes, neck and spine to be synthesized") {
  {
    const Skeleton s = build_rig(neuron_spec()).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleFootL) == "LeftFoot");
    CHECK(r.joint[kRoleToesL] < 0);
    CHECK(r.method[kRoleToesL] == MatchMethod::kSynthesized);
    CHECK(joint_of(s, r, kRoleHandR) == "RightHand");
  }
  {
    const Skeleton s = build_rig(cgspeed_no_toes_spec()).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleSpine) == "Chest");
    CHECK(joint_of(s, r, kRoleChest) == "Chest2");
    CHECK(r.joint[kRoleNeck] < 0);
    CHECK(joint_of(s, r, kRoleShoulderL) == "LeftCollar");
    CHECK(joint_of(s, r, kRoleUpperArmL) == "LeftShoulder");
    CHECK(joint_of(s, r, kRoleHandL) == "LeftWrist");
    CHECK(joint_of(s, r, kRoleUpperLegL) == "LeftHip");
    CHECK(joint_of(s, r, kRoleFootR) == "RightAnkle");
    CHECK(r.joint[kRoleToesR] < 0);
  }
  for (int spines = 1; spines <= 5; ++spines) {
    INFO(spines << " spine joints");
    RigSpec spec = mixamo_spec("");
    spec.spine_count = spines;
    const Skeleton s = build_rig(spec).skeleton;
    const HumanoidRoles r = roles_of(s);
    CHECK(joint_of(s, r, kRoleChest) ==
          (spines == 1 ? std::string("Spine") : "Spine" + std::to_string(spines - 1)));
    CHECK((r.joint[kRoleSpine] < 0) == (spines == 1));
  }
}

TEST_CASE("find_humanoid_roles tells left from right by the facing direction when names cannot") {
  for (bool z_up : {false, true}) {
    INFO("z up " << z_up);
    RigSpec spec = nameless_spec();
    spec.z_up = z_up;
    const Rig rig = build_rig(spec);
    const Skeleton& s = rig.skeleton;
    const HumanoidRoles r = roles_of(s);
    for (int role = 0; role < kNumHumanoidRoles; ++role) {
      if (r.joint[role] >= 0) CHECK(r.method[role] == MatchMethod::kStructure);
    }
    // The builder puts the left side (side 0) on +X.
    CHECK(rig.side[r.joint[kRoleHandL]] == 0);
    CHECK(rig.side[r.joint[kRoleHandR]] == 1);
    CHECK(rig.side[r.joint[kRoleFootL]] == 0);
    CHECK(rig.part[r.joint[kRoleFootL]] == Part::kFoot);
    CHECK(rig.part[r.joint[kRoleToesR]] == Part::kToe);
    CHECK(rig.part[r.joint[kRoleLowerArmL]] == Part::kForeArm);
    CHECK(rig.part[r.joint[kRoleUpperLegR]] == Part::kThigh);
    CHECK(rig.part[r.joint[kRoleHead]] == Part::kHead);
    CHECK(rig.part[r.joint[kRoleNeck]] == Part::kNeck);
    CHECK(r.joint[kRoleSpine] < 0);
  }
  // Mirrored: the same rig facing -Z has its left on -X.
  Skeleton s = build_rig(nameless_spec()).skeleton;
  for (glm::vec3& o : s.rest_offsets) o = glm::vec3(-o.x, o.y, -o.z);
  const HumanoidRoles r = roles_of(s);
  CHECK(glm::vec3(s.rest_offsets[r.joint[kRoleUpperLegL]]).x < 0);
}

TEST_CASE("match_humanoid says how each model joint was chosen") {
  const Skeleton model = model_like_skeleton();
  const Skeleton source = build_rig(cgspeed_no_toes_spec()).skeleton;
  Result<HumanoidMatch> match = match_humanoid(source, model);
  REQUIRE(match.ok());
  REQUIRE(match->joints.size() == static_cast<size_t>(model.num_joints()));
  auto line = [&](const std::string& m) {
    for (const JointMatch& j : match->joints) {
      if (j.model_joint == m) return j;
    }
    FAIL("no line for " << m);
    return JointMatch{};
  };
  CHECK(line("Hand_L").source_joint == "LeftWrist");
  CHECK(line("Hand_L").method == MatchMethod::kName);
  CHECK(line("Toes_L").method == MatchMethod::kSynthesized);
  CHECK(line("Toes_L").source_joint.empty());
  CHECK(line("Toes_L").detail == "ahead of LeftAnkle");
  CHECK(line("Neck").detail == "between Chest2 and Head");
  CHECK(match->map.model_to_source.count("Toes_L") == 0);  // never written to a map file

  JointMap overrides;
  overrides.model_to_source["Chest"] = "Chest";
  overrides.model_to_source["Spine"] = "";
  Result<HumanoidMatch> given = match_humanoid(source, model, &overrides);
  REQUIRE(given.ok());
  CHECK(given->map.model_to_source.at("Chest") == "Chest");
  CHECK(given->map.model_to_source.count("Spine") == 0);
  for (const JointMatch& j : given->joints) {
    if (j.model_joint == "Chest") CHECK(j.method == MatchMethod::kGiven);
    // Given no joint, an optional role is synthesized (what the retargeter does with it).
    if (j.model_joint == "Spine") CHECK(j.method == MatchMethod::kSynthesized);
    if (j.model_joint == "Spine") CHECK(j.detail == "between Hips and Chest");
  }
}

TEST_CASE("match_humanoid maps a refused skeleton when a map gives every required joint") {
  const Skeleton model = model_like_skeleton();
  const Skeleton fox = quadruped_skeleton(true);
  JointMap map;
  for (const char* pair :
       {"Hips=Hips", "Chest=Chest", "Head=Head", "UpperArm_L=LeftArm", "LowerArm_L=LeftForeArm",
        "Hand_L=LeftHand", "UpperArm_R=RightArm", "LowerArm_R=RightForeArm", "Hand_R=RightHand",
        "UpperLeg_L=LeftUpLeg", "LowerLeg_L=LeftLeg", "Foot_L=LeftFoot", "UpperLeg_R=RightUpLeg",
        "LowerLeg_R=RightLeg", "Foot_R=RightFoot"}) {
    const std::string p = pair;
    map.model_to_source[p.substr(0, p.find('='))] = p.substr(p.find('=') + 1);
  }
  Result<HumanoidMatch> refused = match_humanoid(fox, model);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(), Catch::StartsWith("not a humanoid biped"));
  map.model_to_source.erase("Foot_R");
  refused = match_humanoid(fox, model, &map);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(), Catch::StartsWith("not a humanoid biped"));
  map.model_to_source["Foot_R"] = "RightFoot";
  Result<HumanoidMatch> given = match_humanoid(fox, model, &map);
  REQUIRE(given.ok());
  CHECK(given->map.model_to_source.at("Foot_R") == "RightFoot");
}

TEST_CASE("find_humanoid_roles reads the first frame where the rest pose says nothing") {
  // Rest on all fours (as bandai2's rest, with every bone along X, says nothing of a body);
  // the clip's first frame stands up: the spine turned up by 90 degrees.
  const Skeleton s = quadruped_skeleton(true);
  Clip clip;
  clip.skeleton = s;
  clip.resize(2);
  for (int f = 0; f < 2; ++f) {
    clip.root_translations[f] = s.rest_offsets[0];
    clip.rotations(f)[s.find("Spine")] = glm::angleAxis(-1.5707964f, glm::vec3(1, 0, 0));
  }
  Result<HumanoidRoles> at_rest = find_humanoid_roles(s);
  REQUIRE_FALSE(at_rest.ok());
  CHECK_THAT(at_rest.error(), Catch::StartsWith("not a humanoid biped"));
  Result<HumanoidRoles> posed = find_humanoid_roles(s, &clip);
  INFO((posed.ok() ? std::string() : posed.error()));
  REQUIRE(posed.ok());
  CHECK(joint_of(s, *posed, kRoleHandL) == "LeftHand");
  CHECK(joint_of(s, *posed, kRoleFootR) == "RightFoot");
  // A pose on another skeleton is not used.
  Clip other = clip;
  other.skeleton.names[0] = "Other";
  CHECK_FALSE(find_humanoid_roles(s, &other).ok());
  // The model's own skeleton is trusted whatever its rest.
  CHECK(find_model_roles(s).ok());
}

TEST_CASE("anatomy_warnings finds nothing in the automatic mapping of any fixture rig") {
  const Skeleton model = model_like_skeleton();
  for (const Convention& c : conventions()) {
    INFO(c.name);
    const Skeleton source = build_rig(c.spec).skeleton;
    Result<HumanoidMatch> match = match_humanoid(source, model);
    INFO((match.ok() ? std::string() : match.error()));
    REQUIRE(match.ok());
    const std::vector<std::string> warnings = anatomy_warnings(model, source, match->joints);
    INFO((warnings.empty() ? std::string() : warnings.front()));
    CHECK(warnings.empty());
  }
  CHECK(anatomy_warnings(model, model, match_humanoid(model, model)->joints).empty());
}

TEST_CASE("anatomy_warnings names the assignments no body has") {
  const Skeleton model = model_like_skeleton();
  const Skeleton source = build_rig(mixamo_spec("")).skeleton;
  auto warnings_with = [&](std::initializer_list<std::pair<const char*, const char*>> given) {
    JointMap map;
    for (const auto& [m, s] : given) map.model_to_source[m] = s;
    Result<HumanoidMatch> match = match_humanoid(source, model, &map);
    INFO((match.ok() ? std::string() : match.error()));
    REQUIRE(match.ok());
    return anatomy_warnings(model, source, match->joints);
  };
  SECTION("the chest on a shoulder: the neck and the other arm are outside it") {
    const std::vector<std::string> w = warnings_with({{"Chest", "LeftShoulder"}});
    REQUIRE_FALSE(w.empty());
    CHECK_THAT(w.front(), Catch::Contains("is not below Chest (LeftShoulder)"));
    bool neck = false, right = false;
    for (const std::string& line : w) {
      neck |= line.rfind("Neck (Neck) is not below Chest (LeftShoulder)", 0) == 0;
      right |= line.rfind("Shoulder_R (RightShoulder) is not below", 0) == 0;
    }
    CHECK(neck);
    CHECK(right);
  }
  SECTION("the hands swapped") {
    const std::vector<std::string> w =
        warnings_with({{"Hand_L", "RightHand"}, {"Hand_R", "LeftHand"}});
    REQUIRE(w.size() == 2);
    CHECK(w[0] ==
          "Hand_L (RightHand) is not below LowerArm_L (LeftForeArm) in the clip's hierarchy");
    CHECK(w[1] ==
          "Hand_R (LeftHand) is not below LowerArm_R (RightForeArm) in the clip's hierarchy");
  }
  SECTION("one source joint for two model joints") {
    const std::vector<std::string> w =
        warnings_with({{"LowerArm_L", "LeftForeArm"}, {"Hand_L", "LeftForeArm"}});
    REQUIRE(w.size() == 1);
    CHECK(w[0] == "LeftForeArm drives both LowerArm_L and Hand_L");
  }
  SECTION("a synthesized joint is skipped, its children checked against the joint above it") {
    CHECK(warnings_with({{"Shoulder_L", ""}}).empty());
  }
}
