#include "core/motion/joint_names.h"

#include <algorithm>
#include <cctype>

namespace styleerd {

namespace {

bool is_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

// Words that mark a joint that is not itself a body part.
constexpr std::string_view kHelperWords[] = {
    "twist",  "roll",   "share",  "sharebone", "end",    "site",       "nub",    "tip",
    "ik",     "fk",     "pole",   "target",    "ctrl",   "control",    "mch",    "org",
    "helper", "socket", "attach", "prop",      "weapon", "corrective", "adjust", "ikfk"};

std::vector<std::string> split_words(std::string_view name) {
  const size_t ns = name.find_last_of(":|");
  if (ns != std::string_view::npos) name = name.substr(ns + 1);
  std::vector<std::string> words;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) words.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    if (std::isupper(c) && !cur.empty()) {
      const unsigned char prev = static_cast<unsigned char>(name[i - 1]);
      const bool next_lower =
          i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      // "LeftArm" -> left arm; "LHip" -> l hip; "ABCdef" -> ab cdef.
      if (std::islower(prev) || std::isdigit(prev) || next_lower) flush();
    }
    const bool digit = std::isdigit(c) != 0;
    if (!cur.empty() && digit != (std::isdigit(static_cast<unsigned char>(cur.back())) != 0)) {
      flush();
    }
    cur.push_back(static_cast<char>(std::tolower(c)));
  }
  flush();
  return words;
}

}  // namespace

bool JointName::says(std::initializer_list<std::string_view> terms) const {
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    for (std::string_view t : terms) {
      if (w == t) return true;
      // side letter glued on: "lhand", "rfoot"
      if ((w[0] == 'l' || w[0] == 'r') && w.size() == t.size() + 1 &&
          w.compare(1, t.size(), t) == 0) {
        return true;
      }
      if (i + 1 < words.size() && w.size() < t.size() && t.compare(0, w.size(), w) == 0 &&
          t.substr(w.size()) == words[i + 1]) {
        return true;
      }
    }
  }
  return false;
}

bool JointName::is_segment_of(const JointName& first) const {
  if (words.size() != first.words.size() + 1) return false;
  const std::string& last = words.back();
  if (last.size() != 3 || last[0] != '0' || last[1] != '0' || !is_digits(last) || last == "000") {
    return false;
  }
  return std::equal(first.words.begin(), first.words.end(), words.begin());
}

JointName parse_joint_name(std::string_view name) {
  JointName out;
  out.words = split_words(name);
  const std::vector<std::string>& w = out.words;
  // "L5", "T12": vertebrae (Xsens), not a side.
  const bool vertebra =
      w.size() == 2 && (w[0] == "l" || w[0] == "t" || w[0] == "c") && is_digits(w[1]);
  for (const std::string& word : w) {
    if (!vertebra && (word == "l" || word == "left")) {
      out.side = JointSide::kLeft;
      break;
    }
    if (!vertebra && (word == "r" || word == "right")) {
      out.side = JointSide::kRight;
      break;
    }
  }
  for (const std::string& word : w) {
    for (std::string_view h : kHelperWords) out.helper |= word == h;
  }
  return out;
}

}  // namespace styleerd
