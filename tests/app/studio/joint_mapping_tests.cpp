// The Mapping panel's logic without a window: the rig key (same hierarchy, same key; a
// renamed, reparented, added or reordered joint, another), the maps remembered per rig (save,
// load, forget, a corrupt file), and checking a reassignment as stylizing would (the refusals
// carry the matcher's message).
#include "app/studio/joint_mapping.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/io/joint_map_file.h"
#include "tests/core/motion/humanoid_fixtures.h"
#include "tests/test_paths.h"

using namespace styleerd;
using namespace styleerd::studio;
namespace fs = std::filesystem;

namespace {

const JointMatch& row(const HumanoidMatch& match, const std::string& model_joint) {
  for (const JointMatch& j : match.joints)
    if (j.model_joint == model_joint) return j;
  FAIL("no row for " << model_joint);
  return match.joints.front();
}

}  // namespace

TEST_CASE("rig_key: the same hierarchy gives the same key, any other hierarchy another") {
  const Skeleton a = test::mixamo_like_skeleton();
  const std::string key = rig_key(a);
  CHECK(key.size() == 16);
  CHECK(key.find_first_not_of("0123456789abcdef") == std::string::npos);
  CHECK(rig_key(test::mixamo_like_skeleton()) == key);  // built again: same names, parents

  SECTION("the rest pose is not part of the key (the same rig in another pose or scale)") {
    Skeleton scaled = a;
    for (glm::vec3& o : scaled.rest_offsets) o *= 2.54f;
    CHECK(rig_key(scaled) == key);
  }
  SECTION("a renamed joint") {
    Skeleton renamed = a;
    renamed.names[5] = "mixamorig:Head2";
    CHECK(rig_key(renamed) != key);
    Skeleton other_case = a;
    other_case.names[0] = "mixamorig:hips";
    CHECK(rig_key(other_case) != key);
  }
  SECTION("a reparented joint") {
    Skeleton reparented = a;
    const int head = reparented.find("mixamorig:Head");
    REQUIRE(head > 1);
    reparented.parents[static_cast<size_t>(head)] = reparented.find("mixamorig:Spine2");
    CHECK(rig_key(reparented) != key);
  }
  SECTION("an added joint, and rigs that differ only in where a name is split") {
    Skeleton added = a;
    added.add_joint("mixamorig:Extra", 0, {0, 0, 0});
    CHECK(rig_key(added) != key);
    Skeleton ab_c, a_bc;
    ab_c.add_joint("ab", kNoParent, {0, 0, 0});
    ab_c.add_joint("c", 0, {0, 0, 0});
    a_bc.add_joint("a", kNoParent, {0, 0, 0});
    a_bc.add_joint("bc", 0, {0, 0, 0});
    CHECK(rig_key(ab_c) != rig_key(a_bc));
  }
  SECTION("other rigs of the fixtures") {
    CHECK(rig_key(test::cmu_like_skeleton()) != key);
    CHECK(rig_key(test::model_like_skeleton()) != rig_key(test::cmu_like_skeleton()));
  }
}

TEST_CASE("RigMapStore: save, load, forget, and a corrupt file") {
  const fs::path dir = test::temp_dir("studio-rig-maps");
  const RigMapStore store((dir / "joint_maps").string());
  const Skeleton rig = test::mixamo_like_skeleton();
  const Skeleton other = test::cmu_like_skeleton();
  REQUIRE(store.enabled());
  CHECK_FALSE(store.has(rig));
  Result<std::optional<JointMap>> none = store.load(rig);
  REQUIRE(none.ok());
  CHECK_FALSE(none->has_value());

  JointMap map;
  map.model_to_source["Chest"] = "mixamorig:Spine1";
  map.model_to_source["Spine"] = "";
  REQUIRE(store.save(rig, map).ok());  // creates the folder
  CHECK(store.has(rig));
  CHECK(store.path_for(rig) == (dir / "joint_maps" / (rig_key(rig) + ".json")).string());
  CHECK_FALSE(store.has(other));  // another rig has its own (none)
  Result<std::optional<JointMap>> loaded = store.load(rig);
  REQUIRE(loaded.ok());
  REQUIRE(loaded->has_value());
  CHECK((*loaded)->model_to_source == map.model_to_source);
  // The file is a joint map file like any other (styleerd stylize --map reads it).
  Result<JointMap> as_file = read_joint_map(store.path_for(rig));
  REQUIRE(as_file.ok());
  CHECK(as_file->model_to_source == map.model_to_source);

  REQUIRE(store.forget(rig).ok());
  CHECK_FALSE(store.has(rig));
  CHECK(store.forget(rig).ok());  // already gone: not an error
  none = store.load(rig);
  REQUIRE(none.ok());
  CHECK_FALSE(none->has_value());

  SECTION("a corrupt file is an error naming it, and forgetting it works") {
    std::ofstream(store.path_for(rig)) << "{\"joints\": {\"Chest\": 3";
    Result<std::optional<JointMap>> bad = store.load(rig);
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.error(), Catch::Contains("remembered joint map") &&
                                Catch::Contains(store.path_for(rig)) &&
                                Catch::Contains("not valid JSON"));
    REQUIRE(store.forget(rig).ok());
    CHECK(store.load(rig).ok());
  }
  SECTION("a file of the wrong shape") {
    std::ofstream(store.path_for(rig)) << "{\"joints\": [\"Chest\"]}";
    Result<std::optional<JointMap>> bad = store.load(rig);
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.error(), Catch::Contains(store.path_for(rig)));
  }
  SECTION("a folder that cannot be made") {
    std::ofstream(dir / "a_file") << "x";
    const RigMapStore blocked((dir / "a_file" / "joint_maps").string());
    const Status s = blocked.save(rig, map);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.error(), Catch::Contains("a_file"));
  }
  SECTION("without a settings folder nothing is remembered") {
    const RigMapStore off;
    CHECK_FALSE(off.enabled());
    CHECK_FALSE(off.has(rig));
    CHECK(off.load(rig).ok());
    CHECK_FALSE(off.save(rig, map).ok());
    CHECK(off.forget(rig).ok());
  }
}

TEST_CASE("check_joint_map: automatic, a reassignment, synthesize, and the refusals") {
  const Skeleton model = test::model_like_skeleton();
  const Clip clip = test::swinging_clip(test::mixamo_like_skeleton(), 20);

  Result<HumanoidMatch> automatic = check_joint_map(clip, model, nullptr);
  REQUIRE(automatic.ok());
  CHECK(row(*automatic, "Hand_L").source_joint == "mixamorig:LeftHand");
  CHECK(row(*automatic, "Hand_L").method == MatchMethod::kName);
  JointMap empty;
  REQUIRE(check_joint_map(clip, model, &empty).ok());  // an empty map is the automatic one
  CHECK(row(*check_joint_map(clip, model, &empty), "Chest").source_joint ==
        row(*automatic, "Chest").source_joint);

  SECTION("a reassignment drives the model joint and says it came from the map") {
    const JointMap map = with_assignment({}, "Chest", "mixamorig:Spine1");
    CHECK(map.model_to_source.at("Chest") == "mixamorig:Spine1");
    Result<HumanoidMatch> m = check_joint_map(clip, model, &map);
    REQUIRE(m.ok());
    CHECK(row(*m, "Chest").source_joint == "mixamorig:Spine1");
    CHECK(row(*m, "Chest").method == MatchMethod::kGiven);
    CHECK(row(*m, "Hand_L").method == MatchMethod::kName);  // the rest stays automatic
    CHECK(m->map.model_to_source.at("Chest") == "mixamorig:Spine1");
  }
  SECTION("synthesize an optional joint") {
    const JointMap map = with_assignment({}, "Spine", kSynthesize);
    CHECK(map.model_to_source.at("Spine").empty());
    Result<HumanoidMatch> m = check_joint_map(clip, model, &map);
    REQUIRE(m.ok());
    CHECK(row(*m, "Spine").method == MatchMethod::kSynthesized);
    CHECK(row(*m, "Spine").source_joint.empty());
    CHECK(m->map.model_to_source.count("Spine") == 0);  // never written to a map file
  }
  SECTION("a later assignment of the same joint replaces the earlier one") {
    JointMap map = with_assignment({}, "Chest", "mixamorig:Spine1");
    map = with_assignment(map, "Chest", "mixamorig:Spine2");
    CHECK(map.model_to_source.size() == 1);
    CHECK(map.model_to_source.at("Chest") == "mixamorig:Spine2");
  }
  SECTION("a source joint taken from a required model joint is refused, naming it") {
    const JointMap map = with_assignment({}, "Hand_L", "mixamorig:LeftForeArm");
    Result<HumanoidMatch> m = check_joint_map(clip, model, &map);
    REQUIRE_FALSE(m.ok());
    CHECK_THAT(m.error(), Catch::Contains("LowerArm_L"));
  }
  SECTION("one source joint given to two model joints is refused") {
    JointMap map = with_assignment({}, "UpperArm_L", "mixamorig:LeftArm");
    map = with_assignment(map, "LowerArm_L", "mixamorig:LeftArm");
    Result<HumanoidMatch> m = check_joint_map(clip, model, &map);
    REQUIRE_FALSE(m.ok());
    CHECK_THAT(m.error(),
               Catch::Contains("mixamorig:LeftArm") && Catch::Contains("drives two model joints"));
  }
  SECTION("joints that do not exist") {
    JointMap map = with_assignment({}, "Chest", "NoSuchJoint");
    Result<HumanoidMatch> m = check_joint_map(clip, model, &map);
    REQUIRE_FALSE(m.ok());
    CHECK_THAT(m.error(), Catch::Contains("no source joint 'NoSuchJoint'"));
    map = with_assignment({}, "Tail", "mixamorig:Spine1");
    m = check_joint_map(clip, model, &map);
    REQUIRE_FALSE(m.ok());
    CHECK_THAT(m.error(), Catch::Contains("no model joint 'Tail'"));
  }
  SECTION("a map made for another rig") {
    const Clip cmu = test::swinging_clip(test::cmu_like_skeleton(), 20);
    const JointMap map = with_assignment({}, "Chest", "mixamorig:Spine1");
    REQUIRE_FALSE(check_joint_map(cmu, model, &map).ok());
  }
}

TEST_CASE("model_joint_optional: the spine, neck, shoulders and toes may be synthesized") {
  const Skeleton model = test::model_like_skeleton();
  for (const char* name : {"Spine", "Neck", "Shoulder_L", "Shoulder_R", "Toes_L", "Toes_R"})
    CHECK(model_joint_optional(model, name));
  for (const char* name : {"Hips", "Chest", "Head", "Hand_L", "UpperLeg_R", "Foot_L"})
    CHECK_FALSE(model_joint_optional(model, name));
  CHECK_FALSE(model_joint_optional(model, "NoSuchJoint"));
  CHECK_FALSE(model_joint_optional(Skeleton{}, "Spine"));
}
