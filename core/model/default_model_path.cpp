#include <cstdlib>
#include <string>

#include "core/model/stylizer.h"

namespace styleerd {

std::string model_path_from_environment() {
  const char* env = std::getenv("STYLEERD_MODEL");
  return env ? env : "";
}

std::string default_model_path() {
  if (std::string env = model_path_from_environment(); !env.empty()) return env;
  return STYLEERD_DEFAULT_MODEL_PATH;
}

}  // namespace styleerd
