// Tokens, lines and numbers of BVH text: internal to core/io/bvh_reader.cpp (and its tests).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "core/motion/printable_text.h"

namespace styleerd::bvh_detail {

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }

// Splits text into whitespace-separated tokens and tracks line numbers. LF, CRLF and CR each
// end one line.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  }

  int line() const { return line_; }
  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  size_t remaining() const { return text_.size() - pos_; }

  // The next token, or "" at the end.
  std::string_view token() {
    skip_space();
    const size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }

  // The rest of the current line without surrounding blanks; the line end is not consumed.
  std::string_view rest_of_line() {
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
    const size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
    size_t end = pos_;
    while (end > start && is_blank(text_[end - 1])) --end;
    return text_.substr(start, end - start);
  }

  // Moves to the next line that holds anything but blanks and returns its content (without
  // the line end) and sets line() to its number; std::nullopt at the end of the text.
  std::optional<std::string_view> next_nonblank_line() {
    for (;;) {
      skip_space();
      if (pos_ >= text_.size()) return std::nullopt;
      const size_t start = pos_;
      while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
      return text_.substr(start, pos_ - start);
    }
  }

 private:
  // At the end of the text, line() stays on the last line with content, so that "unexpected
  // end of file" points at where the file stops rather than past it.
  void skip_space() {
    const int line_before = line_;
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      const char c = text_[pos_++];
      if (c == '\n' || (c == '\r' && (pos_ >= text_.size() || text_[pos_] != '\n'))) ++line_;
    }
    if (pos_ >= text_.size()) line_ = line_before;
  }

  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
};

// The largest magnitude of a number in a BVH file (lengths in file units, angles in degrees):
// far above any real value, and small enough that every value survives float storage and the
// writer's fixed notation. BvhWriter refuses a clip that would need more.
inline constexpr double kMaxBvhNumber = 1e8;

// Parses a whole token as a finite number of at most kMaxBvhNumber in magnitude ("1.2e-05",
// "+3", ".5"). from_chars is locale-independent and fast, which matters for the trainer's 600
// files.
inline bool parse_number(std::string_view token, double* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  if (ptr != end) return false;
  if (ec == std::errc::result_out_of_range) {
    // Underflow (1e-400) reads as zero; overflow is not a length or angle.
    const std::string copy(token);
    *value = std::strtod(copy.c_str(), nullptr);
  } else if (ec != std::errc()) {
    return false;
  }
  return std::isfinite(*value) && std::abs(*value) <= kMaxBvhNumber;
}

// A token from the file for a message: at most 60 bytes, escaped (core/motion/printable_text.h).
inline std::string quote_token(std::string_view s) {
  std::string text = printable_text(s.substr(0, 60));
  if (s.size() > 60) text += "...";
  return "'" + text + "'";
}

}  // namespace styleerd::bvh_detail
