#include "core/model/model_file.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"
#include "core/io/crc32.h"

namespace styleerd {

namespace {

using nlohmann::json;

// Largest metadata we accept (the real one is a few tens of KB); guards against reading a
// huge length from a corrupt header.
constexpr uint64_t kMaxMetadataBytes = 64ull << 20;

int index_of(const std::vector<std::string>& values, const std::string& value) {
  const auto it = std::find(values.begin(), values.end(), value);
  return it == values.end() ? -1 : static_cast<int>(it - values.begin());
}

// An integer from metadata: a JSON integer within int's range. nlohmann's get<int>() converts
// a float such as 4.07e25 with a cast that is undefined behaviour (UBSan, fuzz_model_file).
int to_int(const json& v, const std::string& what) {
  if (!v.is_number_integer()) throw std::runtime_error(what + " must be an integer");
  if (v.is_number_unsigned() ? v.get<uint64_t>() > static_cast<uint64_t>(INT_MAX)
                             : (v.get<int64_t>() < INT_MIN || v.get<int64_t>() > INT_MAX)) {
    throw std::runtime_error(what + " is out of range");
  }
  return static_cast<int>(v.get<int64_t>());
}

std::vector<int> to_ints(const json& v, const std::string& what) {
  if (!v.is_array()) throw std::runtime_error(what + " must be a list of integers");
  std::vector<int> out;
  out.reserve(v.size());
  for (const json& e : v) out.push_back(to_int(e, what));
  return out;
}

json to_json(const ModelFile& file) {
  json skeleton;
  skeleton["names"] = file.skeleton.names;
  skeleton["parents"] = file.skeleton.parents;
  json offsets = json::array();
  for (const glm::vec3& o : file.skeleton.rest_offsets) offsets.push_back({o.x, o.y, o.z});
  skeleton["rest_offsets_m"] = offsets;

  json network;
  network["latent_dim"] = file.network.latent_dim;
  network["encoder_hidden"] = file.network.encoder_hidden;
  network["lstm_hidden"] = file.network.lstm_hidden;
  network["neutral_layers"] = file.network.neutral_layers;
  network["style_layers"] = file.network.style_layers;
  network["decoder_hidden"] = file.network.decoder_hidden;
  network["learned_initial_states"] = file.network.learned_initial_states;

  json j;
  j["styles"] = file.styles;
  j["contents"] = file.contents;
  j["neutral_style"] = file.neutral_style;
  j["skeleton"] = skeleton;
  j["num_joints"] = file.layout.num_joints;
  j["frame_dim"] = file.layout.frame_dim();
  j["fps"] = file.fps;
  j["normalizer"] = {{"mean", file.normalizer.mean}, {"std", file.normalizer.std}};
  j["network"] = network;
  j["notes"] = file.notes;
  return j;
}

// Fills `file` from metadata; throws json exceptions on missing keys or wrong types.
void from_json(const json& j, ModelFile& file) {
  file.styles = j.at("styles").get<std::vector<std::string>>();
  file.contents = j.at("contents").get<std::vector<std::string>>();
  file.neutral_style = j.at("neutral_style").get<std::string>();
  const json& s = j.at("skeleton");
  const auto names = s.at("names").get<std::vector<std::string>>();
  const auto parents = to_ints(s.at("parents"), "skeleton parents");
  const auto offsets = s.at("rest_offsets_m").get<std::vector<std::vector<float>>>();
  if (parents.size() != names.size() || offsets.size() != names.size()) {
    throw std::runtime_error("skeleton names, parents and offsets differ in count");
  }
  file.skeleton = Skeleton{};
  for (size_t i = 0; i < names.size(); ++i) {
    if (offsets[i].size() != 3) throw std::runtime_error("a rest offset is not 3 numbers");
    const int parent = parents[i];
    if (parent >= static_cast<int>(i) || (parent < 0 && i != 0) || (i == 0 && parent != -1)) {
      throw std::runtime_error("skeleton joint " + std::to_string(i) + " has a bad parent");
    }
    file.skeleton.add_joint(names[i], parent, {offsets[i][0], offsets[i][1], offsets[i][2]});
  }
  file.layout.num_joints = to_int(j.at("num_joints"), "num_joints");
  if (to_int(j.at("frame_dim"), "frame_dim") != file.layout.frame_dim()) {
    throw std::runtime_error("frame_dim does not match the feature layout of " +
                             std::to_string(file.layout.num_joints) + " joints");
  }
  file.fps = j.at("fps").get<double>();
  file.normalizer.mean = j.at("normalizer").at("mean").get<std::vector<float>>();
  file.normalizer.std = j.at("normalizer").at("std").get<std::vector<float>>();
  const json& n = j.at("network");
  file.network.latent_dim = to_int(n.at("latent_dim"), "latent_dim");
  file.network.encoder_hidden = to_int(n.at("encoder_hidden"), "encoder_hidden");
  file.network.lstm_hidden = to_int(n.at("lstm_hidden"), "lstm_hidden");
  file.network.neutral_layers = to_int(n.at("neutral_layers"), "neutral_layers");
  file.network.style_layers = to_int(n.at("style_layers"), "style_layers");
  file.network.decoder_hidden = to_ints(n.at("decoder_hidden"), "decoder_hidden");
  file.network.learned_initial_states = n.at("learned_initial_states").get<bool>();
  file.notes = j.value("notes", std::string());
}

template <typename T>
void append_pod(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T read_pod(const std::string& bytes, size_t pos) {
  T value;
  std::memcpy(&value, bytes.data() + pos, sizeof(T));
  return value;
}

}  // namespace

int ModelFile::neutral_index() const { return index_of(styles, neutral_style); }
int ModelFile::style_index(const std::string& style) const { return index_of(styles, style); }
int ModelFile::content_index(const std::string& content) const {
  return index_of(contents, content);
}

std::string ModelFile::validate() const {
  if (format_version < kOldestModelFormatVersion || format_version > kModelFormatVersion) {
    return "format version " + std::to_string(format_version) + ", expected " +
           std::to_string(kOldestModelFormatVersion) + " to " + std::to_string(kModelFormatVersion);
  }
  if (styles.size() < 2) return "the style vocabulary needs at least 2 styles";
  if (contents.empty()) return "the content vocabulary is empty";
  if (!std::is_sorted(styles.begin(), styles.end()) ||
      std::adjacent_find(styles.begin(), styles.end()) != styles.end()) {
    return "the style vocabulary is not sorted and unique";
  }
  if (!std::is_sorted(contents.begin(), contents.end()) ||
      std::adjacent_find(contents.begin(), contents.end()) != contents.end()) {
    return "the content vocabulary is not sorted and unique";
  }
  if (neutral_index() < 0) return "the neutral style '" + neutral_style + "' is not a style";
  if (const std::string s = skeleton.validate(); !s.empty()) return "skeleton: " + s;
  if (skeleton.num_joints() != layout.num_joints) {
    return "the skeleton has " + std::to_string(skeleton.num_joints()) +
           " joints, the feature layout " + std::to_string(layout.num_joints);
  }
  if (normalizer.dim() != layout.frame_dim() || normalizer.std.size() != normalizer.mean.size()) {
    return "normalization statistics have " + std::to_string(normalizer.dim()) +
           " values, the layout needs " + std::to_string(layout.frame_dim());
  }
  for (size_t i = 0; i < normalizer.mean.size(); ++i) {
    if (!std::isfinite(normalizer.mean[i]) || !std::isfinite(normalizer.std[i]) ||
        normalizer.std[i] <= 0.0f) {
      return "normalization statistics are not finite and positive at " + std::to_string(i);
    }
  }
  if (!(fps > 0.0)) return "fps must be positive";
  const NetworkConfig& n = network;
  if (n.latent_dim <= 0 || n.encoder_hidden <= 0 || n.lstm_hidden <= 0 || n.neutral_layers <= 0 ||
      n.style_layers <= 0 || n.decoder_hidden.size() != 3 ||
      std::any_of(n.decoder_hidden.begin(), n.decoder_hidden.end(), [](int h) { return h <= 0; })) {
    return "network sizes are not positive (the decoder needs 3 hidden sizes)";
  }
  if (n.latent_dim > 4096 || n.encoder_hidden > 4096 || n.lstm_hidden > 4096 ||
      n.neutral_layers > 64 || n.style_layers > 64) {
    return "network sizes are implausibly large";
  }
  return "";
}

std::string serialize_model_file(const ModelFile& file) {
  const std::string metadata = to_json(file).dump();
  std::string out(kModelMagic, sizeof(kModelMagic));
  append_pod(out, kModelFormatVersion);
  append_pod(out, static_cast<uint64_t>(metadata.size()));
  out += metadata;
  append_pod(out, static_cast<uint64_t>(file.weights.size()));
  out += file.weights;
  append_pod(out, crc32(out));
  return out;
}

Result<ModelFile> parse_model_file(const std::string& bytes, const std::string& name) {
  const size_t header = sizeof(kModelMagic) + sizeof(uint32_t) + sizeof(uint64_t);
  if (bytes.size() < sizeof(kModelMagic) ||
      std::memcmp(bytes.data(), kModelMagic, sizeof(kModelMagic)) != 0) {
    return Error{name + ": not a StyleERD model file (no STYLEERD header)"};
  }
  if (bytes.size() < header) return Error{name + ": truncated model file (header)"};
  ModelFile file;
  file.format_version = read_pod<uint32_t>(bytes, sizeof(kModelMagic));
  if (file.format_version < kOldestModelFormatVersion ||
      file.format_version > kModelFormatVersion) {
    return Error{name + ": model format version " + std::to_string(file.format_version) +
                 ", this program reads versions " + std::to_string(kOldestModelFormatVersion) +
                 " to " + std::to_string(kModelFormatVersion)};
  }
  // Format 2 ends in a CRC-32 of everything before it; checked first, so a flipped byte
  // anywhere (lengths included) is reported as corruption.
  const size_t checksum_size = file.format_version >= 2 ? sizeof(uint32_t) : 0;
  if (checksum_size > 0) {
    if (bytes.size() < header + checksum_size) {
      return Error{name + ": truncated model file (header)"};
    }
    const size_t body = bytes.size() - checksum_size;
    const uint32_t stored = read_pod<uint32_t>(bytes, body);
    if (crc32(std::string_view(bytes).substr(0, body)) != stored) {
      return Error{name +
                   ": model file corrupt (its checksum does not match its contents; "
                   "the file was damaged or cut short)"};
    }
  }
  const size_t end = bytes.size() - checksum_size;
  const uint64_t metadata_size = read_pod<uint64_t>(bytes, header - sizeof(uint64_t));
  if (metadata_size > kMaxMetadataBytes || header + metadata_size + sizeof(uint64_t) > end) {
    return Error{name + ": truncated model file (metadata)"};
  }
  const size_t weights_at = header + metadata_size + sizeof(uint64_t);
  const uint64_t weights_size = read_pod<uint64_t>(bytes, weights_at - sizeof(uint64_t));
  if (weights_size > end - weights_at) {
    return Error{name + ": truncated model file (weights: " + std::to_string(end - weights_at) +
                 " of " + std::to_string(weights_size) + " bytes)"};
  }
  if (weights_size != end - weights_at) {
    return Error{name + ": unexpected bytes after the weights"};
  }
  try {
    const json j = json::parse(bytes.substr(header, metadata_size));
    from_json(j, file);
  } catch (const std::exception& e) {
    return Error{name + ": bad model metadata: " + e.what()};
  }
  if (const std::string problem = file.validate(); !problem.empty()) {
    return Error{name + ": " + problem};
  }
  file.weights = bytes.substr(weights_at, weights_size);
  return file;
}

Result<ModelFile> read_model_file(const std::string& path) {
  // read_file_bytes refuses a FIFO or device at once (an ifstream would wait on a FIFO).
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return Error{bytes.error()};
  return parse_model_file(*bytes, path);
}

Status write_model_file(const ModelFile& file, const std::string& path) {
  if (const std::string problem = file.validate(); !problem.empty()) {
    return Error{path + ": cannot write the model: " + problem};
  }
  return write_file_atomically(path, serialize_model_file(file));
}

}  // namespace styleerd
