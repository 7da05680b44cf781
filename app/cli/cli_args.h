// Minimal argument parsing shared by the `styleerd` subcommands.
//
// Flags are `--name value` or `--name=value`; boolean flags are `--name`. Anything not
// starting with `--` is a positional argument. A subcommand declares what it accepts, so an
// unknown flag is an error that names it.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace styleerd::cli {

class Args {
 public:
  // value_flags take a value; bool_flags do not. "help" is always accepted as a bool flag.
  Args(const std::vector<std::string>& argv, std::set<std::string> value_flags,
       std::set<std::string> bool_flags);

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  bool has(const std::string& flag) const;
  std::optional<std::string> value(const std::string& flag) const;
  std::string value_or(const std::string& flag, const std::string& fallback) const;
  // Parses a number; on a bad number sets *error (naming the flag) and returns fallback.
  double number_or(const std::string& flag, double fallback, std::string* error) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::set<std::string> value_flags_;
  std::set<std::string> bool_flags_;
  std::map<std::string, std::string> values_;
  std::set<std::string> present_;
  std::vector<std::string> positional_;
  std::string error_;
};

}  // namespace styleerd::cli
