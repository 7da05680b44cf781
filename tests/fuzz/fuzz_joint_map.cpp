// Joint-map JSON ({"joints": {"<model joint>": "<source joint>"}}), and its round trip.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/motion/retarget.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace styleerd;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Result<JointMap> map = JointMap::parse(text, "fuzz.json");
  if (!map) {
    if (map.error().rfind("fuzz.json", 0) != 0)
      fuzz::fail("message without the file: " + map.error());
    return 0;
  }
  Result<JointMap> again = JointMap::parse(map->to_json(), "written.json");
  if (!again) fuzz::fail("the written joint map does not read back: " + again.error());
  if (again->model_to_source != map->model_to_source) fuzz::fail("the joint map changed");
  return 0;
}
