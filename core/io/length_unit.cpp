#include "core/io/length_unit.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace styleerd {

namespace {

struct NamedUnit {
  const char* name;
  float metres;
};

constexpr NamedUnit kUnits[] = {{"m", 1.0f}, {"cm", 0.01f}, {"mm", 0.001f}, {"inch", 0.0254f}};

}  // namespace

Result<float> parse_length_unit(std::string_view text) {
  for (const NamedUnit& unit : kUnits) {
    if (text == unit.name) return unit.metres;
  }
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value) || value <= 0.0) {
    return Error{"unit '" + std::string(text) +
                 "' is not one of m, cm, mm, inch or a positive number of metres per unit"};
  }
  return static_cast<float>(value);
}

std::string length_unit_name(float metres_per_unit) {
  for (const NamedUnit& unit : kUnits) {
    if (metres_per_unit == unit.metres) return unit.name;
  }
  if (metres_per_unit == 0.0254f / 0.45f) return "CMU (0.0254/0.45 m)";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g m", metres_per_unit);
  return buffer;
}

}  // namespace styleerd
