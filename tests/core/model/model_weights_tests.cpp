#include "core/model/model_weights.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "tests/core/model/network_fixture.h"

namespace styleerd {
namespace {

template <typename T>
void append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

// One parameter's bytes with the given header fields and `values` floats.
std::string one_tensor(const std::string& name, std::vector<int64_t> sizes, size_t values,
                       float value = 0.5f) {
  std::string out;
  append(out, uint32_t{1});
  append(out, static_cast<uint32_t>(name.size()));
  out += name;
  append(out, static_cast<uint32_t>(sizes.size()));
  for (int64_t s : sizes) append(out, s);
  for (size_t i = 0; i < values; ++i) append(out, value);
  return out;
}

TEST_CASE("Weights: serialize then parse gives the same tensors") {
  std::vector<NamedTensor> tensors = {
      {"a.weight", {2, 3}, {1, 2, 3, 4, 5, 6}}, {"a.bias", {2}, {-1, 1}}, {"scalar", {}, {7}}};
  Result<std::vector<NamedTensor>> back = parse_weights(serialize_weights(tensors), "w");
  REQUIRE(back.ok());
  REQUIRE(back->size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK((*back)[i].name == tensors[i].name);
    CHECK((*back)[i].sizes == tensors[i].sizes);
    CHECK((*back)[i].values == tensors[i].values);
  }
}

TEST_CASE("Weights: malformed bytes are errors naming the file, never a crash") {
  CHECK_THAT(parse_weights("", "m.model").error(),
             Catch::Contains("m.model") && Catch::Contains("truncated"));
  // Rank above 8, a negative size, a dimension of 2^25, a product past 2^24.
  for (const std::vector<int64_t>& sizes :
       {std::vector<int64_t>(9, 1), std::vector<int64_t>{-1}, std::vector<int64_t>{1 << 25},
        std::vector<int64_t>{1 << 13, 1 << 13}, std::vector<int64_t>(8, 1 << 23)}) {
    INFO("rank " << sizes.size());
    Result<std::vector<NamedTensor>> r = parse_weights(one_tensor("x", sizes, 0), "m.model");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("m.model") && Catch::Contains("corrupt"));
  }
  // Fewer values than the sizes say.
  Result<std::vector<NamedTensor>> short_values = parse_weights(one_tensor("x", {4}, 3), "m.model");
  REQUIRE_FALSE(short_values.ok());
  CHECK_THAT(short_values.error(), Catch::Contains("truncated in parameter 'x'"));
  // Not finite.
  Result<std::vector<NamedTensor>> nan =
      parse_weights(one_tensor("x", {2}, 2, std::numeric_limits<float>::quiet_NaN()), "m.model");
  REQUIRE_FALSE(nan.ok());
  CHECK_THAT(nan.error(), Catch::Contains("non-finite"));
  // A count far beyond what the bytes can hold, and trailing bytes.
  std::string huge_count = one_tensor("x", {1}, 1);
  const uint32_t many = 0xFFFFFFF0u;
  std::memcpy(huge_count.data(), &many, 4);
  CHECK_FALSE(parse_weights(huge_count, "m.model").ok());
  CHECK_THAT(parse_weights(one_tensor("x", {1}, 1) + "z", "m.model").error(),
             Catch::Contains("unexpected bytes"));
}

// Found by fuzz_model_file (UBSan: memcpy from a null pointer): a tensor with a zero
// dimension holds no values; it reads as an empty tensor.
TEST_CASE("Weights: a tensor with a zero dimension reads as an empty one") {
  Result<std::vector<NamedTensor>> r = parse_weights(one_tensor("empty", {0, 3}, 0), "m.model");
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->size() == 1);
  CHECK((*r)[0].name == "empty");
  CHECK((*r)[0].sizes == std::vector<int64_t>{0, 3});
  CHECK((*r)[0].values.empty());
}

TEST_CASE("Weights: the fast layout needs every parameter once with its shape") {
  ModelFile file = test::model_file_fixture();
  const std::vector<NamedTensor> shapes = generator_parameter_shapes(file);
  file.weights = test::random_weights(file, 3);
  Result<FastWeights> ok = fast_weights_from(file, "ok.model");
  REQUIRE(ok.ok());
  CHECK(ok->styles.size() == 2);
  CHECK(ok->neutral.layers.size() == static_cast<size_t>(file.network.neutral_layers));
  CHECK(ok->neutral.num_initial_states == 2);
  CHECK(ok->encoder1.in == file.layout.frame_dim() + 3 + 2);

  // The layout is the torch one transposed: encoder fc1 weight [out, in] -> w[i * out + o].
  Result<std::vector<NamedTensor>> parsed = parse_weights(file.weights, "ok.model");
  REQUIRE(parsed.ok());
  const NamedTensor& fc1 = (*parsed)[0];
  REQUIRE(fc1.name == "encoder.fc1.weight");
  const int in = static_cast<int>(fc1.sizes[1]), out = static_cast<int>(fc1.sizes[0]);
  CHECK(ok->encoder1.w[static_cast<size_t>(5) * out + 3] ==
        fc1.values[static_cast<size_t>(3) * in + 5]);

  std::vector<NamedTensor> tensors = *parsed;
  auto check_rejected = [&](std::vector<NamedTensor> t, const std::string& expected) {
    ModelFile bad = file;
    bad.weights = serialize_weights(t);
    Result<FastWeights> r = fast_weights_from(bad, "bad.model");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("bad.model") && Catch::Contains(expected));
  };
  std::vector<NamedTensor> missing = tensors;
  missing.pop_back();
  check_rejected(missing, "parameters");
  std::vector<NamedTensor> renamed = tensors;
  renamed.back().name = "decoder.fc9.bias";
  check_rejected(renamed, "decoder.fc4.bias' is missing");
  std::vector<NamedTensor> twice = tensors;
  twice.back() = twice.front();
  check_rejected(twice, "appears twice");
  std::vector<NamedTensor> reshaped = tensors;
  reshaped[1].sizes = {reshaped[1].sizes[0] / 2, 2};
  check_rejected(reshaped, "has shape");
}

}  // namespace
}  // namespace styleerd
