// The Style-ERD model file (`.model`): everything inference needs, in one file.
//
// Layout (little-endian):
//   8 bytes   magic "STYLEERD"
//   uint32    format version (kModelFormatVersion)
//   uint64    metadata length N, then N bytes of JSON metadata (vocabularies, skeleton,
//             layout, normalization statistics, network sizes, training notes)
//   uint64    weights length M, then M bytes: the generator's parameters (model_weights.h)
//   uint32    (format 2) CRC-32 (crc32.h) of every byte before it
// Reading checks magic, version, both lengths against the file size, the checksum (format 1
// files, written before it existed, have none and still load), and the metadata's
// consistency (vocabulary sizes, skeleton, statistics sizes) before the weights are used,
// so a wrong, truncated, corrupt or mismatched file is an Error naming the file and the
// problem. Torch-free; model_weights.h reads `weights` into the fast path's layout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model/features.h"
#include "core/motion/result.h"
#include "core/motion/skeleton.h"

namespace styleerd {

inline constexpr uint32_t kModelFormatVersion = 2;  // written; 1 and 2 are read
inline constexpr uint32_t kOldestModelFormatVersion = 1;
inline constexpr char kModelMagic[8] = {'S', 'T', 'Y', 'L', 'E', 'E', 'R', 'D'};

// Hyper-parameters of the generator (paper supplementary A).
struct NetworkConfig {
  int latent_dim = 32;
  int encoder_hidden = 64;
  int lstm_hidden = 32;  // equals latent_dim: branch outputs are summed with it
  int neutral_layers = 6;
  int style_layers = 4;
  std::vector<int> decoder_hidden = {58, 86, 128};
  bool learned_initial_states = true;
};

struct ModelFile {
  uint32_t format_version = kModelFormatVersion;  // as read; writing gives the current one
  std::vector<std::string> styles;                // sorted vocabulary; one-hot order
  std::vector<std::string> contents;              // sorted vocabulary; one-hot order
  std::string neutral_style = "normal";
  Skeleton skeleton;  // the model skeleton: names, parents, rest offsets (metres)
  FeatureLayout layout;
  double fps = 30.0;
  Normalizer normalizer;  // over frame_dim values
  NetworkConfig network;
  std::string notes;    // free text: how it was trained
  std::string weights;  // the generator's parameters, opaque here (see networks.h)

  int neutral_index() const;  // index of neutral_style in styles, -1 if absent
  int style_index(const std::string& style) const;      // -1 if absent
  int content_index(const std::string& content) const;  // -1 if absent
  // An empty string when the fields agree with each other, otherwise what is wrong.
  std::string validate() const;
};

Result<ModelFile> read_model_file(const std::string& path);
// Parses the bytes of a model file; `name` is used in error messages.
Result<ModelFile> parse_model_file(const std::string& bytes, const std::string& name);
// Serializes in the current format (validate() must pass) and writes atomically.
Status write_model_file(const ModelFile& file, const std::string& path);
std::string serialize_model_file(const ModelFile& file);

}  // namespace styleerd
