// The motion judges' file: text, one record per line, tokens separated by spaces.
//
//   styleerd-motion-judges 1
//   joints N NAME...                 the model skeleton the features index
//   window_frames W                  the detector's and the evaluation's window
//   stride_frames S
//   features D                       must be motion_feature_dim() of this build
//   feature_mean D numbers, feature_std D numbers (all > 0)
//   min_confidence C                 [0, 1]
//   ood_threshold T                  > 0
//   classifier style K  /  classes K NAMES  /  temperature T  /  bias K numbers  /
//   weights CLASS D numbers (K lines, in class order)        -- then the same for content
//   ood_group CONTENT D means  /  ood_std CONTENT D stds  /
//   turn_degrees CONTENT MIN MAX                              -- one triple per content
//   summary TEXT                     optional, to the end of the line
//   end
//
// A file is untrusted input: every count is bounded, every number finite, every name
// printable and unique, nothing may follow `end`. Errors read "file:line: problem".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/io/file_safety.h"
#include "core/judge/motion_judges.h"
#include "core/motion/printable_text.h"

namespace styleerd {

namespace {

constexpr const char* kMagic = "styleerd-motion-judges";
constexpr int kVersion = 1;
constexpr int kMaxNames = 1000;
constexpr int kMaxWindowFrames = 3600;
constexpr uint64_t kMaxFileBytes = 16u << 20;
// Every number's magnitude (a trained weight or statistic is far smaller; this keeps every
// logit finite in float), and the least standard deviation (the training floor is 1e-3).
constexpr double kMaxMagnitude = 1e6;
constexpr double kMinPositive = 1e-6;

struct Line {
  int number = 0;
  std::vector<std::string> tokens;
  std::string rest;  // the text after the first token
};

class Cursor {
 public:
  Cursor(const std::string& text, std::string name) : name_(std::move(name)) {
    std::istringstream in(text);
    std::string raw;
    int number = 0;
    while (std::getline(in, raw)) {
      ++number;
      if (!raw.empty() && raw.back() == '\r') raw.pop_back();
      Line line;
      line.number = number;
      std::istringstream words(raw);
      for (std::string w; words >> w;) line.tokens.push_back(w);
      if (line.tokens.empty()) continue;
      const size_t at = raw.find(line.tokens.front()) + line.tokens.front().size();
      line.rest = raw.substr(std::min(raw.size(), raw.find_first_not_of(" \t", at)));
      lines_.push_back(std::move(line));
    }
    last_line_ = std::max(1, number);
  }

  Error error(const std::string& problem) const {
    const int line = at_ < lines_.size() ? lines_[at_].number : last_line_;
    return Error{name_ + ":" + std::to_string(line) + ": " + problem};
  }
  bool done() const { return at_ >= lines_.size(); }
  const Line& peek() const { return lines_[at_]; }
  void advance() { ++at_; }

  // The next line, which must start with `key` and have exactly `count` tokens after it
  // (count < 0: any number).
  Result<const Line*> expect(const std::string& key, int count = -1) {
    if (done())
      return Error{name_ + ":" + std::to_string(last_line_) + ": expected '" + key +
                   "', the file ends"};
    const Line& line = lines_[at_];
    if (line.tokens.front() != key) {
      return error("expected '" + key + "', got '" + printable_text(line.tokens.front()) + "'");
    }
    const int got = static_cast<int>(line.tokens.size()) - 1;
    if (count >= 0 && got != count) {
      return error("'" + key + "' needs " + std::to_string(count) + " values, has " +
                   std::to_string(got));
    }
    ++at_;
    last_ = &line;
    return &line;
  }
  // Errors about the line expect() just returned.
  Error bad(const std::string& problem) const {
    return Error{name_ + ":" + std::to_string(last_ ? last_->number : last_line_) + ": " + problem};
  }

 private:
  std::string name_;
  std::vector<Line> lines_;
  size_t at_ = 0;
  int last_line_ = 0;
  const Line* last_ = nullptr;
};

Result<double> number(const Cursor& c, const std::string& token, const std::string& what) {
  const char* begin = token.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0') {
    return c.bad(what + ": '" + printable_text(token) + "' is not a number");
  }
  if (!std::isfinite(v)) {
    return c.bad(what + ": " + printable_text(token) + " is not a finite number");
  }
  if (std::abs(v) > kMaxMagnitude) {
    return c.bad(what + ": " + printable_text(token) + " is out of range (at most 1e6 in size)");
  }
  return v;
}

Result<int> count(const Cursor& c, const std::string& token, const std::string& what, int lo,
                  int hi) {
  Result<double> v = number(c, token, what);
  if (!v) return Error{v.error()};
  if (*v != std::floor(*v) || *v < lo || *v > hi) {
    return c.bad(what + " must be a whole number in [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "], got " + printable_text(token));
  }
  return static_cast<int>(*v);
}

// `n` numbers from tokens [first, first + n) of a line; `positive`: each at least 1e-6.
Result<std::vector<float>> numbers(const Cursor& c, const Line& line, size_t first, int n,
                                   const std::string& what, bool positive = false) {
  if (line.tokens.size() != first + static_cast<size_t>(n)) {
    return c.bad(what + ": needs " + std::to_string(n) + " numbers, has " +
                 std::to_string(static_cast<int>(line.tokens.size()) - static_cast<int>(first)));
  }
  std::vector<float> out;
  out.reserve(static_cast<size_t>(n));
  for (size_t i = first; i < line.tokens.size(); ++i) {
    Result<double> v = number(c, line.tokens[i], what);
    if (!v) return Error{v.error()};
    if (positive && !(*v >= kMinPositive)) {
      return c.bad(what + ": value " + std::to_string(i - first + 1) + " must be at least 1e-6");
    }
    out.push_back(static_cast<float>(*v));
  }
  return out;
}

Result<std::vector<std::string>> names(const Cursor& c, const Line& line, const std::string& what) {
  std::vector<std::string> out(line.tokens.begin() + 2, line.tokens.end());
  std::set<std::string> seen;
  for (const std::string& n : out) {
    if (printable_text(n) != n) return c.bad(what + ": a name with control or invalid bytes");
    if (!seen.insert(n).second) return c.bad(what + ": '" + n + "' appears twice");
  }
  return out;
}

std::string join(const std::vector<float>& v) {
  std::string out;
  char text[32];
  for (float x : v) {
    std::snprintf(text, sizeof text, " %.9g", static_cast<double>(x));
    out += text;
  }
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += " " + s;
  return out;
}

}  // namespace

struct MotionJudgesFile {
  static Status read_classifier(Cursor& c, const std::string& kind, int dim,
                                MotionClassifier& out) {
    Result<const Line*> head = c.expect("classifier", 2);
    if (!head) return Error{head.error()};
    if ((*head)->tokens[1] != kind) {
      return c.bad("expected the " + kind + " classifier, got '" +
                   printable_text((*head)->tokens[1]) + "'");
    }
    Result<int> k = count(c, (*head)->tokens[2], kind + " classes", 2, kMaxNames);
    if (!k) return Error{k.error()};
    Result<const Line*> classes = c.expect("classes", *k + 1);
    if (!classes) return Error{classes.error()};
    Result<int> listed = count(c, (*classes)->tokens[1], "class count", *k, *k);
    if (!listed) return Error{listed.error()};
    Result<std::vector<std::string>> class_names = names(c, **classes, kind + " classes");
    if (!class_names) return Error{class_names.error()};
    out.classes = *class_names;
    Result<const Line*> t = c.expect("temperature", 1);
    if (!t) return Error{t.error()};
    Result<double> temperature = number(c, (*t)->tokens[1], "temperature");
    if (!temperature) return Error{temperature.error()};
    if (!(*temperature >= 0.01 && *temperature <= 1000.0)) {
      return c.bad("temperature must be in [0.01, 1000]");
    }
    Result<const Line*> b = c.expect("bias", *k);
    if (!b) return Error{b.error()};
    Result<std::vector<float>> bias = numbers(c, **b, 1, *k, kind + " bias");
    if (!bias) return Error{bias.error()};
    LogisticModel& m = out.model;
    m.num_classes = *k;
    m.dim = dim;
    m.temperature = static_cast<float>(*temperature);
    m.bias = *bias;
    m.weights.clear();
    for (int i = 0; i < *k; ++i) {
      Result<const Line*> w = c.expect("weights", dim + 1);
      if (!w) return Error{w.error()};
      if ((*w)->tokens[1] != out.classes[static_cast<size_t>(i)]) {
        return c.bad("weights for '" + printable_text((*w)->tokens[1]) + "', expected '" +
                     out.classes[static_cast<size_t>(i)] + "'");
      }
      Result<std::vector<float>> row = numbers(c, **w, 2, dim, kind + " weights");
      if (!row) return Error{row.error()};
      m.weights.insert(m.weights.end(), row->begin(), row->end());
    }
    return Status::Ok();
  }

  static Result<MotionJudges> parse(const std::string& text, const std::string& name) {
    Cursor c(text, name);
    MotionJudges j;
    Result<const Line*> magic = c.expect(kMagic, 1);
    if (!magic) {
      return Error{magic.error() + " (not a motion judges file)"};
    }
    if ((*magic)->tokens[1] != std::to_string(kVersion)) {
      return c.bad("version " + printable_text((*magic)->tokens[1]) + ", this build reads " +
                   std::to_string(kVersion));
    }
    Result<const Line*> joints = c.expect("joints");
    if (!joints) return Error{joints.error()};
    if ((*joints)->tokens.size() < 2) return c.bad("joints: no count");
    Result<int> num_joints = count(c, (*joints)->tokens[1], "joint count", 1, kMaxNames);
    if (!num_joints) return Error{num_joints.error()};
    if (static_cast<int>((*joints)->tokens.size()) != *num_joints + 2) {
      return c.bad("joints: " + std::to_string(*num_joints) + " names announced, " +
                   std::to_string((*joints)->tokens.size() - 2) + " given");
    }
    Result<std::vector<std::string>> joint_names = names(c, **joints, "joints");
    if (!joint_names) return Error{joint_names.error()};
    j.joint_names_ = *joint_names;
    if (Status s = j.finish(); !s) return c.bad(s.error());

    Result<const Line*> w = c.expect("window_frames", 1);
    if (!w) return Error{w.error()};
    Result<int> window =
        count(c, (*w)->tokens[1], "window_frames", kMinMotionWindowFrames, kMaxWindowFrames);
    if (!window) return Error{window.error()};
    j.window_frames_ = *window;
    Result<const Line*> s = c.expect("stride_frames", 1);
    if (!s) return Error{s.error()};
    Result<int> stride = count(c, (*s)->tokens[1], "stride_frames", 1, kMaxWindowFrames);
    if (!stride) return Error{stride.error()};
    j.stride_frames_ = *stride;
    Result<const Line*> f = c.expect("features", 1);
    if (!f) return Error{f.error()};
    const int dim = motion_feature_dim();
    Result<int> features = count(c, (*f)->tokens[1], "features", 1, 100000);
    if (!features) return Error{features.error()};
    if (*features != dim) {
      return c.bad("the file has " + std::to_string(*features) + " features per window; this " +
                   "build computes " + std::to_string(dim) + " (retrain the judges)");
    }
    Result<const Line*> mean_line = c.expect("feature_mean", dim);
    if (!mean_line) return Error{mean_line.error()};
    Result<std::vector<float>> mean = numbers(c, **mean_line, 1, dim, "feature_mean");
    if (!mean) return Error{mean.error()};
    Result<const Line*> std_line = c.expect("feature_std", dim);
    if (!std_line) return Error{std_line.error()};
    Result<std::vector<float>> std = numbers(c, **std_line, 1, dim, "feature_std", true);
    if (!std) return Error{std.error()};
    j.standardizer_.mean = *mean;
    j.standardizer_.std = *std;

    Result<const Line*> mc = c.expect("min_confidence", 1);
    if (!mc) return Error{mc.error()};
    Result<double> min_confidence = number(c, (*mc)->tokens[1], "min_confidence");
    if (!min_confidence) return Error{min_confidence.error()};
    if (*min_confidence < 0.0 || *min_confidence > 1.0) {
      return c.bad("min_confidence must be in [0, 1]");
    }
    j.min_confidence_ = *min_confidence;
    Result<const Line*> ot = c.expect("ood_threshold", 1);
    if (!ot) return Error{ot.error()};
    Result<double> threshold = number(c, (*ot)->tokens[1], "ood_threshold");
    if (!threshold) return Error{threshold.error()};
    if (!(*threshold > 0.0)) return c.bad("ood_threshold must be above 0");
    j.ood_threshold_ = *threshold;

    if (Status st = read_classifier(c, "style", dim, j.style_); !st) return Error{st.error()};
    if (Status st = read_classifier(c, "content", dim, j.content_); !st) return Error{st.error()};
    for (const std::string& content : j.content_.classes) {
      Result<const Line*> g = c.expect("ood_group", dim + 1);
      if (!g) return Error{g.error()};
      if ((*g)->tokens[1] != content) {
        return c.bad("ood_group '" + printable_text((*g)->tokens[1]) + "', expected '" + content +
                     "'");
      }
      Result<std::vector<float>> gm = numbers(c, **g, 2, dim, "ood_group");
      if (!gm) return Error{gm.error()};
      Result<const Line*> gs = c.expect("ood_std", dim + 1);
      if (!gs) return Error{gs.error()};
      if ((*gs)->tokens[1] != content) {
        return c.bad("ood_std '" + printable_text((*gs)->tokens[1]) + "', expected '" + content +
                     "'");
      }
      Result<std::vector<float>> gsd = numbers(c, **gs, 2, dim, "ood_std", true);
      if (!gsd) return Error{gsd.error()};
      j.ood_mean_.push_back(*gm);
      j.ood_std_.push_back(*gsd);
      Result<const Line*> tr = c.expect("turn_degrees", 3);
      if (!tr) return Error{tr.error()};
      if ((*tr)->tokens[1] != content) {
        return c.bad("turn_degrees '" + printable_text((*tr)->tokens[1]) + "', expected '" +
                     content + "'");
      }
      Result<std::vector<float>> range = numbers(c, **tr, 2, 2, "turn_degrees");
      if (!range) return Error{range.error()};
      if (!((*range)[0] >= 0.0f && (*range)[0] <= (*range)[1] && (*range)[1] <= 36000.0f)) {
        return c.bad("turn_degrees: needs 0 <= MIN <= MAX <= 36000");
      }
      j.turn_min_deg_.push_back((*range)[0]);
      j.turn_max_deg_.push_back((*range)[1]);
    }
    if (!c.done() && c.peek().tokens.front() == "summary") {
      j.summary_ = printable_text(c.peek().rest);
      c.advance();
    }
    if (Result<const Line*> end = c.expect("end", 0); !end) return Error{end.error()};
    if (!c.done()) return c.error("nothing may follow 'end'");
    return j;
  }

  static std::string serialize(const MotionJudges& j) {
    std::ostringstream out;
    out << kMagic << " " << kVersion << "\n"
        << "joints " << j.joint_names_.size() << join(j.joint_names_) << "\n"
        << "window_frames " << j.window_frames_ << "\n"
        << "stride_frames " << j.stride_frames_ << "\n"
        << "features " << motion_feature_dim() << "\n"
        << "feature_mean" << join(j.standardizer_.mean) << "\n"
        << "feature_std" << join(j.standardizer_.std) << "\n";
    char number[64];
    std::snprintf(number, sizeof number, "%.9g", j.min_confidence_);
    out << "min_confidence " << number << "\n";
    std::snprintf(number, sizeof number, "%.9g", j.ood_threshold_);
    out << "ood_threshold " << number << "\n";
    for (const MotionClassifier* c : {&j.style_, &j.content_}) {
      const LogisticModel& m = c->model;
      std::snprintf(number, sizeof number, "%.9g", static_cast<double>(m.temperature));
      out << "classifier " << (c == &j.style_ ? "style" : "content") << " " << c->classes.size()
          << "\nclasses " << c->classes.size() << join(c->classes) << "\ntemperature " << number
          << "\nbias" << join(m.bias) << "\n";
      for (size_t k = 0; k < c->classes.size(); ++k) {
        const std::vector<float> row(m.weights.begin() + static_cast<long>(k * m.dim),
                                     m.weights.begin() + static_cast<long>((k + 1) * m.dim));
        out << "weights " << c->classes[k] << join(row) << "\n";
      }
    }
    for (size_t g = 0; g < j.ood_mean_.size(); ++g) {
      out << "ood_group " << j.content_.classes[g] << join(j.ood_mean_[g]) << "\n"
          << "ood_std " << j.content_.classes[g] << join(j.ood_std_[g]) << "\n"
          << "turn_degrees " << j.content_.classes[g]
          << join(std::vector<float>{j.turn_min_deg_[g], j.turn_max_deg_[g]}) << "\n";
    }
    if (!j.summary_.empty()) out << "summary " << j.summary_ << "\n";
    out << "end\n";
    return out.str();
  }
};

Result<MotionJudges> MotionJudges::parse(const std::string& text, const std::string& name) {
  return MotionJudgesFile::parse(text, name);
}

std::string MotionJudges::serialize() const { return MotionJudgesFile::serialize(*this); }

Result<MotionJudges> MotionJudges::load(const std::string& path) {
  Result<std::string> bytes = read_file_bytes(path, kMaxFileBytes);
  if (!bytes) return Error{bytes.error()};
  return parse(*bytes, path);
}

Status MotionJudges::save(const std::string& path) const {
  return write_file_atomically(path, serialize());
}

}  // namespace styleerd
