// What the `styleerd` commands and the editor share on top of CLI11: number checks whose
// messages name the flag, the value and the range ("--alpha: 1.5 not in [0, 1]"), a help
// layout that starts with the usage line, and one way to turn a parse error into a message
// and an exit code (0 after --help, 2 for bad usage).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace styleerd::flags {

// An interval of numbers; an open end excludes its bound: (0, 1) is 0 < x < 1.
struct Interval {
  double lo = 0.0, hi = 0.0;
  bool lo_open = false, hi_open = false;
  // "[0, 1]", "(0, 1)", "[2, 65536]"
  std::string text() const;
  bool contains(double x) const;  // false for NaN
};

// A number in `range`: "'much' is not a number", "1.5 not in [0, 1]". CLI11 prefixes the
// flag's name. Its description in the help is the interval.
CLI::Validator number_in(Interval range);
// The same for a whole number: decimal digits with an optional sign; "2.5", "0x10" and "010"
// (which CLI11's own conversion would read as octal) are refused.
CLI::Validator whole_number_in(Interval range);
// A check made by a function that returns "" or the problem ("unit 'furlong' is not one of
// ..."); `description` goes into the help.
CLI::Validator checked_by(std::function<std::string(const std::string&)> problem,
                          std::string description = "");

// A whole-number flag in `range` and a number flag in `range`, their values named `type` in
// the help, which shows the range and the default (the bound value's at declaration).
template <typename T>
CLI::Option* add_whole_number(CLI::App& app, const std::string& name, T& value,
                              const std::string& help, Interval range,
                              const std::string& type = "N") {
  return app.add_option(name, value, help)
      ->type_name(type)
      ->check(whole_number_in(range))
      ->capture_default_str();
}
CLI::Option* add_number(CLI::App& app, const std::string& name, double& value,
                        const std::string& help, Interval range, const std::string& type = "W");

// Sets the help layout (the usage line first, then the description, the flags with their
// ranges and defaults) on `app` and its later subcommands; a flag given twice takes the last
// value (a training config's flags, then the command line's).
void use_house_style(CLI::App& app);

// Parses args (without the program's name) into `app`. Returns -1 when the command should
// run; otherwise the exit code after printing the help on stdout (0), or on stderr
// "PROGRAM: message" (PROGRAM: the app and subcommand names, "styleerd info"), the usage line
// and a pointer to --help (2).
int parse(CLI::App& app, const std::vector<std::string>& args);

}  // namespace styleerd::flags
