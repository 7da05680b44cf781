// GltfReader: the document is parsed by tinygltf (gltf_document.cpp), every accessor we read
// is bounds-checked (gltf_accessors.cpp), keys are sampled with KeyframeTrack.
#include "core/io/gltf/gltf_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <unordered_set>
#include <utility>

#include "core/io/gltf/gltf_accessors.h"
#include "core/io/gltf/gltf_document.h"
#include "core/io/input_limits.h"
#include "core/io/keyframe_track.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/printable_text.h"

namespace styleerd {

namespace {

using gltf::ancestors_of;
using gltf::decompose;
using gltf::file_error;
using gltf::is_trs_path;
using gltf::kFpsExtra;
using gltf::load_document;
using gltf::Model;
using gltf::node_parents;
using gltf::node_rest;
using gltf::read_floats;
using gltf::to_matrix;
using gltf::Trs;

constexpr double kDefaultFps = 30.0;

// The lowest node that has every seed in its subtree (a seed may be it), or -1 when the seeds
// lie in separate trees. Linear in the nodes: each seed's walk towards the root stops at the
// first node an earlier walk reached, and the answer is found by descending from the top
// while a single branch holds every seed.
int lowest_common_ancestor(const std::vector<int>& parents, const std::vector<int>& seeds) {
  const size_t n = parents.size();
  std::vector<char> reached(n, 0), is_seed(n, 0);
  std::vector<int> reached_children(n, 0), one_child(n, -1);
  int top = -1;
  for (int seed : seeds) {
    is_seed[seed] = 1;
    if (reached[seed]) continue;
    reached[seed] = 1;
    int child = seed;
    int p = parents[seed];
    for (; p != -1; child = p, p = parents[p]) {
      ++reached_children[p];
      one_child[p] = child;
      if (reached[p]) break;
      reached[p] = 1;
    }
    if (p == -1) {
      if (top != -1 && top != child) return -1;
      top = child;
    }
  }
  int root = top;
  while (root >= 0 && !is_seed[root] && reached_children[root] == 1) root = one_child[root];
  return root;
}

struct SkeletonLayout {
  std::vector<int> nodes;      // joint -> node index, parents before children
  std::vector<int> parents;    // joint -> parent joint (kNoParent for the root)
  std::vector<int> ancestors;  // nodes above nodes[0], outermost first
};

std::vector<int> scene_roots(const Model& model, const std::vector<int>& parents) {
  std::vector<int> roots;
  const int n = static_cast<int>(model.nodes.size());
  if (!model.scenes.empty()) {
    const int scene = model.defaultScene >= 0 && model.defaultScene < int(model.scenes.size())
                          ? model.defaultScene
                          : 0;
    for (int node : model.scenes[scene].nodes) {
      if (node >= 0 && node < n && parents[node] == -1) roots.push_back(node);
    }
  }
  if (roots.empty()) {
    for (int i = 0; i < n; ++i) {
      if (parents[i] == -1) roots.push_back(i);
    }
  }
  return roots;
}

// The skin's joints plus the nodes that connect them (or, with no skin, the tree below the
// animated nodes' common ancestor), ordered parents before children.
Result<SkeletonLayout> choose_layout(const Model& model, const std::vector<int>& parents,
                                     int animation, const std::string& path) {
  const int n = static_cast<int>(model.nodes.size());
  int skin = -1;
  for (int i = 0; i < n && skin < 0; ++i) {
    if (model.nodes[i].skin >= 0) skin = model.nodes[i].skin;
  }
  if (skin < 0 && !model.skins.empty()) skin = 0;
  if (skin >= static_cast<int>(model.skins.size())) {
    return file_error(path, "a node uses skin " + std::to_string(skin) + ", which does not exist");
  }
  std::vector<int> seeds;
  if (skin >= 0) {
    seeds = model.skins[skin].joints;
    if (seeds.empty()) return file_error(path, "skin " + std::to_string(skin) + " has no joints");
    for (int joint : seeds) {
      if (joint < 0 || joint >= n) {
        return file_error(path, "skin " + std::to_string(skin) + " lists joint node " +
                                    std::to_string(joint) + ", which does not exist");
      }
    }
  } else {
    if (animation >= 0) {
      for (const tinygltf::AnimationChannel& channel : model.animations[animation].channels) {
        if (channel.target_node >= 0 && channel.target_node < n &&
            is_trs_path(channel.target_path)) {
          seeds.push_back(channel.target_node);
        }
      }
    }
    if (seeds.empty()) seeds.push_back(scene_roots(model, parents).front());
  }
  int root = lowest_common_ancestor(parents, seeds);
  if (root < 0) {
    return file_error(path, skin >= 0 ? "the joints of skin " + std::to_string(skin) +
                                            " do not share a common root node"
                                      : "the animated nodes lie in separate node trees");
  }
  // Without a skin the whole tree is the skeleton, from its top node down.
  while (skin < 0 && parents[root] != -1) root = parents[root];
  std::vector<char> member(n, 0);
  if (skin >= 0) {
    for (int seed : seeds) {
      // A node already marked has its path up to the root marked too.
      for (int p = seed; p != -1 && !member[p]; p = parents[p]) {
        member[p] = 1;
        if (p == root) break;
      }
    }
  } else {
    std::vector<int> stack = {root};
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      member[node] = 1;
      for (int child : model.nodes[node].children) stack.push_back(child);
    }
  }
  SkeletonLayout layout;
  // Node index order when it already puts parents first (files we write, most exporters),
  // so that a round trip keeps the joint order; otherwise depth-first from the root.
  bool ascending_ok = true;
  for (int i = 0; i < n && ascending_ok; ++i) {
    if (member[i] && i != root && !(parents[i] < i && member[parents[i]])) ascending_ok = false;
    if (member[i] && i < root) ascending_ok = false;
  }
  if (ascending_ok) {
    for (int i = 0; i < n; ++i) {
      if (member[i]) layout.nodes.push_back(i);
    }
  } else {
    std::vector<int> stack = {root};
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      layout.nodes.push_back(node);
      const std::vector<int>& children = model.nodes[node].children;
      for (auto it = children.rbegin(); it != children.rend(); ++it) {
        if (member[*it]) stack.push_back(*it);
      }
    }
  }
  std::vector<int> joint_of_node(n, -1);
  for (int j = 0; j < static_cast<int>(layout.nodes.size()); ++j)
    joint_of_node[layout.nodes[j]] = j;
  for (int node : layout.nodes) {
    layout.parents.push_back(node == root ? kNoParent : joint_of_node[parents[node]]);
  }
  layout.ancestors = ancestors_of(parents, root);
  return layout;
}

struct NodeTracks {
  const KeyframeTrack* translation = nullptr;
  const KeyframeTrack* rotation = nullptr;
  const KeyframeTrack* scale = nullptr;
  bool any() const { return translation || rotation || scale; }
};

Result<KeyframeTrack> load_track(const Model& model, int animation, int channel, int components,
                                 const std::string& path) {
  const tinygltf::Animation& anim = model.animations[animation];
  const int sampler_index = anim.channels[channel].sampler;
  const std::string where = "animation " + std::to_string(animation);
  if (sampler_index < 0 || sampler_index >= static_cast<int>(anim.samplers.size())) {
    return file_error(path, where + " channel " + std::to_string(channel) + " uses sampler " +
                                std::to_string(sampler_index) + ", which does not exist");
  }
  const tinygltf::AnimationSampler& sampler = anim.samplers[sampler_index];
  const std::string context = where + " sampler " + std::to_string(sampler_index);
  KeyframeTrack track;
  track.components = components;
  if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty()) {
    track.interpolation = Interpolation::kLinear;
  } else if (sampler.interpolation == "STEP") {
    track.interpolation = Interpolation::kStep;
  } else if (sampler.interpolation == "CUBICSPLINE") {
    track.interpolation = Interpolation::kCubicSpline;
  } else {
    return file_error(path,
                      context + ": unsupported interpolation '" + sampler.interpolation + "'");
  }
  Result<std::vector<float>> times =
      read_floats(model, sampler.input, TINYGLTF_TYPE_SCALAR, false, context + " input", path);
  if (!times) return Error{times.error()};
  Result<std::vector<float>> values =
      read_floats(model, sampler.output, components == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                  components == 4, context + " output", path);
  if (!values) return Error{values.error()};
  track.times = std::move(times).value();
  track.values = std::move(values).value();
  if (std::string problem = track.validate(); !problem.empty()) {
    return file_error(path, context + ": " + problem);
  }
  if (components == 4 && !track.align_quaternions()) {
    return file_error(path, context + ": a rotation key has zero length");
  }
  return track;
}

// Finite local values can still leave the float range in the world: a translation near
// FLT_MAX under a rotated parent, or scales multiplied down a chain, make a world position of
// inf or, as inf - inf, NaN (a fuzz_gltf finding). Such a clip cannot be drawn, measured or
// written and read back, so it is refused. One frame at a time: no frames x joints buffer.
std::string world_position_problem(const Clip& clip) {
  const int n = clip.num_joints();
  std::vector<glm::vec3> positions(n);
  std::vector<glm::quat> rotations(n);
  for (int f = 0; f < clip.num_frames(); ++f) {
    forward_kinematics(clip, f, positions, rotations);
    for (int j = 0; j < n; ++j) {
      const glm::vec3& p = positions[j];
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) continue;
      return "world position of joint '" + printable_text(clip.skeleton.names[j]) + "' at frame " +
             std::to_string(f) +
             " is not finite (its translations or scales, with its parents', are too large)";
    }
  }
  return {};
}

std::string animation_name(const Model& model, int index) {
  const std::string& name = model.animations[index].name;
  return name.empty() ? "animation_" + std::to_string(index) : name;
}

}  // namespace

Result<std::vector<std::string>> GltfReader::animation_names(const std::string& path) {
  Result<std::shared_ptr<Model>> document = load_document(path);
  if (!document) return Error{document.error()};
  std::vector<std::string> names;
  for (int i = 0; i < static_cast<int>((*document)->animations.size()); ++i) {
    names.push_back(animation_name(**document, i));
  }
  return names;
}

Result<Clip> GltfReader::read_file(const std::string& path, const ReadOptions& options) {
  if (!(options.sample_fps >= 0.0) || options.sample_fps > kMaxFps) {
    return file_error(path, "sample rate " + std::to_string(options.sample_fps) +
                                " fps is out of range (0 < fps <= 1000)");
  }
  if (!(options.metres_per_unit >= 0.0f) || !std::isfinite(options.metres_per_unit)) {
    return file_error(path, "metres per unit must be positive");
  }
  Result<std::shared_ptr<Model>> document = load_document(path, options.warnings);
  if (!document) return Error{document.error()};
  const Model& model = **document;
  const int num_animations = static_cast<int>(model.animations.size());
  int animation = -1;
  if (num_animations > 0) {
    animation = options.animation_index < 0 ? 0 : options.animation_index;
  }
  if (animation >= num_animations || (num_animations == 0 && options.animation_index > 0)) {
    return file_error(path, "animation " + std::to_string(options.animation_index) +
                                " does not exist (the file has " + std::to_string(num_animations) +
                                ")");
  }

  Result<std::vector<int>> parents = node_parents(model, path);
  if (!parents) return Error{parents.error()};
  const int num_nodes = static_cast<int>(model.nodes.size());
  std::vector<Trs> rests;
  rests.reserve(num_nodes);
  for (int i = 0; i < num_nodes; ++i) {
    Result<Trs> rest = node_rest(model.nodes[i], i, path);
    if (!rest) return Error{rest.error()};
    rests.push_back(*rest);
  }
  Result<SkeletonLayout> layout_result = choose_layout(model, *parents, animation, path);
  if (!layout_result) return Error{layout_result.error()};
  const SkeletonLayout& layout = *layout_result;
  const int n = static_cast<int>(layout.nodes.size());
  if (n > kMaxJoints) {
    return file_error(path, "the skeleton has " + std::to_string(n) + " joints, more than the " +
                                std::to_string(kMaxJoints) + " this reader accepts");
  }

  // Tracks of the skeleton's nodes and of the nodes above its root.
  std::vector<char> tracked(num_nodes, 0);
  for (int node : layout.nodes) tracked[node] = 1;
  for (int node : layout.ancestors) tracked[node] = 1;
  std::vector<NodeTracks> tracks(num_nodes);
  std::vector<std::unique_ptr<KeyframeTrack>> storage;
  double end_seconds = 0.0;
  if (animation >= 0) {
    const tinygltf::Animation& anim = model.animations[animation];
    for (int c = 0; c < static_cast<int>(anim.channels.size()); ++c) {
      const tinygltf::AnimationChannel& channel = anim.channels[c];
      if (!is_trs_path(channel.target_path)) continue;  // morph weights, extensions
      if (channel.target_node < 0 || channel.target_node >= num_nodes) {
        return file_error(path, "animation " + std::to_string(animation) + " channel " +
                                    std::to_string(c) + " targets node " +
                                    std::to_string(channel.target_node) + ", which does not exist");
      }
      if (!tracked[channel.target_node]) continue;
      const bool rotation = channel.target_path == "rotation";
      Result<KeyframeTrack> track = load_track(model, animation, c, rotation ? 4 : 3, path);
      if (!track) return Error{track.error()};
      storage.push_back(std::make_unique<KeyframeTrack>(std::move(track).value()));
      end_seconds = std::max(end_seconds, static_cast<double>(storage.back()->times.back()));
      NodeTracks& node_tracks = tracks[channel.target_node];
      (rotation                               ? node_tracks.rotation
       : channel.target_path == "translation" ? node_tracks.translation
                                              : node_tracks.scale) = storage.back().get();
    }
  }

  double fps = options.sample_fps > 0.0 ? options.sample_fps : kDefaultFps;
  if (options.sample_fps == 0.0 && animation >= 0) {
    const tinygltf::Value& extras = model.animations[animation].extras;
    if (extras.IsObject() && extras.Has(kFpsExtra) && extras.Get(kFpsExtra).IsNumber()) {
      const double stored = extras.Get(kFpsExtra).GetNumberAsDouble();
      if (stored > 0.0 && stored <= kMaxFps) fps = stored;
    }
  }
  // Frame k is at k / fps; the last frame is the first at or after the last key (a hundredth
  // of a frame of slack absorbs float key times).
  const double frames_real = animation >= 0 ? std::ceil(end_seconds * fps - 0.01) + 1.0 : 1.0;
  if (end_seconds > kMaxDurationSeconds || !(frames_real <= static_cast<double>(kMaxFrames)) ||
      frames_real * n > static_cast<double>(kMaxFrameJoints)) {
    return file_error(path, "animation lasts " + std::to_string(end_seconds) + " s, " +
                                "more frames at " + std::to_string(fps) +
                                " fps than this reader accepts");
  }
  const int frames = std::max(1, static_cast<int>(frames_real));

  const float metres_per_unit = options.metres_per_unit > 0.0f ? options.metres_per_unit : 1.0f;
  auto local = [&](int node, double time) {
    Trs trs = rests[node];
    const NodeTracks& t = tracks[node];
    if (t.translation) trs.translation = t.translation->sample_vec3(time);
    if (t.rotation) trs.rotation = t.rotation->sample_quat(time);
    if (t.scale) trs.scale = t.scale->sample_vec3(time);
    return trs;
  };
  bool ancestors_animated = false;
  glm::mat4 above_rest(1.0f);
  for (int node : layout.ancestors) {
    ancestors_animated = ancestors_animated || tracks[node].any();
    above_rest = above_rest * to_matrix(rests[node]);
  }
  const bool above_identity = !ancestors_animated && above_rest == glm::mat4(1.0f);
  // The root joint's local transform with everything above it folded in.
  auto root_local = [&](const Trs& trs, double time, bool at_rest) {
    if (above_identity) return trs;
    glm::mat4 above = above_rest;
    if (ancestors_animated && !at_rest) {
      above = glm::mat4(1.0f);
      for (int node : layout.ancestors) above = above * to_matrix(local(node, time));
    }
    return decompose(above * to_matrix(trs));
  };

  Clip clip;
  std::unordered_set<std::string> used_names;  // hashed: a linear find per joint is quadratic
  used_names.reserve(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const int node = layout.nodes[j];
    std::string name = model.nodes[node].name;
    if (name.empty()) name = "node_" + std::to_string(node);
    if (used_names.count(name)) name += "_" + std::to_string(node);  // names must be unique
    used_names.insert(name);
    Trs rest = j == 0 ? root_local(rests[node], 0.0, true) : rests[node];
    clip.skeleton.add_joint(std::move(name), layout.parents[j], rest.translation * metres_per_unit,
                            rest.rotation, rest.scale);
  }
  bool animated_translations = false, animated_scales = false;
  for (int j = 0; j < n; ++j) {
    const NodeTracks& t = tracks[layout.nodes[j]];
    animated_translations = animated_translations || (j > 0 && t.translation);
    animated_scales = animated_scales || t.scale;
  }
  for (int node : layout.ancestors) animated_scales = animated_scales || tracks[node].scale;
  clip.fps = fps;
  if (animated_translations) clip.local_translations.assign(static_cast<size_t>(frames) * n, {});
  if (animated_scales) clip.local_scales.assign(static_cast<size_t>(frames) * n, glm::vec3(1));
  clip.resize(frames);
  for (int k = 0; k < frames; ++k) {
    const double time = k / fps;
    std::span<glm::quat> rotations = clip.rotations(k);
    for (int j = 0; j < n; ++j) {
      Trs trs = local(layout.nodes[j], time);
      if (j == 0) trs = root_local(trs, time, false);
      glm::quat q = glm::normalize(trs.rotation);
      // Sign continuity from frame to frame (q and -q are the same rotation).
      if (k > 0 && glm::dot(q, clip.rotations(k - 1)[j]) < 0.0f) q = -q;
      rotations[j] = q;
      const size_t i = static_cast<size_t>(k) * n + j;
      if (j == 0) clip.root_translations[k] = trs.translation * metres_per_unit;
      if (animated_translations) clip.local_translations[i] = trs.translation * metres_per_unit;
      if (animated_scales) clip.local_scales[i] = trs.scale;
    }
  }
  clip.name = animation >= 0 ? animation_name(model, animation)
                             : std::filesystem::path(path).stem().string();
  clip.source.format = SourceFormat::kGltf;
  clip.source.path = path;
  clip.source.metres_per_unit = metres_per_unit;
  clip.source.gltf_joint_nodes = layout.nodes;
  clip.source.gltf_animation = animation;
  clip.source.gltf_document = std::shared_ptr<const void>(*document, document->get());
  if (std::string problem = clip.validate(); !problem.empty()) return file_error(path, problem);
  if (std::string problem = world_position_problem(clip); !problem.empty()) {
    return file_error(path, problem);
  }
  return clip;
}

}  // namespace styleerd
