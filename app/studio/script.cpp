#include "app/studio/script.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "core/io/atomic_file.h"

namespace styleerd::studio {

namespace {

enum class Args {
  kNone,
  kPath,
  kWord,
  kNumber,
  kTwoNumbers,
  kOnOff,
  kPathAndWord,
  kWordAndPath,
  kNumberAndOptionalPath
};

const std::map<std::string, Args>& verbs() {
  static const std::map<std::string, Args> kVerbs = {
      {"open", Args::kPath},
      {"demo", Args::kNone},
      {"input-style", Args::kWord},
      {"content", Args::kWord},
      {"style", Args::kWord},
      {"style-b", Args::kWord},
      {"alpha", Args::kNumber},
      {"mix", Args::kNumber},
      {"curve-key", Args::kTwoNumbers},
      {"curve", Args::kOnOff},
      {"online", Args::kOnOff},
      {"foot-lock", Args::kOnOff},
      {"pace", Args::kOnOff},
      {"smooth", Args::kOnOff},
      {"via-neutral", Args::kOnOff},
      {"own-stance", Args::kOnOff},
      {"feet-follow", Args::kOnOff},
      {"input-detail", Args::kWord},
      {"display", Args::kWord},
      {"overlay", Args::kOnOff},
      {"follow", Args::kOnOff},
      {"loop", Args::kOnOff},
      {"speed", Args::kNumber},
      {"reference-folder", Args::kPath},
      {"reference", Args::kPath},
      {"seek", Args::kNumber},
      {"play", Args::kNumber},
      {"wait", Args::kNone},
      {"drop", Args::kPath},
      {"screenshot", Args::kPath},
      {"export", Args::kPath},
      {"export-all", Args::kPath},
      {"take", Args::kPath},
      {"remove-take", Args::kNone},
      {"mirror-take", Args::kNone},
      {"export-frames", Args::kPathAndWord},
      {"export-range", Args::kTwoNumbers},
      {"export-view", Args::kWord},
      {"measure-fps", Args::kNumber},
      {"window", Args::kTwoNumbers},
      {"show", Args::kWord},
      {"map-joint", Args::kWordAndPath},
      {"map-load", Args::kPath},
      {"map-save", Args::kPath},
      {"map-reset", Args::kNone},
      {"map-forget", Args::kNone},
      {"teach", Args::kWord},
      {"teach-steps", Args::kNumber},
      {"teach-neutral-takes", Args::kNumber},
      {"teach-neutral", Args::kPath},
      {"teach-output", Args::kPath},
      {"teach-wait-step", Args::kNumber},
      {"teach-stop", Args::kNone},
      {"teach-cancel", Args::kNone},
      {"export-cancel-at", Args::kNumberAndOptionalPath},
      {"undo", Args::kNone},
      {"redo", Args::kNone},
      {"quit", Args::kNone},
  };
  return kVerbs;
}

bool parse_number(const std::string& s, double& value) {
  char* end = nullptr;
  value = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && !s.empty() && std::isfinite(value);
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

}  // namespace

double ScriptCommand::number(size_t i) const {
  return i < args.size() ? std::strtod(args[i].c_str(), nullptr) : 0.0;
}

Result<std::vector<ScriptCommand>> parse_script(const std::string& text, const std::string& name) {
  std::vector<ScriptCommand> commands;
  std::istringstream in(text);
  std::string raw;
  int line_number = 0;
  while (std::getline(in, raw)) {
    ++line_number;
    const size_t hash = raw.find('#');
    const std::string line = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const size_t space = line.find_first_of(" \t");
    ScriptCommand c;
    c.line = line_number;
    c.verb = line.substr(0, space);
    const std::string rest = space == std::string::npos ? "" : trim(line.substr(space));
    const std::string where = name + ":" + std::to_string(line_number) + ": ";
    auto it = verbs().find(c.verb);
    if (it == verbs().end()) return Error{where + "unknown command '" + c.verb + "'"};
    std::istringstream words(rest);
    std::vector<std::string> tokens;
    for (std::string w; words >> w;) tokens.push_back(w);
    double number = 0.0;
    switch (it->second) {
      case Args::kNone:
        if (!tokens.empty()) return Error{where + "'" + c.verb + "' takes no argument"};
        break;
      case Args::kPath:
        if (rest.empty()) return Error{where + "'" + c.verb + "' needs a path"};
        c.args = {rest};
        break;
      case Args::kWord:
        if (tokens.size() != 1) return Error{where + "'" + c.verb + "' needs one name"};
        c.args = tokens;
        break;
      case Args::kNumber:
      case Args::kTwoNumbers: {
        const size_t want = it->second == Args::kNumber ? 1 : 2;
        if (tokens.size() != want) {
          return Error{where + "'" + c.verb + "' needs " + std::to_string(want) + " number(s)"};
        }
        for (const std::string& t : tokens) {
          if (!parse_number(t, number)) return Error{where + "'" + t + "' is not a number"};
        }
        c.args = tokens;
        break;
      }
      case Args::kOnOff:
        if (tokens.size() != 1 || (tokens[0] != "on" && tokens[0] != "off")) {
          return Error{where + "'" + c.verb + "' needs 'on' or 'off'"};
        }
        c.args = tokens;
        break;
      case Args::kWordAndPath: {
        // MODEL_JOINT SOURCE_JOINT: the source joint's name may contain spaces (glTF nodes).
        if (tokens.size() < 2) {
          return Error{where + "'" + c.verb + "' needs a model joint and a source joint (or " +
                       "'synthesize')"};
        }
        c.args = {tokens[0], trim(rest.substr(tokens[0].size()))};
        break;
      }
      case Args::kNumberAndOptionalPath: {
        // X [PATH]: the path is the rest of the line after the number.
        if (tokens.empty() || !parse_number(tokens[0], number)) {
          return Error{where + "'" + c.verb + "' needs a number and an optional path"};
        }
        c.args = {tokens[0]};
        if (const std::string path = trim(rest.substr(tokens[0].size())); !path.empty())
          c.args.push_back(path);
        break;
      }
      case Args::kPathAndWord: {
        // FOLDER FORMAT [COUNT]: the folder may contain spaces, so read from the end.
        std::string head = rest, count;
        size_t last = head.find_last_of(" \t");
        if (last != std::string::npos && parse_number(head.substr(last + 1), number)) {
          count = head.substr(last + 1);
          head = trim(head.substr(0, last));
          last = head.find_last_of(" \t");
          if (number < 1) return Error{where + "'" + c.verb + "' needs a frame count >= 1"};
        }
        const std::string word = last == std::string::npos ? "" : head.substr(last + 1);
        if (word != "png" && word != "exr") {
          return Error{where + "'" + c.verb +
                       "' needs a folder, 'png' or 'exr' and an optional count"};
        }
        c.args = {trim(head.substr(0, last)), word};
        if (!count.empty()) c.args.push_back(count);
        break;
      }
    }
    if (c.verb == "window" &&
        (c.number(0) < 320 || c.number(1) < 240 || c.number(0) > 8192 || c.number(1) > 8192)) {
      return Error{where + "'window' needs a width and height from 320x240 to 8192x8192"};
    }
    if ((c.verb == "play" || c.verb == "measure-fps" || c.verb == "seek" ||
         c.verb == "teach-neutral-takes" || c.verb == "teach-wait-step") &&
        c.number(0) < 0) {
      return Error{where + "'" + c.verb + "' needs a count >= 0"};
    }
    if (c.verb == "export-cancel-at" && !(c.number(0) >= 0 && c.number(0) < 1)) {
      return Error{where + "'export-cancel-at' needs a share of the export from 0 to below 1"};
    }
    if (c.verb == "teach-steps" && !(c.number(0) >= 1 && c.number(0) <= 1000000)) {
      return Error{where + "'teach-steps' needs a count from 1 to 1000000"};
    }
    commands.push_back(std::move(c));
  }
  return commands;
}

Result<std::vector<ScriptCommand>> load_script(const std::string& path) {
  Result<std::string> text = read_file_bytes(path);
  if (!text) return Error{text.error()};
  return parse_script(*text, path);
}

}  // namespace styleerd::studio
