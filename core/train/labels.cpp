#include "core/train/labels.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>
#include <sstream>

#include "core/motion/lower_case.h"
namespace styleerd {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\"");
  if (b == std::string::npos) return {};
  const size_t e = s.find_last_not_of(" \t\r\"");
  return s.substr(b, e - b + 1);
}

bool all_digits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::optional<std::string> xia_content(const std::string& code) {
  static const std::map<std::string, std::string> kCodes = {
      {"01", "walk"}, {"13", "run"}, {"16", "jump"}, {"18", "punch"}, {"22", "kick"}};
  auto it = kCodes.find(code);
  if (it == kCodes.end()) return std::nullopt;
  return it->second;
}

}  // namespace

std::optional<ClipLabels> labels_from_file_name(const std::string& path) {
  const std::string stem = lower_case(std::filesystem::path(path).stem().string());
  const std::vector<std::string> parts = split(stem, '_');
  if (parts.size() == 4 && parts[0].rfind("dataset-", 0) == 0 && !parts[1].empty() &&
      !parts[2].empty() && all_digits(parts[3])) {
    return ClipLabels{parts[2], parts[1]};
  }
  if (parts.size() == 3 && !parts[0].empty() && all_digits(parts[1]) && all_digits(parts[2])) {
    if (std::optional<std::string> content = xia_content(parts[1])) {
      return ClipLabels{parts[0], *content};
    }
  }
  return std::nullopt;
}

Result<std::map<std::string, ClipLabels>> parse_labels_csv(const std::string& text,
                                                           const std::string& path) {
  std::map<std::string, ClipLabels> labels;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields = split(line, ',');
    if (fields.size() != 3) {
      return Error{path + ":" + std::to_string(line_number) +
                   ": expected 'file,style,content', got " + std::to_string(fields.size()) +
                   " fields"};
    }
    for (std::string& f : fields) f = trim(f);
    if (line_number == 1 && lower_case(fields[0]) == "file") continue;  // header
    if (fields[0].empty() || fields[1].empty() || fields[2].empty()) {
      return Error{path + ":" + std::to_string(line_number) + ": empty field"};
    }
    const std::string file = std::filesystem::path(fields[0]).filename().string();
    if (labels.count(file)) {
      return Error{path + ":" + std::to_string(line_number) + ": '" + file + "' listed twice"};
    }
    labels[file] = ClipLabels{lower_case(fields[1]), lower_case(fields[2])};
  }
  return labels;
}

std::vector<std::string> vocabulary(const std::vector<std::string>& values) {
  std::set<std::string> unique(values.begin(), values.end());
  return {unique.begin(), unique.end()};
}

}  // namespace styleerd
