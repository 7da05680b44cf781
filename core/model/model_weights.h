// The generator's weights in a model file (ModelFile::weights), read and written without
// LibTorch, and laid out for the fast path (fast_generator.h).
//
// Byte format (little-endian): uint32 count, then per parameter: uint32 name length, the name,
// uint32 rank (at most 8), rank int64 sizes, then the float32 values in row-major order.
// The parameter names and shapes are those networks.h registers (torch's Linear [out, in]
// weight and [out] bias, LSTM weight_ih_lK [4H, in], weight_hh_lK [4H, H], bias_ih_lK and
// bias_hh_lK [4H], learned initial states h0 and c0 [states, layers, H]); this file spells
// them out once in generator_parameter_shapes(), and a LibTorch test checks that the torch
// generator registers exactly these.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model/fast_generator.h"
#include "core/model/model_file.h"
#include "core/motion/result.h"

namespace styleerd {

struct NamedTensor {
  std::string name;
  std::vector<int64_t> sizes;
  std::vector<float> values;  // row-major; empty in generator_parameter_shapes()

  int64_t numel() const;
};

// Parses weight bytes. Every size is bounded (rank 8, 2^24 per dimension, the values must be
// in the bytes) and every value must be finite; otherwise an Error that starts with `context`.
Result<std::vector<NamedTensor>> parse_weights(const std::string& bytes,
                                               const std::string& context);
std::string serialize_weights(const std::vector<NamedTensor>& tensors);

// The parameters of the generator a model file describes, in networks.h's registration
// order: names and sizes, no values.
std::vector<NamedTensor> generator_parameter_shapes(const ModelFile& file);

// The fast path's weights from a model file's metadata and weights: every parameter of
// generator_parameter_shapes() present once with its shape, nothing else. Errors name
// `context` (the file) and the parameter.
Result<FastWeights> fast_weights_from(const ModelFile& file, const std::string& context);

}  // namespace styleerd
