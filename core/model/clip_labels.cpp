#include "core/model/clip_labels.h"

#include <filesystem>
#include <sstream>

#include "core/motion/lower_case.h"
namespace styleerd {

namespace {

int find_token(const std::vector<std::string>& tokens, const std::vector<std::string>& vocabulary) {
  // The last match wins: in Bandai names the style follows the content.
  int found = -1;
  for (const std::string& token : tokens) {
    for (size_t i = 0; i < vocabulary.size(); ++i) {
      if (lower_case(vocabulary[i]) == token) found = static_cast<int>(i);
    }
  }
  return found;
}

}  // namespace

GuessedLabels guess_labels(const std::string& path, const std::vector<std::string>& styles,
                           const std::vector<std::string>& contents) {
  const std::string stem = lower_case(std::filesystem::path(path).stem().string());
  std::vector<std::string> tokens;
  std::istringstream in(stem);
  for (std::string token; std::getline(in, token, '_');)
    if (!token.empty()) tokens.push_back(token);
  return {find_token(tokens, styles), find_token(tokens, contents)};
}

}  // namespace styleerd
