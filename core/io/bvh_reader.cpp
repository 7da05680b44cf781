#include "core/io/bvh_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>

#include "core/io/atomic_file.h"
#include "core/io/bvh_lexer.h"
#include "core/io/euler_angles.h"
#include "core/io/input_limits.h"
#include "core/motion/forward_kinematics.h"

namespace styleerd {

namespace {

using bvh_detail::is_blank;
using bvh_detail::Lexer;
using bvh_detail::parse_number;
using bvh_detail::quote_token;

// One joint's channels as read: where the position channels go and the rotation order.
struct JointChannels {
  int position_axis[3] = {-1, -1, -1};  // file channel slot (0-based within the joint) per axis
  std::string rotation_order;           // e.g. "ZXY"
  int rotation_slot[3] = {-1, -1, -1};  // slot of rotation_order[i]
  int count = 0;
  bool has_position() const {
    return position_axis[0] >= 0 || position_axis[1] >= 0 || position_axis[2] >= 0;
  }
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& name, const ReadOptions& options)
      : lexer_(text), name_(name), options_(options) {}

  Result<Clip> parse() {
    if (!parse_hierarchy()) return Error{error_};
    if (!parse_motion()) return Error{error_};
    if (!build_clip()) return Error{error_};
    return std::move(clip_);
  }

 private:
  bool fail(const std::string& problem) { return fail_at(lexer_.line(), problem); }
  bool fail_at(int line, const std::string& problem) {
    error_ = name_ + ":" + std::to_string(line) + ": " + problem;
    return false;
  }

  bool expect(std::string_view word) {
    const std::string_view t = lexer_.token();
    if (t == word) return true;
    if (t.empty()) return fail("unexpected end of file, expected '" + std::string(word) + "'");
    return fail("expected '" + std::string(word) + "', got " + quote_token(t));
  }

  bool read_number(const char* what, double* value) {
    const std::string_view t = lexer_.token();
    if (t.empty()) return fail(std::string("unexpected end of file, expected ") + what);
    if (!parse_number(t, value))
      return fail(quote_token(t) + " is not a finite number within +-1e8 (" + what + ")");
    return true;
  }

  bool read_offset(glm::dvec3* offset) {
    for (int a = 0; a < 3; ++a) {
      if (!read_number("an OFFSET value", &(*offset)[a])) return false;
    }
    return true;
  }

  // A ROOT/JOINT name: the rest of the line; a trailing '{' on the same line opens the block.
  bool read_joint_name(const char* keyword, std::string* name, bool* brace_on_line) {
    std::string_view rest = lexer_.rest_of_line();
    *brace_on_line = false;
    if (!rest.empty() && rest.back() == '{') {
      *brace_on_line = true;
      rest.remove_suffix(1);
      while (!rest.empty() && is_blank(rest.back())) rest.remove_suffix(1);
    }
    if (rest.empty()) return fail(std::string(keyword) + " without a name");
    *name = std::string(rest);
    return true;
  }

  bool read_channels(JointChannels* channels) {
    double count_value = 0;
    const std::string_view t = lexer_.token();
    if (!parse_number(t, &count_value) || count_value != std::floor(count_value) ||
        count_value < 0 || count_value > 6) {
      return fail("CHANNELS count " + quote_token(t) + " must be a whole number from 0 to 6");
    }
    channels->count = static_cast<int>(count_value);
    bool seen[6] = {};
    for (int slot = 0; slot < channels->count; ++slot) {
      const std::string_view c = lexer_.token();
      const bool known = c.size() == 9 && (c[0] == 'X' || c[0] == 'Y' || c[0] == 'Z') &&
                         (c.substr(1) == "position" || c.substr(1) == "rotation");
      if (!known) {
        if (c.empty()) return fail("unexpected end of file in CHANNELS");
        return fail("unknown channel " + quote_token(c) +
                    " (expected Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation)");
      }
      const int axis = c[0] - 'X';
      const bool rotation = c[1] == 'r';
      bool& was_seen = seen[axis + (rotation ? 3 : 0)];
      if (was_seen) return fail("channel " + quote_token(c) + " listed twice");
      was_seen = true;
      if (rotation) {
        channels->rotation_slot[channels->rotation_order.size()] = slot;
        channels->rotation_order.push_back(c[0]);
      } else {
        channels->position_axis[axis] = slot;
      }
    }
    return true;
  }

  bool parse_hierarchy() {
    if (!expect("HIERARCHY")) return false;
    const std::string_view root = lexer_.token();
    if (root != "ROOT") {
      if (root.empty()) return fail("unexpected end of file, expected 'ROOT'");
      return fail("expected 'ROOT', got " + quote_token(root));
    }
    // An explicit stack of open blocks (joint index, or -1 for an End Site) so that deep
    // nesting in a hostile file cannot overflow the call stack.
    struct Open {
      int joint;  // joint index, or the parent joint for an End Site
      bool end_site;
      bool has_offset;
      int line;
    };
    std::vector<Open> open;
    auto begin_joint = [&](const char* keyword, int parent) {
      std::string joint_name;
      bool brace = false;
      if (!read_joint_name(keyword, &joint_name, &brace)) return false;
      const int line = lexer_.line();
      if (!brace && !expect("{")) return false;
      if (clip_.skeleton.num_joints() >= kMaxJoints) {
        return fail("more than " + std::to_string(kMaxJoints) +
                    " joints, the most this reader accepts");
      }
      const int index = clip_.skeleton.add_joint(std::move(joint_name), parent, glm::vec3(0));
      offsets_.emplace_back(0.0);
      channels_.emplace_back();
      end_site_names_.emplace_back();
      end_sites_given_.push_back(false);
      end_site_offsets_.emplace_back(0.0);
      open.push_back({index, false, false, line});
      return true;
    };
    if (!begin_joint("ROOT", kNoParent)) return false;
    while (!open.empty()) {
      const std::string_view t = lexer_.token();
      Open& top = open.back();
      if (t == "}") {
        if (!top.has_offset) {
          return fail(std::string(top.end_site ? "End Site" : "joint") + " " +
                      quote_token(clip_.skeleton.names[top.joint]) + " has no OFFSET");
        }
        open.pop_back();
      } else if (t == "OFFSET") {
        if (top.has_offset) return fail("second OFFSET in one block");
        glm::dvec3 offset;
        if (!read_offset(&offset)) return false;
        top.has_offset = true;
        if (top.end_site) {
          if (!end_sites_given_[top.joint]) {
            end_sites_given_[top.joint] = true;
            end_site_offsets_[top.joint] = offset;
          }
        } else {
          offsets_[top.joint] = offset;
        }
      } else if (t == "CHANNELS") {
        if (top.end_site) return fail("an End Site has no CHANNELS");
        if (!channels_[top.joint].rotation_order.empty() || channels_[top.joint].count > 0) {
          return fail("second CHANNELS in joint " + quote_token(clip_.skeleton.names[top.joint]));
        }
        if (!read_channels(&channels_[top.joint])) return false;
      } else if (t == "JOINT") {
        if (top.end_site) return fail("a JOINT inside an End Site");
        if (!begin_joint("JOINT", top.joint)) return false;
      } else if (t == "End") {
        if (top.end_site) return fail("an End Site inside an End Site");
        std::string_view rest = lexer_.rest_of_line();
        bool brace = false;
        if (!rest.empty() && rest.back() == '{') {
          brace = true;
          rest.remove_suffix(1);
          while (!rest.empty() && is_blank(rest.back())) rest.remove_suffix(1);
        }
        if (rest.size() < 4 || (rest.substr(0, 4) != "Site" && rest.substr(0, 4) != "site") ||
            (rest.size() > 4 && !is_blank(rest[4]))) {
          return fail("expected 'End Site', got " + quote_token("End " + std::string(rest)));
        }
        rest.remove_prefix(4);
        while (!rest.empty() && is_blank(rest.front())) rest.remove_prefix(1);
        const int parent = top.joint;
        if (end_site_names_[parent].empty()) end_site_names_[parent] = std::string(rest);
        const int line = lexer_.line();
        if (!brace && !expect("{")) return false;
        open.push_back({parent, true, false, line});
      } else if (t == "ROOT") {
        return fail("a second ROOT inside joint " + quote_token(clip_.skeleton.names[top.joint]) +
                    " (missing '}'?)");
      } else if (t == "MOTION") {
        return fail("'MOTION' before joint " + quote_token(clip_.skeleton.names[top.joint]) +
                    " (opened on line " + std::to_string(top.line) + ") is closed: missing '}'");
      } else if (t.empty()) {
        return fail("unexpected end of file: joint " +
                    quote_token(clip_.skeleton.names[top.joint]) + " (opened on line " +
                    std::to_string(top.line) + ") is not closed");
      } else {
        return fail("unknown keyword " + quote_token(t) + " in the HIERARCHY section");
      }
    }
    const std::string_view motion = lexer_.token();
    if (motion == "ROOT") {
      return fail("a second ROOT: only one skeleton per file is supported");
    }
    if (motion != "MOTION") {
      if (motion.empty()) return fail("unexpected end of file, expected 'MOTION'");
      if (motion == "}") return fail("unexpected '}': more '}' than '{'");
      return fail("expected 'MOTION' after the hierarchy, got " + quote_token(motion));
    }
    for (const JointChannels& c : channels_) num_channels_ += c.count;
    return true;
  }

  bool parse_motion() {
    // "Frames:" or "Frames :"
    std::string_view t = lexer_.token();
    if (t == "Frames") {
      if (!expect(":")) return false;
    } else if (t != "Frames:") {
      if (t.empty()) return fail("unexpected end of file, expected 'Frames:'");
      return fail("expected 'Frames:', got " + quote_token(t));
    }
    const int frames_line = lexer_.line();
    t = lexer_.token();
    uint64_t frames = 0;
    {
      const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), frames);
      if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) {
        return fail("frame count " + quote_token(t) + " is not a whole number");
      }
    }
    t = lexer_.token();
    if (t != "Frame") return fail("expected 'Frame Time:', got " + quote_token(t));
    t = lexer_.token();
    if (t == "Time") {
      if (!expect(":")) return false;
    } else if (t != "Time:") {
      return fail("expected 'Frame Time:', got " + quote_token("Frame " + std::string(t)));
    }
    t = lexer_.token();
    double frame_time = 0.0;
    if (!parse_number(t, &frame_time) || frame_time < 1.0 / kMaxFps || frame_time > 1.0 / kMinFps) {
      return fail("Frame Time " + quote_token(t) +
                  " must be a number of seconds from 0.001 to 1 (1 to 1000 fps)");
    }
    fps_ = BvhReader::snap_frame_rate(frame_time, t);

    // Every value takes at least two characters (a digit and a separator), so the text left
    // bounds how many frames there can be; a stated count beyond it is caught without
    // allocating for it.
    const uint64_t per_frame = static_cast<uint64_t>(num_channels_);
    if (per_frame == 0) {
      if (frames > 1'000'000) {
        return fail_at(frames_line, "Frames: " + std::to_string(frames) +
                                        " is too many for a skeleton with no channels");
      }
    } else if (frames > lexer_.remaining() / (2 * per_frame) + 1) {
      return fail_at(frames_line, "Frames: " + std::to_string(frames) +
                                      " is more than the rest of the file can hold (" +
                                      std::to_string(lexer_.remaining() / (2 * per_frame)) +
                                      " frames at most)");
    }
    if (static_cast<double>(frames) / fps_ > kMaxDurationSeconds) {
      return fail_at(frames_line, "Frames: " + std::to_string(frames) + " at " +
                                      std::to_string(fps_) + " fps last longer than the " +
                                      std::to_string(static_cast<int>(kMaxDurationSeconds)) +
                                      " s this reader accepts");
    }
    if (frames * std::max<uint64_t>(1, clip_.skeleton.num_joints()) > kMaxFrameJoints) {
      return fail_at(frames_line, "Frames: " + std::to_string(frames) + " with " +
                                      std::to_string(clip_.skeleton.num_joints()) +
                                      " joints is too large a clip");
    }
    num_frames_ = static_cast<int>(frames);
    values_.reserve(frames * per_frame);
    if (per_frame == 0) return check_no_more_data(frames_line);
    // One frame per line is the rule and gives the most precise messages. Some writers wrap
    // long frames over several lines: when the lines do not hold one frame each but the data
    // is exactly frames x channels numbers, it is read as one stream instead.
    const Lexer data_start = lexer_;
    if (read_frames_by_line(frames, per_frame, frames_line)) return true;
    const std::string line_error = error_;
    lexer_ = data_start;
    values_.clear();
    if (read_frames_as_stream(frames, per_frame)) return true;
    error_ = line_error;
    return false;
  }

  bool read_frames_by_line(uint64_t frames, uint64_t per_frame, int frames_line) {
    for (uint64_t f = 0; f < frames; ++f) {
      const std::optional<std::string_view> line = lexer_.next_nonblank_line();
      if (!line) {
        return fail_at(frames_line, "Frames: says " + std::to_string(frames) +
                                        " but the data ends after " + std::to_string(f) +
                                        " frames (truncated?)");
      }
      size_t count = 0;
      size_t p = 0;
      const std::string_view s = *line;
      while (p < s.size()) {
        while (p < s.size() && is_blank(s[p])) ++p;
        if (p >= s.size()) break;
        const size_t start = p;
        while (p < s.size() && !is_blank(s[p])) ++p;
        const std::string_view token = s.substr(start, p - start);
        double value = 0.0;
        if (!parse_number(token, &value)) {
          return fail(quote_token(token) + " in frame " + std::to_string(f) +
                      " is not a finite number within +-1e8");
        }
        if (++count > per_frame) break;
        values_.push_back(static_cast<float>(value));
      }
      if (count != per_frame) {
        return fail(
            "frame " + std::to_string(f) + " has " +
            (count > per_frame ? "more than " + std::to_string(per_frame) : std::to_string(count)) +
            " values, expected " + std::to_string(per_frame) +
            (count < per_frame ? " (truncated?)" : ""));
      }
    }
    return check_no_more_data(frames_line);
  }

  // frames x per_frame numbers in any layout of lines, and nothing after them.
  bool read_frames_as_stream(uint64_t frames, uint64_t per_frame) {
    const uint64_t total = frames * per_frame;
    for (uint64_t i = 0; i < total; ++i) {
      const std::string_view token = lexer_.token();
      double value = 0.0;
      if (token.empty() || !parse_number(token, &value)) return false;
      values_.push_back(static_cast<float>(value));
    }
    return lexer_.at_end();
  }

  // After the stated frames: nothing, or more whole frames, one per line, which are read too
  // (Blender and assimp read such files) with a warning that says which count was used.
  bool check_no_more_data(int frames_line) {
    const uint64_t per_frame = static_cast<uint64_t>(num_channels_);
    const size_t stated = values_.size();
    uint64_t extra = 0;
    int first_extra_line = 0;
    while (const std::optional<std::string_view> line = lexer_.next_nonblank_line()) {
      if (first_extra_line == 0) first_extra_line = lexer_.line();
      if (per_frame == 0 || !read_values(*line, per_frame)) {
        values_.resize(stated);
        return fail_at(frames_line, "Frames: says " + std::to_string(num_frames_) +
                                        " but the data goes on (line " +
                                        std::to_string(first_extra_line) + ")");
      }
      ++extra;
      const uint64_t total = static_cast<uint64_t>(num_frames_) + extra;
      if (total * std::max<uint64_t>(1, clip_.skeleton.num_joints()) >
          static_cast<uint64_t>(kMaxFrameJoints)) {
        return fail_at(frames_line, "the data holds more than " + std::to_string(total) +
                                        " frames, too large a clip");
      }
    }
    if (extra > 0) {
      const int used = num_frames_ + static_cast<int>(extra);
      warnings_.push_back(name_ + ":" + std::to_string(frames_line) + ": Frames: says " +
                          std::to_string(num_frames_) + " but the data holds " +
                          std::to_string(used) + " frames; read all " + std::to_string(used));
      num_frames_ = used;
    }
    return true;
  }

  // Exactly `count` finite numbers on one line, appended to values_; false (nothing kept)
  // otherwise.
  bool read_values(std::string_view s, uint64_t count) {
    const size_t start_size = values_.size();
    uint64_t read = 0;
    size_t p = 0;
    while (p < s.size()) {
      while (p < s.size() && is_blank(s[p])) ++p;
      if (p >= s.size()) break;
      const size_t start = p;
      while (p < s.size() && !is_blank(s[p])) ++p;
      double value = 0.0;
      if (++read > count || !parse_number(s.substr(start, p - start), &value)) break;
      values_.push_back(static_cast<float>(value));
    }
    if (read == count && values_.size() == start_size + count) return true;
    values_.resize(start_size);
    return false;
  }

  // The larger of the Y and Z extents (Y-up and Z-up files) of joints and end sites for world
  // positions `p` (file units), from the first joint with two or more children down: a chain
  // of helpers above the body, such as bandai2's joint_Root at the origin while the body walks
  // away from it, says nothing of its size.
  float vertical_extent(const std::vector<glm::vec3>& p, const std::vector<glm::quat>& r) const {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    const Skeleton& s = clip_.skeleton;
    // Joints come depth first: a helper chain is joints 0..body-1, one child each.
    std::vector<int> children(static_cast<size_t>(s.num_joints()), 0);
    for (int j = 1; j < s.num_joints(); ++j) ++children[static_cast<size_t>(s.parents[j])];
    int body = 0;
    while (body + 1 < s.num_joints() && children[static_cast<size_t>(body)] == 1 &&
           s.parents[body + 1] == body) {
      ++body;
    }
    if (children[static_cast<size_t>(body)] < 2) body = 0;  // no branch: a chain is all body
    for (int j = body; j < s.num_joints(); ++j) {
      lo = glm::min(lo, p[j]);
      hi = glm::max(hi, p[j]);
      if (s.end_sites[j]) {
        const glm::vec3 end = p[j] + r[j] * *s.end_sites[j];
        lo = glm::min(lo, end);
        hi = glm::max(hi, end);
      }
    }
    return std::max(hi.y - lo.y, hi.z - lo.z);
  }

  bool build_clip() {
    Skeleton& s = clip_.skeleton;
    const int n = s.num_joints();
    const size_t frames = static_cast<size_t>(num_frames_);
    for (int j = 0; j < n; ++j) {
      s.rest_offsets[j] = glm::vec3(offsets_[j]);
      if (end_sites_given_[j]) s.end_sites[j] = glm::vec3(end_site_offsets_[j]);
    }
    bool animated_translations = false;
    for (int j = 1; j < n; ++j) animated_translations |= channels_[j].has_position();
    clip_.fps = fps_;
    clip_.resize(num_frames_);
    if (animated_translations) clip_.local_translations.assign(frames * n, glm::vec3(0));

    size_t v = 0;
    for (size_t f = 0; f < frames; ++f) {
      glm::quat* rotations = clip_.local_rotations.data() + f * n;
      for (int j = 0; j < n; ++j) {
        const JointChannels& c = channels_[j];
        const float* values = values_.data() + v;
        v += static_cast<size_t>(c.count);
        glm::vec3 t = s.rest_offsets[j];
        for (int a = 0; a < 3; ++a) {
          if (c.position_axis[a] >= 0) t[a] = values[c.position_axis[a]];
        }
        if (j == 0) clip_.root_translations[f] = t;
        if (animated_translations) clip_.local_translations[f * n + j] = t;
        if (!c.rotation_order.empty()) {
          double angles[3];
          for (size_t i = 0; i < c.rotation_order.size(); ++i) {
            angles[i] = values[c.rotation_slot[i]];
          }
          rotations[j] = glm::quat(glm::normalize(euler_to_quat(c.rotation_order, angles)));
        }
      }
    }

    float metres = options_.metres_per_unit;
    if (metres == 0.0f) {
      std::vector<glm::vec3> p(n);
      std::vector<glm::quat> r(n);
      rest_pose_kinematics(s, p, r);
      float height = vertical_extent(p, r);
      if (frames > 0) {
        forward_kinematics(clip_, 0, p, r);
        height = std::max(height, vertical_extent(p, r));
      }
      metres = BvhReader::guess_metres_per_unit(height);
    } else if (!(metres > 0.0f) || !std::isfinite(metres)) {
      error_ = name_ + ": metres per unit must be positive, got " + std::to_string(metres);
      return false;
    }
    if (metres != 1.0f) {
      for (glm::vec3& o : s.rest_offsets) o *= metres;
      for (auto& e : s.end_sites) {
        if (e) *e *= metres;
      }
      for (glm::vec3& t : clip_.root_translations) t *= metres;
      for (glm::vec3& t : clip_.local_translations) t *= metres;
    }

    clip_.name = std::filesystem::path(name_).stem().string();
    ClipSource& source = clip_.source;
    source.format = SourceFormat::kBvh;
    source.path = name_;
    source.metres_per_unit = metres;
    source.bvh_rotation_orders.reserve(n);
    source.bvh_channel_counts.reserve(n);
    for (const JointChannels& c : channels_) {
      source.bvh_rotation_orders.push_back(c.rotation_order);
      source.bvh_channel_counts.push_back(c.count);
    }
    source.bvh_end_site_names = std::move(end_site_names_);
    if (options_.warnings) {
      options_.warnings->insert(options_.warnings->end(), warnings_.begin(), warnings_.end());
    }
    return true;
  }

  Lexer lexer_;
  const std::string& name_;
  const ReadOptions& options_;
  std::string error_;
  Clip clip_;
  std::vector<glm::dvec3> offsets_;
  std::vector<JointChannels> channels_;
  std::vector<std::string> end_site_names_;
  std::vector<bool> end_sites_given_;
  std::vector<glm::dvec3> end_site_offsets_;
  int num_channels_ = 0;
  int num_frames_ = 0;
  double fps_ = 30.0;
  std::vector<std::string> warnings_;
  std::vector<float> values_;
};

}  // namespace

Result<Clip> BvhReader::read_string(std::string_view text, const std::string& name,
                                    const ReadOptions& options) {
  return Parser(text, name, options).parse();
}

Result<Clip> BvhReader::read_file(const std::string& path, const ReadOptions& options) {
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return Error{bytes.error()};
  return read_string(*bytes, path, options);
}

float BvhReader::guess_metres_per_unit(float size) {
  if (!(size > 0.0f) || !std::isfinite(size)) return 1.0f;
  constexpr float kCmuUnit = 0.0254f / 0.45f;
  constexpr float kCandidates[] = {1.0f, kCmuUnit, 0.0254f, 0.01f, 0.001f};
  constexpr float kHumanHeightM = 1.7f;
  float best = 1.0f;
  float best_distance = std::numeric_limits<float>::max();
  for (float metres : kCandidates) {
    const float distance = std::abs(std::log(size * metres / kHumanHeightM));
    if (distance < best_distance) {
      best_distance = distance;
      best = metres;
    }
  }
  return best;
}

double BvhReader::snap_frame_rate(double frame_time, std::string_view text) {
  const double rate = 1.0 / frame_time;
  // The rounding the written digits allow: half a unit of the last decimal, relative.
  double tolerance = 5e-4;
  const size_t dot = text.find('.');
  if (dot != std::string_view::npos && text.find_first_of("eE") == std::string_view::npos) {
    const size_t decimals = text.size() - dot - 1;
    tolerance =
        std::max(tolerance, 0.5 * std::pow(10.0, -static_cast<double>(decimals)) / frame_time);
  }
  constexpr double kIntegerRates[] = {10,  12,  15,  20,  24,  25,  30,  48,  50,  60,
                                      72,  75,  90,  96,  100, 120, 144, 150, 180, 200,
                                      240, 250, 300, 360, 480, 500, 960, 1000};
  constexpr double kNtscRates[] = {24000.0 / 1001, 30000.0 / 1001, 60000.0 / 1001, 120000.0 / 1001};
  auto nearest = [&](const auto& rates) -> std::optional<double> {
    std::optional<double> best;
    double best_error = tolerance;
    for (double r : rates) {
      const double error = std::abs(rate - r) / r;
      if (error <= best_error) {
        best_error = error;
        best = r;
      }
    }
    return best;
  };
  if (std::optional<double> r = nearest(kIntegerRates)) return *r;
  if (std::optional<double> r = nearest(kNtscRates)) return *r;
  return rate;
}

}  // namespace styleerd
