// Joint-map JSON ({"joints": {"<model joint>": "<source joint>"}}, core/io/joint_map_file.h),
// and its round trip: the map written by joint_map_to_json reads back equal.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/io/joint_map_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace styleerd;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Result<JointMap> map = parse_joint_map(text, "fuzz.json");
  if (!map) {
    if (map.error().rfind("fuzz.json", 0) != 0)
      fuzz::fail("message without the file: " + map.error());
    return 0;
  }
  Result<JointMap> again = parse_joint_map(joint_map_to_json(*map), "written.json");
  if (!again) fuzz::fail("the written joint map does not read back: " + again.error());
  if (again->model_to_source != map->model_to_source) fuzz::fail("the joint map changed");
  return 0;
}
