// The model the CLI tests stylize and map with: $STYLEERD_MODEL or the default model of the
// checkout. Cases that need it call SKIP_WITHOUT_MODEL first, so the suite passes without one.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/test_paths.h"

namespace styleerd::test {

inline std::string model_for_tests() {
  if (const char* env = std::getenv("STYLEERD_MODEL"); env && *env) return env;
  return (source_dir() / "assets/models/styleerd_default.model").string();
}

}  // namespace styleerd::test

#define SKIP_WITHOUT_MODEL()                                                      \
  do {                                                                            \
    if (!std::filesystem::is_regular_file(::styleerd::test::model_for_tests())) { \
      WARN("skipped: no model at '" << ::styleerd::test::model_for_tests()        \
                                    << "' (set STYLEERD_MODEL)");                 \
      return;                                                                     \
    }                                                                             \
  } while (0)
