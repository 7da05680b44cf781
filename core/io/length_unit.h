// Length units a user can name for a file (`--unit cm`), as metres per file unit.
#pragma once

#include <string>
#include <string_view>

#include "core/motion/result.h"

namespace styleerd {

// "m" 1, "cm" 0.01, "mm" 0.001, "inch" 0.0254, or a positive number of metres per unit
// ("0.05644"). Errors say what is accepted.
Result<float> parse_length_unit(std::string_view text);

// "m", "cm", "mm", "inch", "CMU (0.0254/0.45 m)" for the factors above, else "<factor> m".
std::string length_unit_name(float metres_per_unit);

}  // namespace styleerd
