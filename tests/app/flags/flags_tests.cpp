// The checks, the help layout and the exit codes that the `styleerd` commands and the editor
// share (app/flags/flags.h), on a small CLI::App of our own.
#include "app/flags/flags.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

using styleerd::flags::Interval;

namespace {

struct Parsed {
  int code = -1;
  double rate = 30.0;
  int count = 4;
};

// `tool [--rate R] [--count N]`: R in (0, 1000], N a whole number in [1, 10].
Parsed parse(const std::vector<std::string>& args) {
  CLI::App app{"a tool", "tool"};
  styleerd::flags::use_house_style(app);
  Parsed parsed;
  app.add_option("--rate", parsed.rate, "a rate")
      ->type_name("R")
      ->check(styleerd::flags::number_in({0, 1000, true}))
      ->capture_default_str();
  app.add_option("--count", parsed.count, "a count")
      ->type_name("N")
      ->check(styleerd::flags::whole_number_in({1, 10}));
  parsed.code = styleerd::flags::parse(app, args);
  return parsed;
}

// The message a check gives for `value` ("" when it is accepted).
std::string problem(CLI::Validator check, std::string value) { return check(value); }

}  // namespace

TEST_CASE("flags: Interval includes or excludes each end and refuses NaN") {
  const Interval closed{0, 1};
  CHECK(closed.text() == "[0, 1]");
  CHECK(closed.contains(0.0));
  CHECK(closed.contains(1.0));
  CHECK_FALSE(closed.contains(1.0000001));
  CHECK_FALSE(closed.contains(std::nan("")));
  const Interval open{0, 1, true, true};
  CHECK(open.text() == "(0, 1)");
  CHECK_FALSE(open.contains(0.0));
  CHECK_FALSE(open.contains(1.0));
  CHECK(open.contains(0.5));
  CHECK(Interval{2, 1e6}.text() == "[2, 1000000]");
  CHECK(Interval{0, 1e-4}.text() == "[0, 0.0001]");
}

TEST_CASE("flags: number_in names the value and the range") {
  const CLI::Validator check = styleerd::flags::number_in({0, 1});
  CHECK(problem(check, "0.5").empty());
  CHECK(problem(check, "1e-3").empty());
  CHECK(problem(check, "1.5") == "1.5 not in [0, 1]");
  CHECK(problem(check, "-0.1") == "-0.1 not in [0, 1]");
  CHECK(problem(check, "much") == "'much' is not a number");
  CHECK(problem(check, "") == "'' is not a number");
  CHECK(problem(check, "0.5x") == "'0.5x' is not a number");
  CHECK(problem(check, " 0.5") == "' 0.5' is not a number");
  CHECK(problem(check, "nan") == "'nan' is not a number");
  CHECK(problem(check, "1e999") == "'1e999' is not a number");
  CHECK(check.get_description() == "in [0, 1]");
}

TEST_CASE("flags: whole_number_in takes decimal whole numbers only") {
  const CLI::Validator check = styleerd::flags::whole_number_in({1, 1024});
  CHECK(problem(check, "8").empty());
  CHECK(problem(check, "0") == "0 not in [1, 1024]");
  CHECK(problem(check, "2000") == "2000 not in [1, 1024]");
  CHECK(problem(check, "2.5") == "'2.5' is not a whole number");
  CHECK(problem(check, "0x10") == "'0x10' is not a whole number");
  CHECK(problem(check, "99999999999999999999") == "'99999999999999999999' is not a whole number");
  CHECK(problem(check, "+8").empty());
  CHECK(problem(check, "-3") == "-3 not in [1, 1024]");
  CHECK(problem(check, "") == "'' is not a whole number");
  CHECK(problem(check, "8 ") == "'8 ' is not a whole number");
  // CLI11 alone would read "010" as octal 8: it is refused rather than read two ways.
  CHECK(problem(check, "010") == "'010' is not a whole number");
  CHECK(parse({"--count", "010"}).code == 2);
  CHECK(problem(styleerd::flags::whole_number_in({0, 5}), "0").empty());
}

TEST_CASE("flags: checked_by reports the function's problem") {
  const CLI::Validator check = styleerd::flags::checked_by(
      [](const std::string& v) { return v == "ok" ? std::string() : "'" + v + "' is not ok"; },
      "ok only");
  CHECK(problem(check, "ok").empty());
  CHECK(problem(check, "no") == "'no' is not ok");
  CHECK(check.get_description() == "ok only");
}

TEST_CASE("flags: parse runs, shows the help or refuses with exit code 2") {
  const Parsed good = parse({"--rate", "60", "--count=3"});
  CHECK(good.code == -1);
  CHECK(good.rate == 60.0);
  CHECK(good.count == 3);
  CHECK(parse({}).rate == 30.0);                             // the default stays
  CHECK(parse({"--rate", "1", "--rate", "2"}).rate == 2.0);  // the last value wins
  CHECK(parse({"--help"}).code == 0);
  CHECK(parse({"-h"}).code == 0);
  CHECK(parse({"--rate", "0"}).code == 2);     // out of range
  CHECK(parse({"--rate", "fast"}).code == 2);  // not a number
  CHECK(parse({"--rate"}).code == 2);          // no value
  CHECK(parse({"--speed", "1"}).code == 2);    // unknown flag
  CHECK(parse({"extra"}).code == 2);           // unexpected argument
  CHECK(parse({"--count", "3", "--", "x"}).code == 2);
  CHECK(parse({"--count", "0"}).count == 4);  // a refused value is not stored
}

TEST_CASE("flags: the help starts with the usage line and shows ranges and defaults") {
  CLI::App app{"a tool", "tool"};
  styleerd::flags::use_house_style(app);
  double rate = 30.0;
  std::string mix;
  app.add_option("--rate", rate, "a rate")
      ->type_name("R")
      ->check(styleerd::flags::number_in({0, 1000, true}))
      ->capture_default_str();
  app.add_option("--mix", mix, "a pair")->option_text("S:W")->required();
  app.footer("More words.");
  const std::string help = app.help();
  INFO(help);
  CHECK_THAT(help, Catch::StartsWith("usage: tool [options]\n\na tool\n"));
  CHECK_THAT(help,
             Catch::Contains("  --rate R                a rate (in (0, 1000]; default 30)\n"));
  CHECK_THAT(help, Catch::Contains("  --mix S:W               a pair (required)\n"));
  CHECK_THAT(help, Catch::Contains("  -h,--help               print this help and exit\n"));
  CHECK_THAT(help, Catch::EndsWith("\nMore words.\n"));
}

TEST_CASE("flags: add_whole_number and add_number declare the check, the name and the default") {
  CLI::App app{"a tool", "tool"};
  styleerd::flags::use_house_style(app);
  int steps = 400;
  uint64_t seed = 1;
  double weight = 4.0;
  styleerd::flags::add_whole_number(app, "--steps", steps, "steps", {1, 1e6});
  styleerd::flags::add_whole_number(app, "--seed", seed, "a seed", {0, 4294967295.0}, "S");
  styleerd::flags::add_number(app, "--w", weight, "a weight", {0, 1000});
  const std::string help = app.help();
  INFO(help);
  CHECK_THAT(help,
             Catch::Contains("  --steps N               steps (a whole number in [1, 1000000]; "
                             "default 400)\n"));
  CHECK_THAT(help, Catch::Contains("  --seed S                a seed (a whole number in [0, "
                                   "4294967295]; default 1)\n"));
  CHECK_THAT(help,
             Catch::Contains("  --w W                   a weight (in [0, 1000]; default 4)\n"));

  CHECK(styleerd::flags::parse(app, {"--steps", "7", "--seed", "4294967295", "--w", "0.5"}) == -1);
  CHECK(steps == 7);
  CHECK(seed == 4294967295u);
  CHECK(weight == 0.5);
  CHECK(styleerd::flags::parse(app, {"--steps", "0"}) == 2);
  CHECK(styleerd::flags::parse(app, {"--seed", "4294967296"}) == 2);
  CHECK(styleerd::flags::parse(app, {"--w", "1000.5"}) == 2);
  CHECK(styleerd::flags::parse(app, {"--w", "heavy"}) == 2);
}
