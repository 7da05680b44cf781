#include "app/flags/flags.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace styleerd::flags {

namespace {

std::string number_text(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", x);
  return text;
}

// The whole of `text` as a decimal number, or false.
bool read_number(const std::string& text, double* value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  return *end == '\0' && errno != ERANGE && !std::isnan(*value);
}

// Decimal digits only, and no leading zero: CLI11 converts the text itself and reads "010" as
// octal, so such a number is refused rather than read two ways.
bool read_whole_number(const std::string& text, long long* value) {
  const size_t digits = text.find_first_not_of("+-");
  if (digits > 1 || digits == std::string::npos) return false;
  if (text.find_first_not_of("0123456789", digits) != std::string::npos) return false;
  if (text[digits] == '0' && text.size() > digits + 1) return false;
  char* end = nullptr;
  errno = 0;
  *value = std::strtoll(text.c_str(), &end, 10);
  return *end == '\0' && errno != ERANGE;
}

// The usage line first (the tests and users read it as the first line), then the
// description; each flag shows its value's name, and its help ends with its range and
// default.
class HouseFormatter : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string name,
                        CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
    std::stringstream out;
    out << make_usage(app, name);
    if (const std::string description = make_description(app); !description.empty()) {
      out << '\n' << description;
    }
    out << make_positionals(app) << make_groups(app, mode) << make_subcommands(app, mode);
    if (const std::string footer = make_footer(app); !footer.empty()) out << '\n' << footer;
    return out.str();
  }

  std::string make_option_opts(const CLI::Option* opt) const override {
    if (opt->get_expected_max() == 0 || opt->get_positional()) return "";
    const std::string value = value_name(opt);
    return value.empty() ? "" : " " + value;
  }

  std::string make_option_desc(const CLI::Option* opt) const override {
    // CLI11 appends each check's description to the type's name: "A:in [0, 1]".
    const std::string type = opt->get_type_name();
    const size_t checks = type.find(':');
    std::string extra = checks == std::string::npos ? "" : type.substr(checks);
    for (size_t c = extra.find(':'); c != std::string::npos; c = extra.find(':', c)) {
      extra.replace(c, 1, c == 0 ? "" : "; ");
    }
    if (!opt->get_default_str().empty()) {
      extra += (extra.empty() ? "" : "; ") + std::string("default ") + opt->get_default_str();
    }
    if (opt->get_required() && !opt->get_positional()) {
      extra += (extra.empty() ? "" : "; ") + std::string("required");
    }
    std::string description = opt->get_description();
    if (!extra.empty()) description += (description.empty() ? "(" : " (") + extra + ")";
    return description;
  }

 private:
  // The value's name: the option text when set (it may hold a colon, "S2:W"; its checks
  // then have no description), else the type name up to the first check's description.
  static std::string value_name(const CLI::Option* opt) {
    if (!opt->get_option_text().empty()) return opt->get_option_text();
    const std::string type = opt->get_type_name();
    return type.substr(0, type.find(':'));
  }
};

// "styleerd info": the app and the subcommands the command line named.
std::string program_name(const CLI::App& app) {
  std::string name = app.get_name();
  for (const CLI::App* at = &app; !at->get_subcommands().empty();) {
    at = at->get_subcommands().front();
    name += " " + at->get_name();
  }
  return name;
}

}  // namespace

std::string Interval::text() const {
  return (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]");
}

bool Interval::contains(double x) const {
  return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
}

CLI::Validator number_in(Interval range) {
  return CLI::Validator(
      [range](std::string& value) -> std::string {
        double x = 0.0;
        if (!read_number(value, &x)) return "'" + value + "' is not a number";
        if (!range.contains(x)) return value + " not in " + range.text();
        return "";
      },
      "in " + range.text());
}

CLI::Validator whole_number_in(Interval range) {
  return CLI::Validator(
      [range](std::string& value) -> std::string {
        long long x = 0;
        if (!read_whole_number(value, &x)) return "'" + value + "' is not a whole number";
        if (!range.contains(static_cast<double>(x))) return value + " not in " + range.text();
        return "";
      },
      "a whole number in " + range.text());
}

CLI::Validator checked_by(std::function<std::string(const std::string&)> problem,
                          std::string description) {
  return CLI::Validator([problem](std::string& value) { return problem(value); },
                        std::move(description));
}

CLI::Option* add_number(CLI::App& app, const std::string& name, double& value,
                        const std::string& help, Interval range, const std::string& type) {
  return app.add_option(name, value, help)
      ->type_name(type)
      ->check(number_in(range))
      ->capture_default_str();
}

void use_house_style(CLI::App& app) {
  app.formatter(std::make_shared<HouseFormatter>());
  app.get_formatter()->label("Usage", "usage");
  app.get_formatter()->label("OPTIONS", "options");
  app.get_formatter()->label("SUBCOMMAND", "COMMAND");
  app.option_defaults()->group("flags");
  app.get_formatter()->label("Positionals", "arguments");
  app.get_formatter()->column_width(26);
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.set_help_flag("-h,--help", "print this help and exit");  // in the "flags" group
}

int parse(CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them so
  try {
    app.parse(reversed);
    return -1;
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    // CLI11 checks what is required before what is unknown: "FILE is required" would hide that
    // the FILE given was taken for an unknown flag's value, or that the flag was mistyped.
    if (const std::vector<std::string> extras = app.remaining(true);
        !extras.empty() && dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
      message = CLI::ExtrasError(extras).what();
    }
    // CLI11 says "--fps: 1 required N missing" for a flag at the end without its value.
    const size_t colon = message.find(':');
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr &&
        message.ends_with(" missing") && colon != std::string::npos) {
      message = message.substr(0, colon) + " needs a value";
    }
    const std::string program = program_name(app);
    const std::string help = app.help();
    std::fprintf(stderr, "%s: %s\n%s\n'%s --help' describes every flag.\n", program.c_str(),
                 message.c_str(), help.substr(0, help.find('\n')).c_str(), program.c_str());
    return 2;
  }
}

}  // namespace styleerd::flags
