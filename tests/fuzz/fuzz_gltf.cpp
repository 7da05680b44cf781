// glTF/GLB reader, and the round trip through GltfWriter (issue 16, item 7). The input is
// written to a scratch file (.glb when it starts like one) because the reader takes a path
// and resolves external files beside it. Whatever it reads, GltfWriter writes and the reader
// reads back as the same clip within tolerance (tests/core/io/round_trip.h), or the writer
// refuses it with a message.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/gltf/gltf_reader.h"
#include "core/io/gltf/gltf_writer.h"
#include "tests/core/io/round_trip.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace styleerd;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const bool binary = bytes.substr(0, 4) == "glTF";
  const std::string path = fuzz::scratch(binary ? "in.glb" : "in.gltf");
  fuzz::write_scratch(path, bytes);
  if (Result<std::vector<std::string>> names = GltfReader::animation_names(path); !names) {
    if (names.error().rfind(path, 0) != 0) fuzz::fail("message without the file: " + names.error());
  }
  Result<Clip> clip = GltfReader::read_file(path);
  if (!clip) {
    if (clip.error().rfind(path, 0) != 0) fuzz::fail("message without the file: " + clip.error());
    return 0;
  }
  const std::string out = fuzz::scratch("out.glb");
  if (Status written = GltfWriter::write_file(*clip, out); !written) {
    // Refused with a message that names a file: allowed.
    if (written.error().find(path) == std::string::npos &&
        written.error().find(out) == std::string::npos)
      fuzz::fail("GltfWriter refused without naming a file: " + written.error());
    return 0;
  }
  ReadOptions same_rate;
  same_rate.sample_fps = clip->fps;
  Result<Clip> again = GltfReader::read_file(out, same_rate);
  if (!again) fuzz::fail("the written GLB does not read back: " + again.error());
  if (const std::string d = test::round_trip_difference(*clip, *again); !d.empty())
    fuzz::fail("glTF round trip: " + d);
  return 0;
}
