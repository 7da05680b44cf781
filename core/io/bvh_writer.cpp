#include "core/io/bvh_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <ostream>

#include "core/io/atomic_file.h"
#include "core/io/bvh_lexer.h"
#include "core/io/bvh_reader.h"
#include "core/io/euler_angles.h"
#include "core/motion/job_progress.h"
#include "core/motion/printable_text.h"

namespace styleerd {

namespace {

using bvh_detail::kMaxBvhNumber;

constexpr const char* kDefaultOrder = "ZXY";
// Six decimals: 1e-6 of the unit for lengths, 1e-6 degree for angles, far inside the 1e-3 of
// the unit that a round trip must keep.
constexpr int kDecimals = 6;

void append_number(std::string* out, double value) {
  char buffer[64];
  const auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, kDecimals);
  if (ec != std::errc()) {
    // Only for magnitudes past 1e50, which validate() has ruled out for real clips.
    out->append("0.0");
    return;
  }
  char* begin = buffer;
  // "-0.000000" reads back as zero anyway; write it without the sign.
  if (*begin == '-' && std::all_of(begin + 1, end, [](char c) { return c == '0' || c == '.'; })) {
    ++begin;
  }
  out->append(begin, end);
}

struct JointLayout {
  bool positions = false;
  std::string rotation_order;  // "" (no rotation channels) or a full order
  int channel_count() const {
    return (positions ? 3 : 0) + static_cast<int>(rotation_order.size());
  }
};

// The name as BvhReader reads it back (the rest of the ROOT, JOINT or End Site line without
// the blanks around it): line ends become '_', every other byte is kept. A name that ends in
// '{' is kept too: open_block puts the block's own '{' on the same line after it.
std::string safe_name(const std::string& name, int joint) {
  size_t begin = 0, end = name.size();
  while (begin < end && bvh_detail::is_blank(name[begin])) ++begin;
  while (end > begin && bvh_detail::is_blank(name[end - 1])) --end;
  if (begin == end) return "joint" + std::to_string(joint);
  std::string result = name.substr(begin, end - begin);
  for (char& c : result) {
    if (c == '\n' || c == '\r') c = '_';
  }
  return result;
}

class Writer {
 public:
  explicit Writer(const Clip& clip, ProgressPart progress = {})
      : clip_(clip), n_(clip.num_joints()), progress_(progress) {}

  // Checks the clip and chooses the file's layout; the problem, or "" when it can be written.
  std::string check() {
    const std::string label = "clip '" + printable_text(clip_.name) + "'";
    if (std::string problem = clip_.validate(); !problem.empty()) return label + ": " + problem;
    metres_per_unit_ = clip_.source.metres_per_unit;
    if (!(metres_per_unit_ > 0.0f) || !std::isfinite(metres_per_unit_)) metres_per_unit_ = 1.0f;
    // What BvhReader reads back (bvh_lexer.h): a value beyond it is refused before writing.
    const auto writable = [](const glm::vec3& v) {
      return std::abs(v.x) <= kMaxBvhNumber && std::abs(v.y) <= kMaxBvhNumber &&
             std::abs(v.z) <= kMaxBvhNumber;
    };
    const Skeleton& s = clip_.skeleton;
    for (int j = 0; j < n_; ++j) {
      if (!writable(s.rest_offsets[j] / metres_per_unit_) ||
          (s.end_sites[j] && !writable(*s.end_sites[j] / metres_per_unit_))) {
        return label + ": the offset of joint '" + printable_text(s.names[j]) +
               "' is not finite or beyond +-1e8 file units, which BVH cannot hold";
      }
    }
    scaled_ = false;
    for (const glm::vec3& v : s.rest_scales) scaled_ |= glm::any(glm::notEqual(v, glm::vec3(1)));
    for (const glm::vec3& v : clip_.local_scales) {
      scaled_ |= glm::any(glm::notEqual(v, glm::vec3(1)));
    }
    // One pass over the frames: every translation writable, and which joints move and turn.
    std::vector<char> moves(n_, 0), turns(n_, 0);
    for (int f = 0; f < clip_.num_frames(); ++f) {
      frame_translations(f);
      for (int j = 0; j < n_; ++j) {
        if (!writable(translations_[j])) {
          return label + ": a joint translation is not finite or beyond +-1e8 file units," +
                 " which BVH cannot hold";
        }
        // A translation that departs from the rest offset by more than this (file units)
        // needs position channels.
        constexpr float kStill = 1e-5f;
        const glm::vec3 rest = s.rest_offsets[j] / metres_per_unit_;
        moves[j] |=
            glm::any(glm::greaterThan(glm::abs(translations_[j] - rest), glm::vec3(kStill)));
        const glm::quat q = clip_.rotations(f)[j];
        turns[j] |= glm::length(glm::vec3(q.x, q.y, q.z)) > 1e-6f;
      }
    }
    choose_layout(moves, turns);
    order_joints();
    return "";
  }

  // The text, after check(): into `sink` in pieces when there is one (the returned string is
  // then empty), else whole into the returned string.
  std::string write(std::ostream* sink) {
    sink_ = sink;
    out_.clear();
    out_.reserve(sink ? kPieceBytes + 4096
                      : static_cast<size_t>(clip_.num_frames()) * n_ * 6 * 12 + 4096);
    write_hierarchy();
    write_motion();
    flush();
    return std::move(out_);
  }

  // The job was cancelled while the frames were written (the text is incomplete).
  bool cancelled() const { return cancelled_; }

 private:
  // Frame f's effective translations in file units into translations_ (one per joint), with
  // any scale baked in: FK stretches a child's offset by its ancestors' accumulated scale,
  // which BVH cannot store, so the stretched offset is written as a position channel instead.
  // A frame at a time, so that a long clip's translations are never all held.
  void frame_translations(int f) {
    const Skeleton& s = clip_.skeleton;
    translations_.resize(n_);
    accumulated_.resize(n_);
    for (int j = 0; j < n_; ++j) {
      glm::vec3 t = clip_.translation(f, j);
      const int parent = s.parents[j];
      if (scaled_) {
        const glm::vec3 scale = clip_.scale(f, j);
        accumulated_[j] = parent == kNoParent ? scale : accumulated_[parent] * scale;
        if (parent != kNoParent) t *= accumulated_[parent];
      }
      translations_[j] = t / metres_per_unit_;
    }
  }

  void choose_layout(const std::vector<char>& moves, const std::vector<char>& turns) {
    const ClipSource& source = clip_.source;
    const bool from_bvh = source.format == SourceFormat::kBvh &&
                          static_cast<int>(source.bvh_rotation_orders.size()) == n_ &&
                          static_cast<int>(source.bvh_channel_counts.size()) == n_;
    layout_.resize(n_);
    for (int j = 0; j < n_; ++j) {
      JointLayout& layout = layout_[j];
      if (from_bvh) {
        const std::string& order = source.bvh_rotation_orders[j];
        const int position_channels = source.bvh_channel_counts[j] - static_cast<int>(order.size());
        layout.positions = position_channels > 0 || moves[j];
        if (is_full_euler_order(order)) {
          layout.rotation_order = order;
        } else if (!order.empty() || turns[j]) {
          layout.rotation_order = kDefaultOrder;
        }
      } else {
        layout.positions = j == 0 || moves[j];
        layout.rotation_order = kDefaultOrder;
      }
    }
  }

  // BVH lists joints depth first; our skeleton need only be parents-before-children.
  void order_joints() {
    file_order_.clear();
    std::vector<std::vector<int>> children(n_);
    for (int j = 1; j < n_; ++j) children[clip_.skeleton.parents[j]].push_back(j);
    std::vector<int> stack = {0};
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      file_order_.push_back(j);
      for (auto it = children[j].rbegin(); it != children[j].rend(); ++it) stack.push_back(*it);
    }
    children_ = std::move(children);
  }

  void indent(int depth) { out_.append(static_cast<size_t>(depth), '\t'); }

  // "ROOT name", "JOINT name" or "End Site name" and the block's '{' on the next line, or on
  // the same line when the text ends in '{': BvhReader takes a final '{' on that line for the
  // brace, so the name's own '{' must not be the last byte of the line.
  void open_block(int depth, const std::string& header) {
    indent(depth);
    out_ += header;
    if (header.back() == '{') {
      out_ += " {\n";
      return;
    }
    out_ += '\n';
    indent(depth);
    out_ += "{\n";
  }

  void write_offset(int depth, const glm::vec3& offset) {
    indent(depth);
    out_ += "OFFSET";
    for (int a = 0; a < 3; ++a) {
      out_ += ' ';
      append_number(&out_, offset[a]);
    }
    out_ += '\n';
  }

  void write_hierarchy() {
    const Skeleton& s = clip_.skeleton;
    out_ += "HIERARCHY\n";
    // Iterative depth-first walk that closes blocks as it climbs back up.
    struct Item {
      int joint;
      int depth;
      bool close;
    };
    std::vector<Item> stack = {{0, 0, false}};
    while (!stack.empty()) {
      const Item item = stack.back();
      stack.pop_back();
      const int j = item.joint;
      const int depth = item.depth;
      if (item.close) {
        if (s.end_sites[j] || children_[j].empty()) {
          std::string header = "End Site";
          const auto& names = clip_.source.bvh_end_site_names;
          if (clip_.source.format == SourceFormat::kBvh && static_cast<int>(names.size()) == n_ &&
              !names[j].empty()) {
            header += ' ';
            header += safe_name(names[j], j);
          }
          open_block(depth + 1, header);
          write_offset(depth + 2, s.end_sites[j].value_or(glm::vec3(0)) / metres_per_unit_);
          indent(depth + 1);
          out_ += "}\n";
        }
        indent(depth);
        out_ += "}\n";
        continue;
      }
      open_block(depth, (j == 0 ? "ROOT " : "JOINT ") + safe_name(s.names[j], j));
      write_offset(depth + 1, s.rest_offsets[j] / metres_per_unit_);
      const JointLayout& layout = layout_[j];
      indent(depth + 1);
      out_ += "CHANNELS ";
      out_ += std::to_string(layout.channel_count());
      if (layout.positions) out_ += " Xposition Yposition Zposition";
      for (char axis : layout.rotation_order) {
        out_ += ' ';
        out_ += axis;
        out_ += "rotation";
      }
      out_ += '\n';
      stack.push_back({j, depth, true});
      for (auto it = children_[j].rbegin(); it != children_[j].rend(); ++it) {
        stack.push_back({*it, depth + 1, false});
      }
    }
  }

  void write_frame_time() {
    // Seven decimals is what most tools write and what the reader snaps back to the rate;
    // a rate that would not survive that is written with twelve.
    const double frame_time = 1.0 / clip_.fps;
    for (int decimals : {7, 12}) {
      char buffer[64];
      const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), frame_time,
                                           std::chars_format::fixed, decimals);
      const std::string_view text(buffer, static_cast<size_t>(end - buffer));
      double parsed = 0.0;
      std::from_chars(text.data(), text.data() + text.size(), parsed);
      if (decimals == 12 || (parsed > 0 && std::abs(BvhReader::snap_frame_rate(parsed, text) -
                                                    clip_.fps) <= 1e-9 * clip_.fps)) {
        out_ += "Frame Time: ";
        out_ += text;
        out_ += '\n';
        return;
      }
    }
  }

  void write_motion() {
    out_ += "MOTION\nFrames: ";
    out_ += std::to_string(clip_.num_frames());
    out_ += '\n';
    write_frame_time();
    std::vector<glm::dvec3> previous(n_);
    ProgressSteps steps(progress_, clip_.num_frames());
    for (int f = 0; f < clip_.num_frames(); ++f) {
      if (!steps.step(f - 1)) {
        cancelled_ = true;
        return;
      }
      frame_translations(f);
      bool first_value = true;
      for (int j : file_order_) {
        const JointLayout& layout = layout_[j];
        if (layout.positions) {
          const glm::vec3& t = translations_[j];
          for (int a = 0; a < 3; ++a) {
            if (!first_value) out_ += ' ';
            first_value = false;
            append_number(&out_, t[a]);
          }
        }
        if (layout.rotation_order.empty()) continue;
        const glm::dquat q(clip_.rotations(f)[j]);
        const glm::dvec3 angles =
            quat_to_euler(q, layout.rotation_order, f == 0 ? nullptr : &previous[j]);
        previous[j] = angles;
        for (int a = 0; a < 3; ++a) {
          if (!first_value) out_ += ' ';
          first_value = false;
          append_number(&out_, angles[a]);
        }
      }
      out_ += '\n';
      if (out_.size() >= kPieceBytes) flush();
    }
    cancelled_ = !steps.finish();
  }

  // Hands the text so far to the sink, if there is one.
  void flush() {
    if (sink_ == nullptr || out_.empty()) return;
    sink_->write(out_.data(), static_cast<std::streamsize>(out_.size()));
    out_.clear();
  }

  // A piece of text handed to the sink at a time.
  static constexpr size_t kPieceBytes = 1 << 16;

  const Clip& clip_;
  const int n_;
  float metres_per_unit_ = 1.0f;
  bool scaled_ = false;
  std::vector<glm::vec3> translations_, accumulated_;  // one frame's, per joint
  std::vector<JointLayout> layout_;
  std::vector<int> file_order_;
  std::vector<std::vector<int>> children_;
  std::string out_;
  std::ostream* sink_ = nullptr;
  ProgressPart progress_;
  bool cancelled_ = false;
};

}  // namespace

Result<std::string> BvhWriter::write_string(const Clip& clip) {
  Writer writer(clip);
  if (std::string problem = writer.check(); !problem.empty()) return Error{problem};
  return writer.write(nullptr);
}

Status BvhWriter::write_file(const Clip& clip, const std::string& path, JobProgress* progress) {
  Writer writer(clip, {progress, clip.num_frames()});
  if (std::string problem = writer.check(); !problem.empty()) {
    // The problem is the clip's, so the message names the file it came from.
    if (!clip.source.path.empty()) {
      return Error{clip.source.path + ": " + problem + " (" + path + " not written)"};
    }
    return Error{path + ": " + problem};
  }
  // Streamed into the temporary file a piece at a time: the whole text is never held.
  // A cancel drops the temporary file: nothing is written and an existing file stays.
  return write_file_atomically(path, [&writer](std::ostream& out) {
    writer.write(&out);
    return writer.cancelled() ? Status(cancelled_error()) : Status::Ok();
  });
}

}  // namespace styleerd
