#include "render/skinned_mesh_renderer.h"

#include <cstddef>
#include <cstdint>

#include "render/gl.h"

namespace styleerd::render {

namespace {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec2 uv;
  uint16_t joints[4];
  glm::vec4 weights;
};

constexpr GLuint kBaseColorUnit = 0;
constexpr GLuint kSkinningUnit = 1;

// glTF colours are linear; the texels are sRGB bytes. They are kept as plain RGBA8 and the
// shader decodes them with a square (gamma 2, the inverse of the sqrt it encodes its output
// with), one mip level sampled bilinearly: on software GL (llvmpipe) an sRGB texture decoded
// per texel with trilinear filtering made texture sampling half of the meshes' cost (the
// meshes' part 23.4 -> 16.5 ms a frame under the same load; docs/PERFORMANCE.md).
unsigned upload_texture(const MeshTexture& texture) {
  unsigned id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, texture.width, texture.height, 0, GL_RGBA,
               GL_UNSIGNED_BYTE, texture.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  const GLint wrap = texture.repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glBindTexture(GL_TEXTURE_2D, 0);
  return id;
}

}  // namespace

SkinnedMeshRenderer::~SkinnedMeshRenderer() {
  for (auto& [key, gpu] : cache_) release(gpu);
  if (skinning_texture_) glDeleteTextures(1, &skinning_texture_);
  if (skinning_buffer_) glDeleteBuffers(1, &skinning_buffer_);
}

Status SkinnedMeshRenderer::init(const std::string& shader_dir) {
  if (Status s =
          program_.load(shader_dir + "/skinned_mesh.vert", shader_dir + "/skinned_mesh.frag");
      !s) {
    return s;
  }
  glGenBuffers(1, &skinning_buffer_);
  glBindBuffer(GL_TEXTURE_BUFFER, skinning_buffer_);
  glBufferData(GL_TEXTURE_BUFFER, sizeof(glm::mat4), nullptr, GL_STREAM_DRAW);
  glGenTextures(1, &skinning_texture_);
  glBindTexture(GL_TEXTURE_BUFFER, skinning_texture_);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, skinning_buffer_);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  return Status::Ok();
}

void SkinnedMeshRenderer::release(GpuMesh& gpu) {
  for (GpuPrimitive& p : gpu.primitives) {
    if (p.vbo) glDeleteBuffers(1, &p.vbo);
    if (p.ibo) glDeleteBuffers(1, &p.ibo);
    if (p.vao) glDeleteVertexArrays(1, &p.vao);
  }
  if (!gpu.textures.empty())
    glDeleteTextures(static_cast<GLsizei>(gpu.textures.size()), gpu.textures.data());
  gpu.primitives.clear();
  gpu.textures.clear();
}

void SkinnedMeshRenderer::collect() {
  for (auto it = cache_.begin(); it != cache_.end();) {
    if (it->second.source.expired()) {
      release(it->second);
      it = cache_.erase(it);
    } else {
      ++it;
    }
  }
}

SkinnedMeshRenderer::GpuMesh& SkinnedMeshRenderer::upload(
    const std::shared_ptr<const SkinnedMesh>& mesh) {
  auto found = cache_.find(mesh.get());
  if (found != cache_.end()) {
    // The same address may belong to a new mesh once the old one is gone.
    if (found->second.source.lock() == mesh) return found->second;
    release(found->second);
    cache_.erase(found);
  }
  GpuMesh gpu;
  gpu.source = mesh;
  for (const MeshTexture& t : mesh->textures) gpu.textures.push_back(upload_texture(t));
  std::vector<Vertex> vertices;
  for (const MeshPrimitive& p : mesh->primitives) {
    vertices.resize(p.num_vertices());
    for (size_t v = 0; v < vertices.size(); ++v) {
      Vertex& out = vertices[v];
      out.position = p.positions[v];
      out.normal = p.normals[v];
      out.uv = p.uvs.empty() ? glm::vec2(0.0f) : p.uvs[v];
      for (int k = 0; k < 4; ++k) out.joints[k] = p.joints[v][k];
      out.weights = p.weights[v];
    }
    GpuPrimitive g;
    g.index_count = static_cast<int>(p.indices.size());
    g.material = p.material;
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                 vertices.data(), GL_STATIC_DRAW);
    const GLsizei stride = sizeof(Vertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(Vertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(Vertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(Vertex, uv)));
    glEnableVertexAttribArray(3);
    glVertexAttribIPointer(3, 4, GL_UNSIGNED_SHORT, stride,
                           reinterpret_cast<void*>(offsetof(Vertex, joints)));
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(Vertex, weights)));
    glGenBuffers(1, &g.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(p.indices.size() * sizeof(uint32_t)), p.indices.data(),
                 GL_STATIC_DRAW);
    glBindVertexArray(0);
    gpu.primitives.push_back(g);
  }
  return cache_.emplace(mesh.get(), std::move(gpu)).first->second;
}

long long SkinnedMeshRenderer::draw(const std::shared_ptr<const SkinnedMesh>& mesh,
                                    std::span<const glm::mat4> skinning,
                                    const MeshDrawParams& params) {
  if (!mesh || mesh->empty() || skinning.size() < mesh->skin_joints.size() || !program_.id())
    return 0;
  GpuMesh& gpu = upload(mesh);
  // Fresh storage for every draw (orphaning), as for the capsules' instances.
  glBindBuffer(GL_TEXTURE_BUFFER, skinning_buffer_);
  glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(skinning.size() * sizeof(glm::mat4)),
               skinning.data(), GL_STREAM_DRAW);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  glActiveTexture(GL_TEXTURE0 + kSkinningUnit);
  glBindTexture(GL_TEXTURE_BUFFER, skinning_texture_);

  program_.use();
  program_.set("u_view_projection", params.view_projection);
  program_.set("u_camera_pos", params.camera_pos);
  program_.set("u_light_dir", params.light_dir);
  program_.set("u_rim_color", params.rim_color);
  program_.set("u_opacity", params.opacity);
  program_.set("u_skinning", static_cast<int>(kSkinningUnit));
  program_.set("u_base_color_texture", static_cast<int>(kBaseColorUnit));
  if (params.depth_only) glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);

  long long triangles = 0;
  for (const GpuPrimitive& g : gpu.primitives) {
    const MeshMaterial* m = g.material >= 0 && g.material < static_cast<int>(mesh->materials.size())
                                ? &mesh->materials[static_cast<size_t>(g.material)]
                                : nullptr;
    const glm::vec4 base = m ? m->base_color : glm::vec4(0.72f, 0.72f, 0.74f, 1.0f);
    const int texture = m ? m->base_color_texture : -1;
    program_.set("u_base_color", base);
    program_.set("u_has_texture", texture >= 0 ? 1 : 0);
    program_.set("u_alpha_cutoff", m ? m->alpha_cutoff : -1.0f);
    glActiveTexture(GL_TEXTURE0 + kBaseColorUnit);
    glBindTexture(GL_TEXTURE_2D, texture >= 0 ? gpu.textures[static_cast<size_t>(texture)] : 0);
    if (m && m->double_sided) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
      glFrontFace(GL_CCW);
    }
    glBindVertexArray(g.vao);
    glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
    triangles += g.index_count / 3;
  }
  glBindVertexArray(0);
  glDisable(GL_CULL_FACE);
  if (params.depth_only) glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(GL_TEXTURE0 + kSkinningUnit);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glActiveTexture(GL_TEXTURE0);
  return triangles;
}

}  // namespace styleerd::render
