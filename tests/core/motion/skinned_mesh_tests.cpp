#include "core/motion/skinned_mesh.h"

#include <catch2/catch.hpp>
#include <glm/gtc/constants.hpp>

#include "core/motion/forward_kinematics.h"

using namespace styleerd;

namespace {

constexpr float kTolerance = 1e-5f;

// A two-joint arm along +X (root at the origin, elbow at x = 1) with three vertices: one
// bound to the root, one to the elbow, one half and half.
struct Arm {
  Clip clip;
  SkinnedMesh mesh;
};

Arm make_arm() {
  Arm a;
  a.clip.skeleton.add_joint("root", kNoParent, {0, 0, 0});
  a.clip.skeleton.add_joint("elbow", 0, {1, 0, 0});
  a.clip.resize(2);
  // Frame 1: the elbow bends 90 degrees about Z (+X goes to +Y).
  a.clip.rotations(1)[1] = glm::angleAxis(glm::half_pi<float>(), glm::vec3(0, 0, 1));
  a.mesh.skin_joints = {0, 1};
  a.mesh.skin_joint_names = {"root", "elbow"};
  std::vector<glm::mat4> rest(2);
  rest_world_matrices(a.clip.skeleton, rest);
  a.mesh.inverse_bind_matrices = {glm::inverse(rest[0]), glm::inverse(rest[1])};
  MeshPrimitive p;
  p.positions = {{0.5f, 0, 0}, {2, 0, 0}, {1, 0.1f, 0}};
  p.joints = {{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}};
  p.weights = {{1, 0, 0, 0}, {1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}};
  p.indices = {0, 1, 2};
  p.normals = compute_normals(p.positions, p.indices);
  a.mesh.primitives.push_back(p);
  return a;
}

std::vector<glm::mat4> skin_at(const Arm& a, int frame, const glm::mat4& model = glm::mat4(1)) {
  std::vector<glm::mat4> world(2), skinning(2);
  joint_world_matrices(a.clip, frame, world);
  skinning_matrices(a.mesh, world, model, skinning);
  return skinning;
}

}  // namespace

TEST_CASE("SkinnedMesh validate names each broken part", "[skinned_mesh]") {
  Arm a = make_arm();
  CHECK(a.mesh.validate(2).empty());
  SECTION("skin joints beyond the skeleton") {
    CHECK(a.mesh.validate(1).find("not a joint of the skeleton") != std::string::npos);
  }
  SECTION("no joints") {
    a.mesh.skin_joints.clear();
    CHECK(a.mesh.validate(2) == "the skin has no joints");
  }
  SECTION("fewer inverse bind matrices than joints") {
    a.mesh.inverse_bind_matrices.pop_back();
    CHECK(a.mesh.validate(2).find("inverse bind matrices") != std::string::npos);
  }
  SECTION("an index past the vertices") {
    a.mesh.primitives[0].indices[2] = 3;
    CHECK(a.mesh.validate(2).find("index 3 is out of range") != std::string::npos);
  }
  SECTION("indices that do not make triangles") {
    a.mesh.primitives[0].indices.pop_back();
    CHECK(a.mesh.validate(2).find("do not make triangles") != std::string::npos);
  }
  SECTION("a vertex array of the wrong length") {
    a.mesh.primitives[0].uvs = {{0, 0}};
    CHECK(a.mesh.validate(2).find("differ in length") != std::string::npos);
  }
  SECTION("a weighted skin joint out of range") {
    a.mesh.primitives[0].joints[1] = {5, 0, 0, 0};
    CHECK(a.mesh.validate(2).find("uses skin joint 5") != std::string::npos);
  }
  SECTION("weights that do not sum to 1") {
    a.mesh.primitives[0].weights[2] = {0.5f, 0.2f, 0, 0};
    CHECK(a.mesh.validate(2).find("do not sum to 1") != std::string::npos);
  }
  SECTION("a missing material or texture") {
    a.mesh.primitives[0].material = 0;
    CHECK(a.mesh.validate(2).find("material 0 does not exist") != std::string::npos);
    a.mesh.materials.push_back({});
    a.mesh.materials[0].base_color_texture = 0;
    CHECK(a.mesh.validate(2).find("uses texture 0") != std::string::npos);
    a.mesh.textures.push_back({2, 2, std::vector<unsigned char>(15), true});
    CHECK(a.mesh.validate(2).find("texture 0 has no valid pixels") != std::string::npos);
    a.mesh.textures[0].rgba.resize(16);
    CHECK(a.mesh.validate(2).empty());
  }
}

TEST_CASE("SkinnedMesh fits a skeleton with the same joint names", "[skinned_mesh]") {
  const Arm a = make_arm();
  CHECK(a.mesh.fits(a.clip.skeleton));
  Skeleton renamed = a.clip.skeleton;
  renamed.names[1] = "wrist";
  CHECK_FALSE(a.mesh.fits(renamed));
  Skeleton shorter;
  shorter.add_joint("root", kNoParent, {0, 0, 0});
  CHECK_FALSE(a.mesh.fits(shorter));
}

TEST_CASE("Joint world matrices agree with forward kinematics", "[skinned_mesh]") {
  Clip clip;
  clip.skeleton.add_joint("root", kNoParent, {0, 0, 0});
  clip.skeleton.add_joint("a", 0, {1, 0, 0});
  clip.skeleton.add_joint("b", 1, {0, 1, 0});
  clip.resize(1);
  clip.root_translations[0] = {0.5f, 2, 0};
  clip.rotations(0)[0] = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 2, 3)));
  clip.rotations(0)[1] = glm::angleAxis(-1.1f, glm::vec3(0, 0, 1));
  clip.local_scales.assign(3, glm::vec3(1));
  clip.local_scales[0] = glm::vec3(2);  // uniform: both agree on positions
  std::vector<glm::vec3> p(3);
  std::vector<glm::quat> r(3);
  forward_kinematics(clip, 0, p, r);
  std::vector<glm::mat4> m(3);
  joint_world_matrices(clip, 0, m);
  for (int j = 0; j < 3; ++j) {
    INFO("joint " << j);
    CHECK(glm::length(glm::vec3(m[j][3]) - p[j]) < kTolerance);
  }
  // The root's scale is in its matrix (forward_kinematics keeps rotation only).
  CHECK(glm::length(glm::vec3(m[0][0])) == Approx(2.0f).margin(kTolerance));
}

TEST_CASE("Skinning leaves the bind pose where it was and follows the joints", "[skinned_mesh]") {
  const Arm a = make_arm();
  const MeshPrimitive& p = a.mesh.primitives[0];
  const std::vector<glm::mat4> rest = skin_at(a, 0);
  for (size_t v = 0; v < p.num_vertices(); ++v) {
    INFO("vertex " << v);
    CHECK(glm::length(skin_position(p, v, rest) - p.positions[v]) < kTolerance);
  }
  const std::vector<glm::mat4> bent = skin_at(a, 1);
  // Bound to the root: unmoved. Bound to the elbow: 1 m along +X from the elbow turns to +Y.
  CHECK(glm::length(skin_position(p, 0, bent) - glm::vec3(0.5f, 0, 0)) < kTolerance);
  CHECK(glm::length(skin_position(p, 1, bent) - glm::vec3(1, 1, 0)) < kTolerance);
  // Half and half: the average of (1, 0.1, 0) moved by each joint: (1, 0.1) and (0.9, 0).
  CHECK(glm::length(skin_position(p, 2, bent) - glm::vec3(0.95f, 0.05f, 0)) < kTolerance);
  // The model matrix moves everything.
  const std::vector<glm::mat4> moved = skin_at(a, 1, glm::translate(glm::mat4(1), {0, 0, 3}));
  CHECK(glm::length(skin_position(p, 1, moved) - glm::vec3(1, 1, 3)) < kTolerance);
}

TEST_CASE("Normals are computed from the triangles' winding", "[skinned_mesh]") {
  // Counter-clockwise seen from above: the normal points up.
  const std::vector<glm::vec3> positions = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {5, 5, 5}};
  const std::vector<uint32_t> indices = {0, 1, 2};
  const std::vector<glm::vec3> n = compute_normals(positions, indices);
  REQUIRE(n.size() == 4);
  for (int v = 0; v < 3; ++v) CHECK(glm::length(n[v] - glm::vec3(0, 1, 0)) < kTolerance);
  CHECK(n[3] == glm::vec3(0, 1, 0));  // in no triangle
  const std::vector<uint32_t> flipped = {0, 2, 1};
  CHECK(glm::length(compute_normals(positions, flipped)[0] - glm::vec3(0, -1, 0)) < kTolerance);
}

TEST_CASE("Influences keep the four largest weights and sum to 1", "[skinned_mesh]") {
  // Eight influences (JOINTS_0 + JOINTS_1): the four largest are joints 7, 6, 5, 4.
  const std::vector<uint16_t> joints = {0, 1, 2, 3, 4, 5, 6, 7, 9, 9, 9, 9, 9, 9, 9, 9};
  const std::vector<float> weights = {0.01f, 0.02f, 0.03f, 0.04f, 0.1f, 0.2f, 0.2f, 0.4f,
                                      0,     0,     0,     0,     0,    0,    0,    0};
  std::vector<glm::u16vec4> j;
  std::vector<glm::vec4> w;
  normalize_influences(joints, weights, 8, j, w);
  REQUIRE(j.size() == 2);
  CHECK(j[0] == glm::u16vec4(7, 5, 6, 4));
  CHECK(w[0].x + w[0].y + w[0].z + w[0].w == Approx(1.0f).margin(kTolerance));
  CHECK(w[0].x == Approx(0.4f / 0.9f).margin(kTolerance));
  // No weight at all: bound to skin joint 0 rather than collapsing to the origin.
  CHECK(j[1] == glm::u16vec4(0));
  CHECK(w[1] == glm::vec4(1, 0, 0, 0));
}
