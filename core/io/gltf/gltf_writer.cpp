// GltfWriter: a tinygltf::Model is built (from scratch, or from the clip's source document so
// meshes, materials, images and skins survive) and serialized by tinygltf.
#include "core/io/gltf/gltf_writer.h"

#include <algorithm>
#include <map>
#include <utility>

#include "core/io/atomic_file.h"
#include "core/io/gltf/gltf_accessors.h"
#include "core/io/gltf/gltf_document.h"
#include "core/io/motion_file.h"
#include "core/motion/printable_text.h"

namespace styleerd {

namespace {

using gltf::add_float_accessor;
using gltf::add_view;
using gltf::ancestors_of;
using gltf::append_bytes;
using gltf::decompose;
using gltf::file_error;
using gltf::is_trs_path;
using gltf::kFpsExtra;
using gltf::Model;
using gltf::node_parents;
using gltf::node_rest;
using gltf::to_matrix;
using gltf::Trs;
using gltf::view_bytes;

// Below this, a written channel is indistinguishable from the node's rest value and is left
// out (file units; well under the 1e-3 m round-trip tolerance).
constexpr float kConstantTolerance = 1e-6f;

void set_node_transform(tinygltf::Node& node, const Trs& trs) {
  node.matrix.clear();
  node.translation.clear();
  node.rotation.clear();
  node.scale.clear();
  if (trs.translation != glm::vec3(0.0f)) {
    node.translation = {trs.translation.x, trs.translation.y, trs.translation.z};
  }
  const glm::quat q = glm::normalize(trs.rotation);
  if (q != glm::quat(1.0f, 0.0f, 0.0f, 0.0f)) node.rotation = {q.x, q.y, q.z, q.w};
  if (trs.scale != glm::vec3(1.0f)) node.scale = {trs.scale.x, trs.scale.y, trs.scale.z};
}

// Where a clip's joints go in the written document, and how its values map to node values.
struct WriteTarget {
  std::vector<int> joint_nodes;
  float metres_per_unit = 1.0f;
  // Inverse of the world transform of the nodes above the root joint: the reader folded it
  // into the root, the writer takes it out again.
  glm::mat4 above_root_inverse{1.0f};
  bool above_identity = true;
};

Trs clip_local(const Clip& clip, int frame, int joint) {
  return {clip.translation(frame, joint), clip.rotations(frame)[joint], clip.scale(frame, joint)};
}

Trs to_file(const WriteTarget& target, Trs trs, bool is_root) {
  trs.translation /= target.metres_per_unit;
  if (is_root && !target.above_identity)
    trs = decompose(target.above_root_inverse * to_matrix(trs));
  trs.rotation = glm::normalize(trs.rotation);
  return trs;
}

// Is the clip's source document usable for writing back, with its joints where the document
// has them? Anything else (a retargeted skeleton, another file's joints) is written fresh.
const Model* source_document(const Clip& clip) {
  if (clip.source.format != SourceFormat::kGltf || !clip.source.gltf_document) return nullptr;
  const auto* model = static_cast<const Model*>(clip.source.gltf_document.get());
  const std::vector<int>& nodes = clip.source.gltf_joint_nodes;
  if (static_cast<int>(nodes.size()) != clip.num_joints()) return nullptr;
  Result<std::vector<int>> parents = node_parents(*model, clip.source.path);
  if (!parents) return nullptr;
  std::vector<char> seen(model->nodes.size(), 0);
  for (int j = 0; j < clip.num_joints(); ++j) {
    const int node = nodes[j];
    if (node < 0 || node >= static_cast<int>(model->nodes.size()) || seen[node]) return nullptr;
    seen[node] = 1;
    if (j > 0 && (*parents)[node] != nodes[clip.skeleton.parents[j]]) return nullptr;
  }
  return model;
}

// What a write-back keeps of a clip's source animation besides the joints: morph weights, and
// the channels of nodes that are neither joints nor above the root (props). Sampler indices
// are this struct's own; accessor indices are the source's until repack_source remaps them.
struct KeptChannels {
  std::vector<tinygltf::AnimationSampler> samplers;
  std::vector<tinygltf::AnimationChannel> channels;
};

KeptChannels kept_channels(const Model& source, int animation, const std::vector<int>& joint_nodes,
                           const std::vector<int>& node_parents) {
  KeptChannels kept;
  if (animation < 0 || animation >= static_cast<int>(source.animations.size())) return kept;
  std::vector<char> carried(source.nodes.size(), 0);
  for (int node : joint_nodes) carried[static_cast<size_t>(node)] = 1;
  if (!joint_nodes.empty()) {
    for (int node : ancestors_of(node_parents, joint_nodes[0]))
      carried[static_cast<size_t>(node)] = 1;
  }
  const tinygltf::Animation& anim = source.animations[static_cast<size_t>(animation)];
  for (const tinygltf::AnimationChannel& channel : anim.channels) {
    const int node = channel.target_node;
    if (node < 0 || node >= static_cast<int>(source.nodes.size())) continue;
    if (channel.sampler < 0 || channel.sampler >= static_cast<int>(anim.samplers.size())) continue;
    const bool weights = channel.target_path == "weights";
    if (!weights && (!is_trs_path(channel.target_path) || carried[static_cast<size_t>(node)])) {
      continue;
    }
    kept.samplers.push_back(anim.samplers[static_cast<size_t>(channel.sampler)]);
    tinygltf::AnimationChannel copy = channel;
    copy.sampler = static_cast<int>(kept.samplers.size()) - 1;
    kept.channels.push_back(copy);
  }
  return kept;
}

// Drops the source's animations and the accessors and buffer views only they used, and packs
// every remaining buffer view and image into one buffer. Documents that use extensions keep
// every accessor, view and buffer (extensions may point at them by index); our data is then
// appended to buffer 0.
Status repack_source(Model& out, const std::string& path, std::vector<KeptChannels>& kept) {
  const size_t num_accessors = out.accessors.size();
  std::vector<char> used(num_accessors, 0), animated(num_accessors, 0);
  auto mark = [&](std::vector<char>& flags, int index) {
    if (index >= 0 && index < static_cast<int>(num_accessors)) flags[index] = 1;
  };
  for (const tinygltf::Mesh& mesh : out.meshes) {
    for (const tinygltf::Primitive& primitive : mesh.primitives) {
      for (const auto& [name, index] : primitive.attributes) mark(used, index);
      mark(used, primitive.indices);
      for (const auto& target : primitive.targets) {
        for (const auto& [name, index] : target) mark(used, index);
      }
    }
  }
  for (const tinygltf::Skin& skin : out.skins) mark(used, skin.inverseBindMatrices);
  for (const KeptChannels& k : kept) {
    for (const tinygltf::AnimationSampler& sampler : k.samplers) {
      mark(used, sampler.input);
      mark(used, sampler.output);
    }
  }
  for (const tinygltf::Animation& animation : out.animations) {
    for (const tinygltf::AnimationSampler& sampler : animation.samplers) {
      mark(animated, sampler.input);
      mark(animated, sampler.output);
    }
  }
  out.animations.clear();

  if (!out.extensionsUsed.empty()) {
    if (out.buffers.empty()) out.buffers.emplace_back();
    for (tinygltf::Buffer& buffer : out.buffers) buffer.uri.clear();  // embedded on output
    for (tinygltf::Image& image : out.images) {
      if (image.as_is && !image.image.empty()) {
        image.bufferView = add_view(out, image.image.data(), image.image.size());
        image.uri.clear();
      }
    }
    return Status::Ok();
  }

  // Accessors: keep those anything but an animation uses.
  std::vector<int> accessor_map(num_accessors, -1);
  std::vector<tinygltf::Accessor> accessors;
  for (size_t i = 0; i < num_accessors; ++i) {
    if (used[i] || !animated[i]) {
      accessor_map[i] = static_cast<int>(accessors.size());
      accessors.push_back(out.accessors[i]);
    }
  }
  auto remap_accessor = [&](int& index, const std::string& what) -> Status {
    if (index < 0) return Status::Ok();
    if (index >= static_cast<int>(num_accessors)) {
      return file_error(
          path, what + " uses accessor " + std::to_string(index) + ", which does not exist");
    }
    index = accessor_map[index];
    return Status::Ok();
  };
  for (size_t m = 0; m < out.meshes.size(); ++m) {
    const std::string what = "mesh " + std::to_string(m);
    for (tinygltf::Primitive& primitive : out.meshes[m].primitives) {
      for (auto& [name, index] : primitive.attributes) {
        if (Status s = remap_accessor(index, what); !s) return s;
      }
      if (Status s = remap_accessor(primitive.indices, what); !s) return s;
      for (auto& target : primitive.targets) {
        for (auto& [name, index] : target) {
          if (Status s = remap_accessor(index, what); !s) return s;
        }
      }
    }
  }
  for (size_t s = 0; s < out.skins.size(); ++s) {
    if (Status status =
            remap_accessor(out.skins[s].inverseBindMatrices, "skin " + std::to_string(s));
        !status) {
      return status;
    }
  }
  for (KeptChannels& k : kept) {
    for (tinygltf::AnimationSampler& sampler : k.samplers) {
      if (Status s = remap_accessor(sampler.input, "a kept animation sampler"); !s) return s;
      if (Status s = remap_accessor(sampler.output, "a kept animation sampler"); !s) return s;
    }
  }

  // Buffer views: those the kept accessors and undecoded images use, packed into one buffer.
  const Model source_views = [&] {
    Model views;
    views.bufferViews = std::move(out.bufferViews);
    views.buffers = std::move(out.buffers);
    return views;
  }();
  out.bufferViews.clear();
  out.buffers.assign(1, tinygltf::Buffer());
  std::map<int, int> view_map;
  auto copy_view = [&](int& view, const std::string& what) -> Status {
    if (view < 0) return Status::Ok();
    if (auto it = view_map.find(view); it != view_map.end()) {
      view = it->second;
      return Status::Ok();
    }
    Result<const unsigned char*> bytes = view_bytes(source_views, view, 0, 0, what, path);
    if (!bytes) return Error{bytes.error()};
    tinygltf::BufferView copy = source_views.bufferViews[view];
    copy.buffer = 0;
    copy.byteOffset = append_bytes(out, *bytes, copy.byteLength);
    out.bufferViews.push_back(copy);
    view_map[view] = static_cast<int>(out.bufferViews.size()) - 1;
    view = view_map[view];
    return Status::Ok();
  };
  for (size_t i = 0; i < accessors.size(); ++i) {
    tinygltf::Accessor& a = accessors[i];
    const std::string what = "accessor " + std::to_string(i);
    if (Status s = copy_view(a.bufferView, what); !s) return s;
    if (a.sparse.isSparse) {
      if (Status s = copy_view(a.sparse.indices.bufferView, what); !s) return s;
      if (Status s = copy_view(a.sparse.values.bufferView, what); !s) return s;
    }
  }
  out.accessors = std::move(accessors);
  for (size_t i = 0; i < out.images.size(); ++i) {
    tinygltf::Image& image = out.images[i];
    if (image.as_is && !image.image.empty()) {
      image.bufferView = add_view(out, image.image.data(), image.image.size());
      image.uri.clear();
    } else if (image.bufferView >= 0) {
      if (Status s = copy_view(image.bufferView, "image " + std::to_string(i)); !s) return s;
    }
  }
  return Status::Ok();
}

// Skeleton nodes, one scene and a skin with inverse bind matrices, for a clip that did not
// come from a glTF document.
void build_fresh(Model& out, const Skeleton& skeleton, WriteTarget& target) {
  const int n = skeleton.num_joints();
  out.buffers.assign(1, tinygltf::Buffer());
  std::vector<glm::mat4> world(n);
  std::vector<float> inverse_bind;
  inverse_bind.reserve(static_cast<size_t>(n) * 16);
  for (int j = 0; j < n; ++j) {
    const Trs rest{skeleton.rest_offsets[j], skeleton.rest_rotations[j], skeleton.rest_scales[j]};
    tinygltf::Node node;
    node.name = skeleton.names[j];
    set_node_transform(node, rest);
    out.nodes.push_back(node);
    const int parent = skeleton.parents[j];
    if (parent != kNoParent) out.nodes[parent].children.push_back(j);
    world[j] = parent == kNoParent ? to_matrix(rest) : world[parent] * to_matrix(rest);
    glm::mat4 ibm = glm::inverse(world[j]);
    // An inverse bind matrix must be affine with an exact (0, 0, 0, 1) last row.
    ibm[0][3] = ibm[1][3] = ibm[2][3] = 0.0f;
    ibm[3][3] = 1.0f;
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) inverse_bind.push_back(ibm[c][r]);
    }
    target.joint_nodes.push_back(j);
  }
  tinygltf::Scene scene;
  scene.nodes = {0};
  out.scenes.push_back(scene);
  out.defaultScene = 0;
  tinygltf::Skin skin;
  skin.name = "skeleton";
  skin.skeleton = 0;
  skin.joints = target.joint_nodes;
  skin.inverseBindMatrices = add_float_accessor(out, inverse_bind, TINYGLTF_TYPE_MAT4, false);
  out.skins.push_back(skin);
}

void add_channel(tinygltf::Animation& animation, int input, int output, int node,
                 const char* target_path) {
  tinygltf::AnimationSampler sampler;
  sampler.input = input;
  sampler.output = output;
  sampler.interpolation = "LINEAR";
  animation.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
  channel.target_node = node;
  channel.target_path = target_path;
  animation.channels.push_back(channel);
}

// One animation: keys at t = k / fps, a rotation channel per joint, translation and scale
// channels where they differ from the node's rest value. False when the job was cancelled.
bool add_animation(Model& out, const Clip& clip, int index, const std::vector<Trs>& node_rests,
                   const WriteTarget& target, std::map<std::pair<int, double>, int>& inputs,
                   const KeptChannels& kept, ProgressPart progress) {
  const int frames = clip.num_frames();
  ProgressSteps steps(progress, clip.num_joints(), 1);  // a joint's every frame at a time
  tinygltf::Animation animation;
  animation.name = clip.name.empty() ? "animation_" + std::to_string(index) : clip.name;
  animation.extras =
      tinygltf::Value(tinygltf::Value::Object{{kFpsExtra, tinygltf::Value(clip.fps)}});
  const auto key = std::make_pair(frames, clip.fps);
  if (inputs.find(key) == inputs.end()) {
    std::vector<float> times(frames);
    for (int k = 0; k < frames; ++k) times[k] = static_cast<float>(k / clip.fps);
    inputs[key] = add_float_accessor(out, times, TINYGLTF_TYPE_SCALAR, true);
  }
  const int input = inputs[key];
  std::vector<Trs> values(frames);
  for (int j = 0; j < clip.num_joints(); ++j) {
    if (!steps.step(j - 1)) return false;
    float translation_change = 0.0f, scale_change = 0.0f;
    for (int k = 0; k < frames; ++k) {
      values[k] = to_file(target, clip_local(clip, k, j), j == 0);
      translation_change = std::max(translation_change,
                                    glm::length(values[k].translation - node_rests[j].translation));
      scale_change = std::max(scale_change, glm::length(values[k].scale - node_rests[j].scale));
    }
    std::vector<float> rotations;
    rotations.reserve(static_cast<size_t>(frames) * 4);
    glm::quat previous = values[0].rotation;
    for (int k = 0; k < frames; ++k) {
      glm::quat q = values[k].rotation;
      if (glm::dot(q, previous) < 0.0f) q = -q;  // keep the sign continuous for LINEAR slerp
      previous = q;
      rotations.insert(rotations.end(), {q.x, q.y, q.z, q.w});
    }
    const int node = target.joint_nodes[j];
    add_channel(animation, input, add_float_accessor(out, rotations, TINYGLTF_TYPE_VEC4, false),
                node, "rotation");
    if (j == 0 || translation_change > kConstantTolerance) {
      std::vector<float> translations;
      translations.reserve(static_cast<size_t>(frames) * 3);
      for (const Trs& v : values) {
        translations.insert(translations.end(),
                            {v.translation.x, v.translation.y, v.translation.z});
      }
      add_channel(animation, input,
                  add_float_accessor(out, translations, TINYGLTF_TYPE_VEC3, false), node,
                  "translation");
    }
    if (scale_change > kConstantTolerance) {
      std::vector<float> scales;
      scales.reserve(static_cast<size_t>(frames) * 3);
      for (const Trs& v : values) scales.insert(scales.end(), {v.scale.x, v.scale.y, v.scale.z});
      add_channel(animation, input, add_float_accessor(out, scales, TINYGLTF_TYPE_VEC3, false),
                  node, "scale");
    }
  }
  const int first_kept = static_cast<int>(animation.samplers.size());
  animation.samplers.insert(animation.samplers.end(), kept.samplers.begin(), kept.samplers.end());
  for (tinygltf::AnimationChannel channel : kept.channels) {
    channel.sampler += first_kept;
    animation.channels.push_back(channel);
  }
  out.animations.push_back(std::move(animation));
  return steps.finish();
}

bool same_skeleton(const Skeleton& a, const Skeleton& b) {
  return a.names == b.names && a.parents == b.parents;
}

}  // namespace

Status GltfWriter::write_file(std::span<const Clip> clips, const std::string& path,
                              JobProgress* progress) {
  const std::string ext = file_extension(path);
  if (ext != ".gltf" && ext != ".glb") {
    return file_error(path, "a glTF file must end in .gltf or .glb");
  }
  if (clips.empty()) return file_error(path, "nothing to write (no clips)");
  const Clip& first = clips.front();
  // A problem of a clip is named after the file it came from.
  auto clip_error = [&](const Clip& clip, const std::string& problem) {
    const std::string what = "clip '" + printable_text(clip.name) + "': " + problem;
    if (clip.source.path.empty()) return file_error(path, what);
    return file_error(clip.source.path, what + " (" + path + " not written)");
  };
  for (const Clip& clip : clips) {
    if (std::string problem = clip.validate(); !problem.empty()) return clip_error(clip, problem);
    // glTF is JSON, which must be UTF-8; names from a BVH or a file name need not be.
    if (!is_valid_utf8(clip.name)) {
      return clip_error(clip, "the name is not valid UTF-8, which glTF requires");
    }
    for (const std::string& name : clip.skeleton.names) {
      if (!is_valid_utf8(name)) {
        return clip_error(clip, "joint name '" + printable_text(name) +
                                    "' is not valid UTF-8, which glTF requires");
      }
    }
    if (clip.num_frames() == 0) return file_error(path, "clip '" + clip.name + "' has no frames");
    if (!same_skeleton(clip.skeleton, first.skeleton)) {
      return file_error(
          path, "clip '" + clip.name + "' is on another skeleton than clip '" + first.name + "'");
    }
  }

  Model out;
  WriteTarget target;
  std::vector<Trs> node_rests;
  const Skeleton& skeleton = first.skeleton;
  std::vector<KeptChannels> kept(clips.size());
  if (const Model* source = source_document(first)) {
    Result<std::vector<int>> source_parents = node_parents(*source, first.source.path);
    if (!source_parents) return file_error(path, source_parents.error());
    for (size_t i = 0; i < clips.size(); ++i) {
      // Only clips of this same document carry its other channels along.
      if (clips[i].source.gltf_document != first.source.gltf_document) continue;
      kept[i] = kept_channels(*source, clips[i].source.gltf_animation,
                              first.source.gltf_joint_nodes, *source_parents);
    }
    out = *source;
    if (Status s = repack_source(out, first.source.path, kept); !s) {
      return file_error(path, s.error());
    }
    target.joint_nodes = first.source.gltf_joint_nodes;
    target.metres_per_unit = first.source.metres_per_unit > 0 ? first.source.metres_per_unit : 1;
    Result<std::vector<int>> parents = node_parents(*source, first.source.path);
    glm::mat4 above(1.0f);
    for (int node : ancestors_of(*parents, target.joint_nodes[0])) {
      Result<Trs> rest = node_rest(source->nodes[node], node, first.source.path);
      if (!rest) return file_error(path, rest.error());
      above = above * to_matrix(*rest);
    }
    target.above_identity = above == glm::mat4(1.0f);
    target.above_root_inverse = glm::inverse(above);
  } else {
    build_fresh(out, skeleton, target);
  }
  out.asset.version = "2.0";
  out.asset.generator = "StyleERD Studio";
  for (int j = 0; j < skeleton.num_joints(); ++j) {
    const Trs rest{skeleton.rest_offsets[j], skeleton.rest_rotations[j], skeleton.rest_scales[j]};
    node_rests.push_back(to_file(target, rest, j == 0));
    set_node_transform(out.nodes[target.joint_nodes[j]], node_rests.back());
  }
  std::map<std::pair<int, double>, int> inputs;
  for (size_t i = 0; i < clips.size(); ++i) {
    if (!add_animation(out, clips[i], static_cast<int>(i), node_rests, target, inputs, kept[i],
                       {progress, clips[i].num_frames()}))
      return cancelled_error();
  }

  Result<std::string> bytes = gltf::serialize_document(out, ext == ".glb", path);
  if (!bytes) return Status(Error{bytes.error()});
  if (progress && progress->cancelled()) return cancelled_error();
  return write_file_atomically(path, *bytes);
}

}  // namespace styleerd
