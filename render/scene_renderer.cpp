#include "render/scene_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>

#include "render/gl.h"

namespace styleerd::render {

namespace {

constexpr int kStacks = 8;
constexpr int kSlices = 12;
constexpr float kJointRadiusScale = 1.35f;
const glm::vec3 kLightDir = glm::normalize(glm::vec3(0.4f, 0.85f, 0.35f));

}  // namespace

float grid_spacing_for(float size_m) {
  if (!(size_m > 0.0f) || !std::isfinite(size_m)) return 1.0f;
  const float decade = std::floor(std::log10(size_m / 1.7f) + 0.3f);
  return std::pow(10.0f, std::clamp(decade, -2.0f, 3.0f));
}

float ground_half_size_for(float size_m) {
  if (!(size_m > 0.0f) || !std::isfinite(size_m)) return 8.0f;
  return std::max(8.0f, 5.0f * size_m);
}

SceneRenderer::~SceneRenderer() {
  const unsigned buffers[] = {vbo_sphere_, ibo_sphere_, vbo_instances_, vbo_ground_, vbo_shadows_};
  for (unsigned b : buffers)
    if (b) glDeleteBuffers(1, &b);
  if (vao_sphere_) glDeleteVertexArrays(1, &vao_sphere_);
  if (vao_ground_) glDeleteVertexArrays(1, &vao_ground_);
  if (vao_shadows_) glDeleteVertexArrays(1, &vao_shadows_);
}

Status SceneRenderer::init(const std::string& shader_dir) {
  if (Status s = bones_.load(shader_dir + "/bones.vert", shader_dir + "/bones.frag"); !s) return s;
  if (Status s = ground_.load(shader_dir + "/ground.vert", shader_dir + "/ground.frag"); !s)
    return s;
  if (Status s = shadow_.load(shader_dir + "/shadow.vert", shader_dir + "/ground.frag"); !s)
    return s;
  if (Status s = meshes_.init(shader_dir); !s) return s;

  // Unit sphere; the vertex shader stretches it into a capsule along the bone.
  std::vector<float> vertices;  // position xyz, normal xyz (equal on a unit sphere)
  for (int i = 0; i <= kStacks; ++i) {
    const float theta = static_cast<float>(M_PI) * static_cast<float>(i) / kStacks;
    for (int j = 0; j <= kSlices; ++j) {
      const float phi = 2.0f * static_cast<float>(M_PI) * static_cast<float>(j) / kSlices;
      const glm::vec3 p(std::sin(theta) * std::cos(phi), std::cos(theta),
                        std::sin(theta) * std::sin(phi));
      vertices.insert(vertices.end(), {p.x, p.y, p.z, p.x, p.y, p.z});
    }
  }
  std::vector<unsigned> indices;
  for (int i = 0; i < kStacks; ++i) {
    for (int j = 0; j < kSlices; ++j) {
      const unsigned a = static_cast<unsigned>(i * (kSlices + 1) + j);
      const unsigned b = a + kSlices + 1;
      indices.insert(indices.end(), {a, a + 1, b, b, a + 1, b + 1});
    }
  }
  sphere_index_count_ = static_cast<int>(indices.size());

  glGenVertexArrays(1, &vao_sphere_);
  glBindVertexArray(vao_sphere_);
  glGenBuffers(1, &vbo_sphere_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_sphere_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
               vertices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glGenBuffers(1, &ibo_sphere_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_sphere_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned)),
               indices.data(), GL_STATIC_DRAW);

  glGenBuffers(1, &vbo_instances_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_instances_);
  const GLsizei stride = sizeof(Instance);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Instance, start)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Instance, end)));
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Instance, radius)));
  glEnableVertexAttribArray(5);
  glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Instance, color)));
  for (GLuint a = 2; a <= 5; ++a) glVertexAttribDivisor(a, 1);
  glBindVertexArray(0);

  const float corners[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
  glGenVertexArrays(1, &vao_ground_);
  glBindVertexArray(vao_ground_);
  glGenBuffers(1, &vbo_ground_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_ground_);
  glBufferData(GL_ARRAY_BUFFER, sizeof(corners), corners, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glBindVertexArray(0);

  // The shadow rectangles: the same two triangles, one instance per bone.
  glGenVertexArrays(1, &vao_shadows_);
  glBindVertexArray(vao_shadows_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_ground_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glGenBuffers(1, &vbo_shadows_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_shadows_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(ShadowSegment),
                        reinterpret_cast<void*>(offsetof(ShadowSegment, ends)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(ShadowSegment),
                        reinterpret_cast<void*>(offsetof(ShadowSegment, params)));
  glVertexAttribDivisor(1, 1);
  glVertexAttribDivisor(2, 1);
  glBindVertexArray(0);
  instances_.reserve(256);
  shadows_.segments.reserve(kMaxShadowSegments);
  return Status::Ok();
}

void SceneRenderer::append_character(const CharacterDraw& character) {
  const size_t n = std::min(character.world_positions.size(), character.parents.size());
  for (size_t j = 0; j < n; ++j) {
    if (character.parents[j] < -1) continue;  // hidden helper joint
    const glm::vec3 p = character.world_positions[j];
    instances_.push_back({p, p, character.bone_radius_m * kJointRadiusScale, character.color});
    const int parent = character.parents[j];
    if (parent >= 0 && static_cast<size_t>(parent) < n) {
      instances_.push_back({character.world_positions[static_cast<size_t>(parent)], p,
                            character.bone_radius_m,
                            character.color * glm::vec4(0.85f, 0.85f, 0.85f, 1.0f)});
    }
  }
}

void SceneRenderer::draw_instances(const OrbitCamera& camera, const glm::mat4& view_projection) {
  if (instances_.empty()) return;
  glBindBuffer(GL_ARRAY_BUFFER, vbo_instances_);
  // Fresh storage for every draw (buffer orphaning): updating a buffer that earlier draws of
  // this frame still read would make the driver wait for them (llvmpipe finishes the frame).
  const size_t bytes = instances_.size() * sizeof(Instance);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), instances_.data(), GL_STREAM_DRAW);
  bones_.use();
  bones_.set("u_view_projection", view_projection);
  bones_.set("u_light_dir", kLightDir);
  bones_.set("u_camera_pos", camera.eye());
  glBindVertexArray(vao_sphere_);
  // The sphere's triangles wind counter-clockwise seen from outside, and the capsule basis is
  // right-handed, so back faces can go: on software GL they were half the shaded pixels.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glDrawElementsInstanced(GL_TRIANGLES, sphere_index_count_, GL_UNSIGNED_INT, nullptr,
                          static_cast<GLsizei>(instances_.size()));
  triangles_ +=
      static_cast<long long>(sphere_index_count_ / 3) * static_cast<long long>(instances_.size());
  glDisable(GL_CULL_FACE);
  glBindVertexArray(0);
}

void SceneRenderer::draw_mesh(const CharacterDraw& character, const OrbitCamera& camera,
                              const glm::mat4& view_projection) {
  MeshDrawParams params;
  params.view_projection = view_projection;
  params.camera_pos = camera.eye();
  params.light_dir = kLightDir;
  params.rim_color = glm::vec3(character.color);
  params.opacity = character.color.a;
  const long long drawn = meshes_.draw(character.mesh, character.skinning, params);
  triangles_ += drawn;
  mesh_triangles_ += drawn;
}

void SceneRenderer::draw(const ViewportDraw& viewport) {
  if (!ready()) return;
  using Clock = std::chrono::steady_clock;
  auto mark = Clock::now();
  // Adds the time since the last mark to `part` (profiling only).
  auto lap = [&](double& part) {
    if (!profiling_) return;
    glFinish();
    const auto now = Clock::now();
    part += std::chrono::duration<double, std::milli>(now - mark).count();
    mark = now;
  };
  if (profiling_) glFinish();
  mark = Clock::now();
  glViewport(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
  glEnable(GL_SCISSOR_TEST);
  glScissor(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
  glClearColor(viewport.background.r, viewport.background.g, viewport.background.b,
               viewport.background.a);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  const float aspect =
      static_cast<float>(viewport.width_px) / static_cast<float>(std::max(viewport.height_px, 1));
  const glm::mat4 view_projection = viewport.camera.projection(aspect) * viewport.camera.view();

  auto set_floor_uniforms = [&](const ShaderProgram& program, int shadow_pass) {
    program.use();
    program.set("u_view_projection", view_projection);
    program.set("u_centre", viewport.ground_centre);
    program.set("u_half_size", viewport.ground_half_size_m);
    program.set("u_grid_spacing", viewport.grid_spacing_m);
    program.set("u_ground_color", glm::vec3(0.30f, 0.31f, 0.33f));
    program.set("u_line_color", glm::vec3(0.52f, 0.54f, 0.57f));
    program.set("u_background", viewport.background);
    program.set("u_shadow_pass", shadow_pass);
  };
  set_floor_uniforms(ground_, 0);
  glBindVertexArray(vao_ground_);
  // Pushed back a little so that a foot resting on the floor is never cut by it.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 2.0f);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glDisable(GL_POLYGON_OFFSET_FILL);
  triangles_ += 2;
  lap(part_times_.floor_ms);

  // Contact shadows: one floor rectangle per bone, the darkest value kept per pixel. Nothing
  // but the floor is drawn yet, so they need no depth test.
  build_contact_shadows(viewport.characters, shadows_);
  if (!shadows_.segments.empty()) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo_shadows_);
    glBufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(shadows_.segments.size() * sizeof(ShadowSegment)),
                 shadows_.segments.data(), GL_STREAM_DRAW);
    set_floor_uniforms(shadow_, 1);
    glBindVertexArray(vao_shadows_);
    glDisable(GL_DEPTH_TEST);
    glBlendEquation(GL_MIN);
    glDrawArraysInstanced(GL_TRIANGLES, 0, 6, static_cast<GLsizei>(shadows_.segments.size()));
    glBlendEquation(GL_FUNC_ADD);
    glEnable(GL_DEPTH_TEST);
    triangles_ += 2 * static_cast<long long>(shadows_.segments.size());
  }
  lap(part_times_.shadows_ms);

  // Opaque characters: capsules first (those over a mesh mark the stencil), then meshes where
  // no capsule over a mesh was drawn.
  bool bones_over_mesh = false;
  instances_.clear();
  for (const CharacterDraw& c : viewport.characters) {
    if (c.color.a < 1.0f || !c.draw_bones || !c.has_mesh()) continue;
    append_character(c);
    bones_over_mesh = true;
  }
  if (bones_over_mesh) {
    glClearStencil(0);
    glClear(GL_STENCIL_BUFFER_BIT);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    draw_instances(viewport.camera, view_projection);
    glStencilFunc(GL_NOTEQUAL, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  }
  lap(part_times_.bones_ms);
  for (const CharacterDraw& c : viewport.characters)
    if (c.color.a >= 1.0f && c.has_mesh()) draw_mesh(c, viewport.camera, view_projection);
  glDisable(GL_STENCIL_TEST);
  lap(part_times_.meshes_ms);
  instances_.clear();
  for (const CharacterDraw& c : viewport.characters)
    if (c.color.a >= 1.0f && !c.has_mesh()) append_character(c);
  draw_instances(viewport.camera, view_projection);
  lap(part_times_.bones_ms);

  // Ghosts: no depth writes, so what is behind them shows.
  glDepthMask(GL_FALSE);
  for (const CharacterDraw& c : viewport.characters)
    if (c.color.a < 1.0f && c.has_mesh()) draw_mesh(c, viewport.camera, view_projection);
  lap(part_times_.meshes_ms);
  instances_.clear();
  for (const CharacterDraw& c : viewport.characters)
    if (c.color.a < 1.0f && (!c.has_mesh() || c.draw_bones)) append_character(c);
  draw_instances(viewport.camera, view_projection);
  glDepthMask(GL_TRUE);
  lap(part_times_.bones_ms);
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_SCISSOR_TEST);
}

}  // namespace styleerd::render
