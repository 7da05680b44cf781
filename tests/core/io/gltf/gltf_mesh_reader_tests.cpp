// GltfReader::read_skinned_mesh on our fixtures (tests/data/gltf/make_fixtures.py describes
// them) and, when present, on the shared interchange files.
#include <filesystem>

#include <glm/gtc/constants.hpp>

#include "core/motion/skinned_mesh.h"
#include "tests/core/io/gltf/gltf_test_support.h"

using namespace styleerd;
using namespace styleerd::test;

namespace {

SkinnedMesh mesh_ok(const Clip& clip) {
  Result<SkinnedMesh> mesh = GltfReader::read_skinned_mesh(clip);
  INFO(mesh.error());
  REQUIRE(mesh.ok());
  return std::move(mesh).value();
}

std::string mesh_error(const std::string& name) {
  const Clip clip = read_ok(fixture(name));
  Result<SkinnedMesh> mesh = GltfReader::read_skinned_mesh(clip);
  REQUIRE_FALSE(mesh.ok());
  return mesh.error();
}

std::vector<glm::mat4> skinning_at(const Clip& clip, const SkinnedMesh& mesh, int frame) {
  std::vector<glm::mat4> world(clip.num_joints()), skinning(mesh.skin_joints.size());
  joint_world_matrices(clip, frame, world);
  skinning_matrices(mesh, world, glm::mat4(1.0f), skinning);
  return skinning;
}

}  // namespace

TEST_CASE("read_skinned_mesh refuses broken skins with the path and the problem", "[gltf][mesh]") {
  SECTION("no weights") {
    const std::string e = mesh_error("skin_no_weights.gltf");
    CHECK(e.starts_with(fixture("skin_no_weights.gltf") + ": "));
    CHECK(e.find("no JOINTS_0 and WEIGHTS_0") != std::string::npos);
  }
  SECTION("a joint past the skin") {
    const std::string e = mesh_error("skin_bad_joint.gltf");
    CHECK(e.find("uses joint 9 of a skin with 3") != std::string::npos);
  }
  SECTION("an image that is not an image") {
    const std::string e = mesh_error("textured_bad_image.gltf");
    CHECK(e.starts_with(fixture("textured_bad_image.gltf") + ": image 0"));
    CHECK(e.find("cannot be decoded") != std::string::npos);
  }
  SECTION("a clip that did not come from glTF") {
    Clip clip;
    clip.skeleton.add_joint("root", kNoParent, {0, 0, 0});
    clip.resize(1);
    clip.source.path = "walk.bvh";
    Result<SkinnedMesh> mesh = GltfReader::read_skinned_mesh(clip);
    REQUIRE_FALSE(mesh.ok());
    CHECK(mesh.error() == "walk.bvh: the clip carries no glTF document to read a mesh from");
  }
}

TEST_CASE("read_skinned_mesh gives nothing for a file without a skin", "[gltf][mesh]") {
  const Clip clip = read_ok(fixture("node_tree.gltf"));
  CHECK(mesh_ok(clip).empty());
}

TEST_CASE("read_skinned_mesh reads the skin, the triangle and its material", "[gltf][mesh]") {
  const Clip clip = read_ok(fixture("skinned.gltf"));
  const SkinnedMesh mesh = mesh_ok(clip);
  REQUIRE(mesh.primitives.size() == 1);
  CHECK(mesh.name == "triangle");
  CHECK(mesh.skin_joint_names == std::vector<std::string>{"hips", "spine", "head"});
  CHECK(mesh.fits(clip.skeleton));
  const MeshPrimitive& p = mesh.primitives[0];
  CHECK(p.num_vertices() == 3);
  CHECK(p.indices == std::vector<uint32_t>{0, 1, 2});  // not indexed in the file
  REQUIRE(p.material == 0);
  CHECK(mesh.materials[0].base_color == glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
  CHECK(mesh.materials[0].base_color_texture == -1);
  // No NORMAL in the file: computed from the triangle in the XY plane, facing +Z.
  CHECK(glm::length(p.normals[0] - glm::vec3(0, 0, 1)) < kTolerance);
  CHECK(p.weights[1] == glm::vec4(0.5f, 0.5f, 0.0f, 0.0f));
  // At rest the skin puts the triangle where the Armature (translation (1,0,0), 90 degrees
  // about +X) puts its bind pose: (0, 1.5, 0) goes to (1, 0, 1.5).
  std::vector<glm::mat4> world(clip.num_joints()), skinning(3);
  rest_world_matrices(clip.skeleton, world);
  skinning_matrices(mesh, world, glm::mat4(1.0f), skinning);
  CHECK(glm::length(skin_position(p, 2, skinning) - glm::vec3(1, 0, 1.5f)) < kTolerance);
  CHECK(glm::length(skin_position(p, 0, skinning) - glm::vec3(1, 0, 0)) < kTolerance);
}

TEST_CASE("read_skinned_mesh decodes the base-colour texture and follows the bones",
          "[gltf][mesh]") {
  const Clip clip = read_ok(fixture("textured_skin.gltf"));
  const SkinnedMesh mesh = mesh_ok(clip);
  REQUIRE(mesh.primitives.size() == 1);
  const MeshPrimitive& p = mesh.primitives[0];
  CHECK(p.num_triangles() == 2);
  REQUIRE(p.uvs.size() == 4);
  CHECK(p.uvs[2] == glm::vec2(1, 0));
  CHECK(p.joints[2] == glm::u16vec4(1, 0, 0, 0));
  CHECK(p.weights[2] == glm::vec4(1, 0, 0, 0));  // 255 as a normalized byte
  REQUIRE(mesh.materials.size() == 1);
  const MeshMaterial& m = mesh.materials[0];
  CHECK(m.name == "paint");
  CHECK(m.base_color == glm::vec4(1.0f, 0.5f, 0.25f, 1.0f));
  REQUIRE(m.base_color_texture == 0);
  const MeshTexture& t = mesh.textures[0];
  CHECK(t.width == 2);
  CHECK(t.height == 2);
  CHECK_FALSE(t.repeat);  // CLAMP_TO_EDGE
  // Rows top to bottom: red, green / blue, white.
  const std::vector<unsigned char> expected = {255, 0, 0,   255, 0,   255, 0,   255,
                                               0,   0, 255, 255, 255, 255, 255, 255};
  CHECK(t.rgba == expected);
  // Frame 0 at rest: the quad stays; the last frame turns the tip 90 degrees about +Z, so the
  // top corner (1, 1) bound to the tip goes to (0, 2) around the tip at (0, 1).
  const std::vector<glm::mat4> rest = skinning_at(clip, mesh, 0);
  CHECK(glm::length(skin_position(p, 2, rest) - glm::vec3(1, 1, 0)) < kTolerance);
  const std::vector<glm::mat4> bent = skinning_at(clip, mesh, clip.num_frames() - 1);
  CHECK(glm::length(skin_position(p, 2, bent) - glm::vec3(0, 2, 0)) < 1e-4f);
  CHECK(glm::length(skin_position(p, 1, bent) - glm::vec3(1, 0, 0)) < kTolerance);
}

TEST_CASE("read_skinned_mesh scales lengths with the clip's unit", "[gltf][mesh]") {
  ReadOptions options;
  options.metres_per_unit = 0.01f;
  const Clip clip = read_ok(fixture("textured_skin.gltf"), options);
  const SkinnedMesh mesh = mesh_ok(clip);
  const MeshPrimitive& p = mesh.primitives[0];
  CHECK(glm::length(p.positions[2] - glm::vec3(0.01f, 0.01f, 0)) < kTolerance);
  const std::vector<glm::mat4> bent = skinning_at(clip, mesh, clip.num_frames() - 1);
  CHECK(glm::length(skin_position(p, 2, bent) - glm::vec3(0, 0.02f, 0)) < 1e-6f);
}

TEST_CASE("read_skinned_mesh reads the interchange characters", "[gltf][mesh][shared]") {
  for (const char* name : {"CesiumMan.gltf", "RiggedFigure.gltf", "RiggedSimple.gltf"}) {
    const std::string path = (shared_data() / "interchange" / name).string();
    if (!std::filesystem::exists(path)) {
      WARN("skipped: " << path << " is missing (shared data absent)");
      continue;
    }
    INFO(name);
    const Clip clip = read_ok(path);
    const SkinnedMesh mesh = mesh_ok(clip);
    CHECK_FALSE(mesh.empty());
    CHECK(mesh.validate(clip.num_joints()).empty());
    CHECK(mesh.fits(clip.skeleton));
    // At the first frame every skinned vertex lies near the skeleton: within the joints'
    // bounds grown by the mesh's own size (RiggedSimple's cylinder reaches 4.5 units past its
    // last joint); a broken inverse bind matrix or a missed unit lands it many sizes away.
    std::vector<glm::vec3> joints(clip.num_joints());
    std::vector<glm::quat> rotations(clip.num_joints());
    forward_kinematics(clip, 0, joints, rotations);
    glm::vec3 lo = joints[0], hi = joints[0];
    for (const glm::vec3& q : joints) {
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
    glm::vec3 bind_lo(1e30f), bind_hi(-1e30f);
    for (const MeshPrimitive& p : mesh.primitives) {
      for (const glm::vec3& q : p.positions) {
        bind_lo = glm::min(bind_lo, q);
        bind_hi = glm::max(bind_hi, q);
      }
    }
    const float margin = std::max(glm::length(hi - lo), glm::length(bind_hi - bind_lo)) + 0.05f;
    const std::vector<glm::mat4> skinning = skinning_at(clip, mesh, 0);
    int outside = 0;
    for (const MeshPrimitive& p : mesh.primitives) {
      for (size_t v = 0; v < p.num_vertices(); ++v) {
        const glm::vec3 q = skin_position(p, v, skinning);
        if (glm::any(glm::lessThan(q, lo - margin)) || glm::any(glm::greaterThan(q, hi + margin)))
          ++outside;
      }
    }
    CHECK(outside == 0);
  }
  const std::string cesium = (shared_data() / "interchange" / "CesiumMan.gltf").string();
  if (std::filesystem::exists(cesium)) {
    const SkinnedMesh mesh = mesh_ok(read_ok(cesium));
    REQUIRE(mesh.textures.size() == 1);  // its embedded JPEG
    CHECK(mesh.textures[0].width > 0);
    REQUIRE(!mesh.materials.empty());
    CHECK(mesh.materials[0].base_color_texture == 0);
  }
}
