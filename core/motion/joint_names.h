// What a joint's name says, the same way for every vendor: namespaces dropped
// ("mixamorig7:LeftArm", "Armature|hips"), words split at separators (: | . _ - space), case
// changes and digits ("CC_Base_L_UpperarmTwist01" -> cc base l upperarm twist 01), the body
// side (Left, L, l, .L, _r, Right ...) and whether the joint is a helper that never plays a
// body part (twist, roll, share, IK/FK, control, end, nub and similar joints).
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace styleerd {

enum class JointSide { kNone, kLeft, kRight };

struct JointName {
  std::vector<std::string> words;  // lower case, namespace dropped
  JointSide side = JointSide::kNone;
  bool helper = false;

  // True when a word is one of `terms`, also glued to a side letter ("lhand"), followed by
  // digits ("toe0", "spine01") or spelled as two words ("up leg" for "upleg").
  bool says(std::initializer_list<std::string_view> terms) const;
  // True for a Rigify-style segment of `first`: the same words and a last word "001".."009"
  // ("DEF-upper_arm.L.001" of "DEF-upper_arm.L"). "arm_2" is not a segment of "arm".
  bool is_segment_of(const JointName& first) const;
};

JointName parse_joint_name(std::string_view name);

}  // namespace styleerd
