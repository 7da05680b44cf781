#include "core/model/features.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <glm/gtc/constants.hpp>

#include "core/io/bvh_reader.h"
#include "core/motion/forward_kinematics.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

using namespace styleerd;

TEST_CASE("extract_features rejects short clips and other skeletons", "[features]") {
  Clip one = test::walking_fixture(1);
  CHECK(extract_features(one).error().find("at least 2 frames") != std::string::npos);

  Clip other;
  other.name = "robot.bvh";
  other.skeleton.add_joint("base", kNoParent, {0, 0, 0});
  other.skeleton.add_joint("arm", 0, {0, 1, 0});
  other.resize(10);
  Result<ClipFeatures> f = extract_features(other);
  REQUIRE_FALSE(f);
  CHECK(f.error().find("robot.bvh") == 0);

  CHECK_FALSE(to_model_skeleton(other));
}

TEST_CASE("Features round trip to the same world positions", "[features]") {
  const Clip clip = test::walking_fixture(60);
  Result<ClipFeatures> features = extract_features(clip);
  REQUIRE(features);
  CHECK(features->layout.frame_dim() == 214);
  CHECK(features->frames.size() == 60u * 214u);
  const Clip back = features_to_clip(*features, clip.skeleton);
  REQUIRE(back.num_frames() == 60);
  const std::vector<glm::vec3> a = world_positions_all_frames(clip);
  const std::vector<glm::vec3> b = world_positions_all_frames(back);
  float worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, glm::length(a[i] - b[i]));
  CHECK(worst < 1e-4f);
}

TEST_CASE("Features do not depend on where the character is or which way it faces", "[features]") {
  const Clip clip = test::walking_fixture(30);
  Clip moved = clip;
  const glm::quat turn = glm::angleAxis(1.7f, glm::vec3(0, 1, 0));
  for (int f = 0; f < moved.num_frames(); ++f) {
    moved.root_translations[f] = turn * clip.root_translations[f] + glm::vec3(3, 0, -2);
    moved.rotations(f)[0] = turn * clip.rotations(f)[0];
  }
  Result<ClipFeatures> a = extract_features(clip);
  Result<ClipFeatures> b = extract_features(moved);
  REQUIRE(a);
  REQUIRE(b);
  float worst = 0;
  for (size_t i = 0; i < a->frames.size(); ++i) {
    worst = std::max(worst, std::abs(a->frames[i] - b->frames[i]));
  }
  for (size_t i = 0; i < a->trajectory.size(); ++i) {
    worst = std::max(worst, std::abs(a->trajectory[i] - b->trajectory[i]));
  }
  CHECK(worst < 1e-4f);
  CHECK(std::abs(std::remainder(b->start_heading_rad - a->start_heading_rad - 1.7f,
                                glm::two_pi<float>())) < 1e-4f);
}

TEST_CASE("Feature quaternions are unit length and continuous in sign", "[features]") {
  Clip clip = test::walking_fixture(20);
  for (int f = 1; f < clip.num_frames(); f += 2) {
    for (glm::quat& q : clip.rotations(f)) q = -q;  // same rotations, flipped sign
  }
  Result<ClipFeatures> features = extract_features(clip);
  REQUIRE(features);
  const int n = features->layout.num_joints;
  for (int f = 1; f < features->num_frames; ++f) {
    for (int j = 0; j < n; ++j) {
      const float* q = features->frame(f).data() + 4 * j;
      const float* p = features->frame(f - 1).data() + 4 * j;
      CHECK(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] == Approx(1).margin(1e-5));
      CHECK(q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3] * p[3] > 0);
    }
  }
}

TEST_CASE("Foot contacts follow a planted and a lifted foot", "[features]") {
  Clip clip = test::walking_fixture(30, 0.0f);
  for (int f = 0; f < clip.num_frames(); ++f) {
    clip.root_translations[f] = {0, 0.93f, 0};  // standing still
    for (glm::quat& q : clip.rotations(f)) q = glm::quat(1, 0, 0, 0);
    // The right leg lifts forward from frame 10 on.
    if (f >= 10) {
      clip.rotations(f)[clip.skeleton.find("UpperLeg_R")] =
          glm::angleAxis(-0.08f * (f - 9), glm::vec3(1, 0, 0));
    }
  }
  Result<ClipFeatures> features = extract_features(clip);
  REQUIRE(features);
  const int c = features->layout.contact_offset();
  CHECK(features->frame(20)[c + 0] == 1.0f);  // left heel planted
  CHECK(features->frame(20)[c + 1] == 1.0f);  // left toe planted
  CHECK(features->frame(5)[c + 2] == 1.0f);   // right heel before lifting
  CHECK(features->frame(20)[c + 2] == 0.0f);  // right heel lifted and moving
  // frame_contacts: the same four values of every frame, in order.
  const std::vector<float> contacts = frame_contacts(features->frames, features->layout);
  REQUIRE(contacts.size() == static_cast<size_t>(features->num_frames) * 4);
  for (int f = 0; f < features->num_frames; ++f) {
    for (int k = 0; k < 4; ++k) CHECK(contacts[f * 4 + k] == features->frame(f)[c + k]);
  }
  CHECK(std::count(contacts.begin(), contacts.end(), 0.0f) > 0);
  CHECK(std::count(contacts.begin(), contacts.end(), 1.0f) > 0);
}

TEST_CASE("contact_heights are the world heights of heel and toe joints", "[features]") {
  // A walk that also rises and falls, so the root's height counts.
  Clip clip = test::walking_fixture(20, 0.4f);
  for (int f = 0; f < clip.num_frames(); ++f) clip.root_translations[f].y += 0.01f * f;
  Result<ClipFeatures> features = extract_features(clip);
  REQUIRE(features);
  const std::vector<float> heights = contact_heights(*features, clip.skeleton);
  REQUIRE(heights.size() == static_cast<size_t>(clip.num_frames()) * 4);
  const std::vector<glm::vec3> world = world_positions_all_frames(clip);
  const FootJoints feet = find_foot_joints(clip.skeleton);
  const int joints[4] = {feet.left_heel, feet.left_toe, feet.right_heel, feet.right_toe};
  const size_t n = static_cast<size_t>(clip.num_joints());
  for (int f = 0; f < clip.num_frames(); ++f) {
    for (int c = 0; c < 4; ++c) {
      CHECK(heights[f * 4 + c] == Approx(world[f * n + joints[c]].y).margin(1e-5));
    }
  }
  // Not the model skeleton's feet: nothing.
  Skeleton no_feet = clip.skeleton;
  no_feet.names[static_cast<size_t>(feet.left_toe)] = "Something";
  CHECK(contact_heights(*features, no_feet).empty());
}

TEST_CASE("Normalizer fits mean and std with a floor", "[features]") {
  const std::vector<float> rows = {1, 5, 3, 5, 5, 5};  // 3 rows of 2
  const Normalizer n = Normalizer::fit(rows, 2);
  CHECK(n.mean[0] == Approx(3));
  CHECK(n.std[0] == Approx(std::sqrt(8.0 / 3.0)));
  CHECK(n.std[1] == Normalizer::kMinStd);
  std::vector<float> row = {4, 5};
  n.normalize(row);
  n.denormalize(row);
  CHECK(row[0] == Approx(4));
  CHECK(row[1] == Approx(5));
}

TEST_CASE("to_model_skeleton drops the dummy root and keeps world positions", "[features]") {
  const Clip model = test::walking_fixture(10);
  Clip bandai;
  bandai.name = "fixture";
  bandai.fps = 30;
  bandai.skeleton.add_joint("joint_Root", kNoParent, {0, 0, 0});
  for (int j = 0; j < model.num_joints(); ++j) {
    bandai.skeleton.add_joint(model.skeleton.names[j], model.skeleton.parents[j] + 1,
                              model.skeleton.rest_offsets[j]);
  }
  bandai.resize(10);
  for (int f = 0; f < 10; ++f) {
    bandai.root_translations[f] = {0, 0, 0};
    bandai.rotations(f)[0] = glm::quat(1, 0, 0, 0);
    for (int j = 0; j < model.num_joints(); ++j) bandai.rotations(f)[j + 1] = model.rotations(f)[j];
  }
  // Hips carries the trajectory through its 6 channels, as in bandai2.
  bandai.local_translations.assign(10 * 22, glm::vec3(0));
  for (int f = 0; f < 10; ++f) {
    for (int j = 1; j < 22; ++j)
      bandai.local_translations[f * 22 + j] = bandai.skeleton.rest_offsets[j];
    bandai.local_translations[f * 22 + 1] = model.root_translations[f];
  }
  Result<Clip> out = to_model_skeleton(bandai);
  REQUIRE(out);
  CHECK(out->num_joints() == 21);
  CHECK(out->skeleton.names[0] == "Hips");
  CHECK(out->skeleton.validate().empty());
  const std::vector<glm::vec3> a = world_positions_all_frames(model);
  const std::vector<glm::vec3> b = world_positions_all_frames(*out);
  for (size_t i = 0; i < a.size(); ++i) CHECK(glm::length(a[i] - b[i]) < 1e-5f);
}

TEST_CASE("Features of real bandai2 walks round trip and see foot contacts", "[features][shared]") {
  SKIP_WITHOUT_SHARED_DATA("bandai2/train");
  const std::filesystem::path dir = test::shared_data() / "bandai2/train";
  for (const char* name : {"dataset-2_walk_normal_001.bvh", "dataset-2_run_elderly_001.bvh",
                           "dataset-2_walk-turn-left_youthful_001.bvh"}) {
    const std::filesystem::path path = dir / name;
    if (!std::filesystem::exists(path)) continue;
    Result<Clip> source = BvhReader::read_file(path.string());
    REQUIRE(source);
    Result<Clip> clip = to_model_skeleton(*source);
    REQUIRE(clip);
    Result<ClipFeatures> features = extract_features(*clip);
    REQUIRE(features);
    const Clip back = features_to_clip(*features, clip->skeleton);
    const std::vector<glm::vec3> a = world_positions_all_frames(*source);
    const std::vector<glm::vec3> b = world_positions_all_frames(back);
    float worst = 0;
    for (int f = 0; f < clip->num_frames(); ++f) {
      for (int j = 0; j < 21; ++j) {
        worst = std::max(worst, glm::length(a[f * 22 + j + 1] - b[f * 21 + j]));
      }
    }
    INFO(name);
    CHECK(worst < 1e-3f);  // metres; float accumulation over a few hundred frames
    // A walk or run plants each foot part of the time.
    int planted = 0;
    for (int f = 0; f < features->num_frames; ++f) {
      planted += features->frame(f)[features->layout.contact_offset()] > 0.5f;
    }
    CHECK(planted > features->num_frames / 10);
    CHECK(planted < features->num_frames);
  }
}

TEST_CASE("hinge_axes finds the joints whose rotation turns about one local axis", "[features]") {
  const int joints = 4;
  const FeatureLayout layout{joints};
  Normalizer n;
  n.mean.assign(layout.frame_dim(), 0.0f);
  n.std.assign(layout.frame_dim(), 0.2f);
  auto set_std = [&](int joint, float x, float y, float z) {
    n.std[4 * joint + 1] = x;
    n.std[4 * joint + 2] = y;
    n.std[4 * joint + 3] = z;
  };
  set_std(0, 0.001f, 0.3f, 0.001f);   // the root: never a hinge
  set_std(1, 0.003f, 0.13f, 0.001f);  // a knee: about Y
  set_std(2, 0.1f, 0.25f, 0.1f);      // an elbow: three axes
  set_std(3, 0.05f, 0.004f, 0.001f);  // about X, 12.5 times the next
  const std::vector<glm::vec3> axes = hinge_axes(n, joints);
  REQUIRE(axes.size() == 4);
  CHECK(axes[0] == glm::vec3(0.0f));
  CHECK(axes[1] == glm::vec3(0, 1, 0));
  CHECK(axes[2] == glm::vec3(0.0f));
  CHECK(axes[3] == glm::vec3(1, 0, 0));
  set_std(3, 0.05f, 0.006f, 0.001f);  // under 10 times: not a hinge
  CHECK(hinge_axes(n, joints)[3] == glm::vec3(0.0f));
  // Statistics of another layout: none.
  CHECK(hinge_axes(n, 5).empty());
  CHECK(hinge_axes(Normalizer{}, joints).empty());
}

TEST_CASE("on_model_joints: every model joint by name, whatever else the skeleton has",
          "[features]") {
  Skeleton model;
  const int hips = model.add_joint("Hips", kNoParent, {0, 1, 0});
  model.add_joint("Spine", hips, {0, 0.2f, 0});
  Skeleton more = model;
  more.add_joint("Extra", 0, {0.1f, 0, 0});
  Skeleton other;
  const int root = other.add_joint("Hips", kNoParent, {0, 1, 0});
  other.add_joint("spine", root, {0, 0.2f, 0});
  CHECK(on_model_joints(model, model));
  CHECK(on_model_joints(more, model));
  CHECK_FALSE(on_model_joints(other, model));
  CHECK_FALSE(on_model_joints(Skeleton{}, model));
}

TEST_CASE("feature_distance: the mean |z| of each group and the farthest joint's rotation",
          "[features]") {
  const FeatureLayout layout{3};
  const int dim = layout.frame_dim();
  Normalizer n;
  n.mean.assign(dim, 0.5f);
  n.std.assign(dim, 0.25f);
  std::vector<float> frames(static_cast<size_t>(2 * dim), 0.5f);  // two frames at the mean
  FeatureDistance at_mean = feature_distance(frames, layout, n);
  CHECK(at_mean.rotations == Approx(0.0));
  CHECK(at_mean.positions == Approx(0.0));
  CHECK(at_mean.worst_joint == -1);
  // Joint 1's rotation 2 standard deviations off in one frame of two: 1 on the mean for that
  // joint, a third of that over the three joints' rotations; positions 1 off in every frame.
  for (int c = 0; c < 4; ++c) frames[layout.rotation_offset() + 4 + c] = 1.0f;
  for (int k = 0; k < 2; ++k) {
    for (int d = 0; d < 3 * layout.num_joints; ++d) {
      frames[static_cast<size_t>(k * dim + layout.position_offset() + d)] = 0.75f;
    }
  }
  const FeatureDistance off = feature_distance(frames, layout, n);
  CHECK(off.rotations == Approx(1.0 / 3.0));
  CHECK(off.positions == Approx(1.0));
  CHECK(off.velocities == Approx(0.0));
  CHECK(off.worst_joint == 1);
  CHECK(off.worst_joint_rotation == Approx(1.0));
  // Statistics of another layout, or no whole frame: nothing measured.
  CHECK(feature_distance(frames, FeatureLayout{4}, n).worst_joint == -1);
  CHECK(feature_distance(std::span<const float>(frames.data(), 5), layout, n).worst_joint == -1);
}
