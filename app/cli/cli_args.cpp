#include "app/cli/cli_args.h"

#include <cstdlib>

namespace styleerd::cli {

Args::Args(const std::vector<std::string>& argv, std::set<std::string> value_flags,
           std::set<std::string> bool_flags)
    : value_flags_(std::move(value_flags)), bool_flags_(std::move(bool_flags)) {
  bool_flags_.insert("help");
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& arg = argv[i];
    if (arg == "-h") {
      present_.insert("help");
      continue;
    }
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (value_flags_.count(name)) {
      if (inline_value) {
        values_[name] = *inline_value;
      } else if (i + 1 < argv.size()) {
        values_[name] = argv[++i];
      } else {
        error_ = "--" + name + " needs a value";
        return;
      }
      present_.insert(name);
    } else if (bool_flags_.count(name)) {
      if (inline_value) {
        error_ = "--" + name + " takes no value";
        return;
      }
      present_.insert(name);
    } else {
      error_ = "unknown option --" + name;
      return;
    }
  }
}

bool Args::has(const std::string& flag) const { return present_.count(flag) > 0; }

std::optional<std::string> Args::value(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::value_or(const std::string& flag, const std::string& fallback) const {
  return value(flag).value_or(fallback);
}

double Args::number_or(const std::string& flag, double fallback, std::string* error) const {
  std::optional<std::string> text = value(flag);
  if (!text) return fallback;
  char* end = nullptr;
  const double number = std::strtod(text->c_str(), &end);
  if (text->empty() || *end != '\0') {
    *error = "--" + flag + ": '" + *text + "' is not a number";
    return fallback;
  }
  return number;
}

}  // namespace styleerd::cli
