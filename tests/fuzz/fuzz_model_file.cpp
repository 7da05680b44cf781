// The model file's header, metadata JSON and checksum (core/model/model_file.cpp), and the
// weight table (core/model/model_weights.cpp): the input is also read as weight bytes alone,
// since random bytes rarely pass a model file's checksum.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/model/model_file.h"
#include "core/model/model_weights.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace styleerd;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  Result<ModelFile> file = parse_model_file(bytes, "fuzz.model");
  if (!file && file.error().rfind("fuzz.model", 0) != 0) {
    fuzz::fail("message without the file: " + file.error());
  }
  if (file) {
    Result<FastWeights> weights = fast_weights_from(*file, "fuzz.model");
    if (!weights && weights.error().rfind("fuzz.model", 0) != 0) {
      fuzz::fail("message without the file: " + weights.error());
    }
  }
  Result<std::vector<NamedTensor>> tensors = parse_weights(bytes, "fuzz.weights");
  if (!tensors && tensors.error().rfind("fuzz.weights", 0) != 0) {
    fuzz::fail("message without the file: " + tensors.error());
  }
  return 0;
}
