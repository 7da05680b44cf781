#include <cstdlib>
#include <string>

#include "core/model/stylizer.h"

namespace styleerd {

std::string default_model_path() {
  if (const char* env = std::getenv("STYLEERD_MODEL"); env && *env) return env;
  return STYLEERD_DEFAULT_MODEL_PATH;
}

}  // namespace styleerd
