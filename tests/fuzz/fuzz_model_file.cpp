// The model file's header, metadata JSON and weight table (core/model/model_file.cpp).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/model/model_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace styleerd;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  Result<ModelFile> file = parse_model_file(bytes, "fuzz.model");
  if (!file && file.error().rfind("fuzz.model", 0) != 0) {
    fuzz::fail("message without the file: " + file.error());
  }
  return 0;
}
