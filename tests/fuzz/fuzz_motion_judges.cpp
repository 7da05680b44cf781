// The motion judges' file (core/judge/motion_judges_file.cpp): never a crash, every error names
// the file, and what it accepts writes back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/judge/motion_judges.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace styleerd;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  Result<MotionJudges> judges = MotionJudges::parse(bytes, "fuzz.txt");
  if (!judges) {
    if (judges.error().rfind("fuzz.txt:", 0) != 0) {
      fuzz::fail("message without the file: " + judges.error());
    }
    return 0;
  }
  const std::string text = judges->serialize();
  Result<MotionJudges> again = MotionJudges::parse(text, "again.txt");
  if (!again) fuzz::fail("its own text does not read back: " + again.error());
  if (again->serialize() != text) fuzz::fail("its own text reads back different");
  return 0;
}
