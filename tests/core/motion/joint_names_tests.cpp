#include "core/motion/joint_names.h"

#include <catch2/catch.hpp>

using namespace styleerd;

TEST_CASE("parse_joint_name finds no side, helper or part in names that have none") {
  for (const char* name : {"", ":", "|||", "Hips", "joint_7", "L5", "T12", "Bone.001"}) {
    INFO(name);
    const JointName n = parse_joint_name(name);
    CHECK(n.side == JointSide::kNone);
    CHECK_FALSE(n.helper);
    CHECK_FALSE(n.says({"hand", "foot", "head"}));
  }
  CHECK(parse_joint_name("").words.empty());
}

TEST_CASE("parse_joint_name drops namespaces and splits words the same way for every vendor") {
  CHECK(parse_joint_name("mixamorig7:LeftUpLeg").words ==
        std::vector<std::string>{"left", "up", "leg"});
  CHECK(parse_joint_name("Armature|mixamorig:Hips").words == std::vector<std::string>{"hips"});
  CHECK(parse_joint_name("CC_Base_L_UpperarmTwist01").words ==
        std::vector<std::string>{"cc", "base", "l", "upperarm", "twist", "01"});
  CHECK(parse_joint_name("DEF-upper_arm.L.001").words ==
        std::vector<std::string>{"def", "upper", "arm", "l", "001"});
  CHECK(parse_joint_name("LHipJoint").words == std::vector<std::string>{"l", "hip", "joint"});
}

TEST_CASE("parse_joint_name reads sides from any separator and case") {
  for (const char* name : {"LeftArm", "thigh_l", "DEF-thigh.L", "J_Bip_L_UpperLeg",
                           "CC_Base_L_Foot", "LHipJoint", "Bip01 L Calf", "l_hand", "arm.left"}) {
    INFO(name);
    CHECK(parse_joint_name(name).side == JointSide::kLeft);
  }
  for (const char* name : {"RightArm", "thigh_r", "DEF-thigh.R", "J_Bip_R_UpperLeg", "R_Knee"}) {
    INFO(name);
    CHECK(parse_joint_name(name).side == JointSide::kRight);
  }
}

TEST_CASE("parse_joint_name marks twist, roll, share, IK and end joints as helpers") {
  for (const char* name :
       {"upperarm_twist_01_l", "LeftArmRoll", "CC_Base_L_KneeShareBone", "ik_foot_l",
        "mixamorig:HeadTop_End", "LeftToe_End", "Bip01 HeadNub", "MCH-thigh_ik.L", "ORG-spine"}) {
    INFO(name);
    CHECK(parse_joint_name(name).helper);
  }
  CHECK_FALSE(parse_joint_name("LeftForeArm").helper);
}

TEST_CASE("JointName::says matches glued sides, numbered words and two-word spellings") {
  CHECK(parse_joint_name("lhand").says({"hand"}));
  CHECK(parse_joint_name("Bip01 L Toe0").says({"toe"}));
  CHECK(parse_joint_name("LeftUpLeg").says({"upleg"}));
  CHECK(parse_joint_name("mixamorig:LeftToeBase").says({"toebase"}));
  CHECK_FALSE(parse_joint_name("Handle").says({"hand"}));
  CHECK_FALSE(parse_joint_name("LeftLeg").says({"upleg"}));
}

TEST_CASE("JointName::is_segment_of knows Rigify segments and nothing else") {
  CHECK(parse_joint_name("DEF-forearm.L.001").is_segment_of(parse_joint_name("DEF-forearm.L")));
  CHECK_FALSE(parse_joint_name("DEF-forearm.L").is_segment_of(parse_joint_name("DEF-forearm.L")));
  CHECK_FALSE(parse_joint_name("arm_joint_L_2").is_segment_of(parse_joint_name("arm_joint_L")));
  CHECK_FALSE(parse_joint_name("Spine01").is_segment_of(parse_joint_name("Spine")));
  CHECK_FALSE(parse_joint_name("DEF-shin.L.001").is_segment_of(parse_joint_name("DEF-thigh.L")));
}
