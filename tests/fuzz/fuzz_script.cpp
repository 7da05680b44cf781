// Editor scripts (app/studio/script.cpp): every line is checked before anything runs.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/studio/script.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace styleerd;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Result<std::vector<studio::ScriptCommand>> script = studio::parse_script(text, "fuzz.script");
  if (!script && script.error().rfind("fuzz.script", 0) != 0) {
    fuzz::fail("message without the file: " + script.error());
  }
  return 0;
}
