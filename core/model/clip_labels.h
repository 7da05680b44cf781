// Style and content of a clip from its file name, for the editor's style panel and
// `styleerd stylize`: the stem's `_`-separated tokens are matched against the model's own
// vocabularies, so `dataset-2_walk-turn-left_elderly_011` gives content walk-turn-left, style
// elderly. Case-insensitive. Torch-free.
#pragma once

#include <string>
#include <vector>

namespace styleerd {

struct GuessedLabels {
  int style = -1;    // index into styles, -1 when no token matches
  int content = -1;  // index into contents
};

GuessedLabels guess_labels(const std::string& path, const std::vector<std::string>& styles,
                           const std::vector<std::string>& contents);

}  // namespace styleerd
