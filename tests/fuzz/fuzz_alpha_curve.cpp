// Alpha-curve text (StyleCurve::parse_keys, core/model/stylizer.h: one "time_seconds alpha"
// pair per line, '#' comments): what it accepts is a curve the stylizer can use (at least one
// key, finite values, strictly increasing times), and alpha_at stays between the keys' alphas.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/stylizer.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace styleerd;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Result<std::vector<AlphaKey>> keys = StyleCurve::parse_keys(text, "fuzz.curve");
  if (!keys) {
    if (keys.error().rfind("fuzz.curve", 0) != 0)
      fuzz::fail("message without the file: " + keys.error());
    return 0;
  }
  if (keys->empty()) fuzz::fail("accepted a curve without keys");
  float lo = keys->front().alpha, hi = lo;
  for (size_t i = 0; i < keys->size(); ++i) {
    const AlphaKey& k = (*keys)[i];
    if (!std::isfinite(k.time_seconds) || !std::isfinite(k.alpha)) fuzz::fail("a value not finite");
    if (i > 0 && !(k.time_seconds > (*keys)[i - 1].time_seconds))
      fuzz::fail("times not increasing");
    lo = std::min(lo, k.alpha);
    hi = std::max(hi, k.alpha);
  }
  StyleCurve curve;
  curve.keys = std::move(keys).value();
  // At each key its alpha; between two keys (the midpoint, computed without overflow) and
  // outside them, a value within the keys' range.
  const std::vector<AlphaKey>& k = curve.keys;
  const size_t n = std::min<size_t>(k.size(), 64);
  for (size_t i = 0; i < n; ++i) {
    if (curve.alpha_at(k[i].time_seconds) != k[i].alpha) fuzz::fail("alpha_at misses a key");
    const double t = i + 1 < k.size() ? 0.5 * k[i].time_seconds + 0.5 * k[i + 1].time_seconds
                                      : k[i].time_seconds + 1.0;
    const float alpha = curve.alpha_at(t);
    if (!(alpha >= lo && alpha <= hi))
      fuzz::fail("alpha_at(" + std::to_string(t) + ") = " + std::to_string(alpha) +
                 " is outside the keys' range");
  }
  if (curve.alpha_at(k.front().time_seconds - 1.0) != k.front().alpha)
    fuzz::fail("before the first key alpha_at is not held");
  return 0;
}
