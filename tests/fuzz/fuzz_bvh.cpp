// BVH reader, and the round trip: whatever it reads, BvhWriter writes and the reader reads
// back as the same clip within tolerance (tests/core/io/round_trip.h; issue 16, item 7), or
// BvhWriter refuses it with a message.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/bvh_reader.h"
#include "core/io/bvh_writer.h"
#include "tests/core/io/round_trip.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace styleerd;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Result<Clip> clip = BvhReader::read_string(text, "fuzz.bvh");
  if (!clip) {
    if (clip.error().rfind("fuzz.bvh", 0) != 0)
      fuzz::fail("message without the file: " + clip.error());
    return 0;
  }
  Result<std::string> written = BvhWriter::write_string(*clip);
  if (!written) {  // refused before writing, with a message: allowed
    if (written.error().empty()) fuzz::fail("BvhWriter refused without a message");
    return 0;
  }
  ReadOptions same_unit;
  same_unit.metres_per_unit = clip->source.metres_per_unit;
  Result<Clip> again = BvhReader::read_string(*written, "written.bvh", same_unit);
  if (!again) fuzz::fail("the written BVH does not read back: " + again.error());
  if (const std::string d = test::round_trip_difference(*clip, *again); !d.empty())
    fuzz::fail("BVH round trip: " + d);
  return 0;
}
