#include "core/model/model_weights.h"

#include <cmath>
#include <cstring>
#include <map>

namespace styleerd {

namespace {

constexpr uint32_t kMaxRank = 8;
constexpr int64_t kMaxDimension = int64_t{1} << 24;
constexpr uint32_t kMaxNameBytes = 4096;

template <typename T>
void append_pod(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// Reads from a byte string with bounds checks; any overrun sets `failed`.
struct ByteReader {
  const std::string& bytes;
  size_t pos = 0;
  bool failed = false;

  template <typename T>
  T pod() {
    T value{};
    if (failed || bytes.size() - pos < sizeof(T)) {
      failed = true;
      return value;
    }
    std::memcpy(&value, bytes.data() + pos, sizeof(T));
    pos += sizeof(T);
    return value;
  }
  bool read(void* dst, size_t n) {
    if (failed || bytes.size() - pos < n) {
      failed = true;
      return false;
    }
    // A tensor with a zero dimension has no values, and its empty vector's data() may be
    // null, which memcpy must not get even for 0 bytes (UBSan, fuzz_model_file).
    if (n == 0) return true;
    std::memcpy(dst, bytes.data() + pos, n);
    pos += n;
    return true;
  }
};

std::string shape_text(const std::vector<int64_t>& sizes) {
  std::string s = "[";
  for (size_t i = 0; i < sizes.size(); ++i) s += (i ? ", " : "") + std::to_string(sizes[i]);
  return s + "]";
}

// Linear `in` -> `out` (torch layout) as DenseWeights (transposed).
DenseWeights dense_from(const NamedTensor& weight, const NamedTensor& bias) {
  DenseWeights d;
  d.out = static_cast<int>(weight.sizes[0]);
  d.in = static_cast<int>(weight.sizes[1]);
  d.w.resize(static_cast<size_t>(d.in) * d.out);
  for (int o = 0; o < d.out; ++o) {
    for (int i = 0; i < d.in; ++i) {
      d.w[static_cast<size_t>(i) * d.out + o] = weight.values[static_cast<size_t>(o) * d.in + i];
    }
  }
  d.b = bias.values;
  return d;
}

void add_linear(std::vector<NamedTensor>& out, const std::string& prefix, int in, int out_dim) {
  out.push_back({prefix + ".weight", {out_dim, in}, {}});
  out.push_back({prefix + ".bias", {out_dim}, {}});
}

void add_branch(std::vector<NamedTensor>& out, const std::string& prefix, int in, int hidden,
                int layers, int states, bool learned) {
  if (learned) {
    out.push_back({prefix + ".h0", {states, layers, hidden}, {}});
    out.push_back({prefix + ".c0", {states, layers, hidden}, {}});
  }
  for (int l = 0; l < layers; ++l) {
    const std::string k = std::to_string(l);
    out.push_back({prefix + ".lstm.weight_ih_l" + k, {4 * hidden, l == 0 ? in : hidden}, {}});
    out.push_back({prefix + ".lstm.weight_hh_l" + k, {4 * hidden, hidden}, {}});
    out.push_back({prefix + ".lstm.bias_ih_l" + k, {4 * hidden}, {}});
    out.push_back({prefix + ".lstm.bias_hh_l" + k, {4 * hidden}, {}});
  }
}

}  // namespace

int64_t NamedTensor::numel() const {
  int64_t n = 1;
  for (int64_t s : sizes) n *= s;
  return n;
}

Result<std::vector<NamedTensor>> parse_weights(const std::string& bytes,
                                               const std::string& context) {
  const std::string corrupt = context + ": weights are truncated or corrupt";
  ByteReader in{bytes};
  const uint32_t count = in.pod<uint32_t>();
  if (in.failed) return Error{context + ": weights are truncated"};
  // Each parameter takes at least 8 bytes: a count beyond that is corrupt, not a big model.
  if (count > bytes.size() / 8) return Error{corrupt};
  std::vector<NamedTensor> tensors;
  tensors.reserve(count);
  for (uint32_t i = 0; i < count; ++i) {
    NamedTensor t;
    const uint32_t name_len = in.pod<uint32_t>();
    if (in.failed || name_len > kMaxNameBytes) return Error{corrupt};
    t.name.resize(name_len);
    if (!in.read(t.name.data(), name_len)) return Error{corrupt};
    const uint32_t rank = in.pod<uint32_t>();
    if (in.failed || rank > kMaxRank) return Error{corrupt};
    t.sizes.resize(rank);
    // Bounded dimensions and a running bound on the product keep numel exact and small.
    int64_t numel = 1;
    for (uint32_t d = 0; d < rank; ++d) {
      t.sizes[d] = in.pod<int64_t>();
      if (in.failed || t.sizes[d] < 0 || t.sizes[d] > kMaxDimension) return Error{corrupt};
      numel *= t.sizes[d];
      if (numel > kMaxDimension) return Error{corrupt};
    }
    t.values.resize(static_cast<size_t>(numel));
    if (!in.read(t.values.data(), t.values.size() * sizeof(float))) {
      return Error{context + ": weights are truncated in parameter '" + t.name + "'"};
    }
    for (float v : t.values) {
      if (!std::isfinite(v)) {
        return Error{context + ": parameter '" + t.name + "' holds non-finite values"};
      }
    }
    tensors.push_back(std::move(t));
  }
  if (in.pos != bytes.size()) return Error{context + ": unexpected bytes after the weights"};
  return tensors;
}

std::string serialize_weights(const std::vector<NamedTensor>& tensors) {
  std::string out;
  append_pod(out, static_cast<uint32_t>(tensors.size()));
  for (const NamedTensor& t : tensors) {
    append_pod(out, static_cast<uint32_t>(t.name.size()));
    out += t.name;
    append_pod(out, static_cast<uint32_t>(t.sizes.size()));
    for (int64_t d : t.sizes) append_pod(out, d);
    out.append(reinterpret_cast<const char*>(t.values.data()), t.values.size() * sizeof(float));
  }
  return out;
}

std::vector<NamedTensor> generator_parameter_shapes(const ModelFile& file) {
  const NetworkConfig& n = file.network;
  const int num_styles = static_cast<int>(file.styles.size());
  const int num_contents = static_cast<int>(file.contents.size());
  std::vector<NamedTensor> out;
  add_linear(out, "encoder.fc1", file.layout.frame_dim() + num_styles + num_contents,
             n.encoder_hidden);
  add_linear(out, "encoder.fc2", n.encoder_hidden, n.latent_dim);
  add_branch(out, "neutral_branch", n.latent_dim, n.lstm_hidden, n.neutral_layers, num_contents,
             n.learned_initial_states);
  for (int b = 0; b + 1 < num_styles; ++b) {
    add_branch(out, "style_branches." + std::to_string(b), n.latent_dim, n.lstm_hidden,
               n.style_layers, 1, n.learned_initial_states);
  }
  const std::vector<int>& h = n.decoder_hidden;
  add_linear(out, "decoder.fc1", n.latent_dim + num_styles, h.at(0));
  add_linear(out, "decoder.fc2", h.at(0), h.at(1));
  add_linear(out, "decoder.fc3", h.at(1), h.at(2));
  add_linear(out, "decoder.fc4", h.at(2), 7 * file.layout.num_joints);
  return out;
}

Result<FastWeights> fast_weights_from(const ModelFile& file, const std::string& context) {
  if (const std::string problem = file.validate(); !problem.empty()) {
    return Error{context + ": " + problem};
  }
  if (file.network.lstm_hidden != file.network.latent_dim) {
    return Error{context + ": the LSTM hidden size must equal the latent size"};
  }
  Result<std::vector<NamedTensor>> parsed = parse_weights(file.weights, context);
  if (!parsed) return Error{parsed.error()};
  std::map<std::string, const NamedTensor*> by_name;
  for (const NamedTensor& t : *parsed) {
    if (!by_name.emplace(t.name, &t).second) {
      return Error{context + ": parameter '" + t.name + "' appears twice"};
    }
  }
  const std::vector<NamedTensor> expected = generator_parameter_shapes(file);
  if (parsed->size() != expected.size()) {
    return Error{context + ": weights hold " + std::to_string(parsed->size()) +
                 " parameters, the network " + std::to_string(expected.size())};
  }
  for (const NamedTensor& e : expected) {
    const auto it = by_name.find(e.name);
    if (it == by_name.end()) return Error{context + ": parameter '" + e.name + "' is missing"};
    if (it->second->sizes != e.sizes) {
      return Error{context + ": parameter '" + e.name + "' has shape " +
                   shape_text(it->second->sizes) + ", the network expects " + shape_text(e.sizes)};
    }
  }
  auto get = [&](const std::string& name) -> const NamedTensor& { return *by_name.at(name); };
  auto linear = [&](const std::string& prefix) {
    return dense_from(get(prefix + ".weight"), get(prefix + ".bias"));
  };
  auto branch = [&](const std::string& prefix, int layers) {
    BranchWeights b;
    for (int l = 0; l < layers; ++l) {
      const std::string k = std::to_string(l);
      const NamedTensor& wih = get(prefix + ".lstm.weight_ih_l" + k);
      const NamedTensor& whh = get(prefix + ".lstm.weight_hh_l" + k);
      const NamedTensor& bih = get(prefix + ".lstm.bias_ih_l" + k);
      const NamedTensor& bhh = get(prefix + ".lstm.bias_hh_l" + k);
      LstmWeights layer;
      layer.hidden = static_cast<int>(whh.sizes[1]);
      layer.in = static_cast<int>(wih.sizes[1]);
      const int G = 4 * layer.hidden;
      // One transposed matrix over [x, h]: w[i * 4H + g].
      layer.w.resize(static_cast<size_t>(layer.in + layer.hidden) * G);
      for (int g = 0; g < G; ++g) {
        for (int i = 0; i < layer.in; ++i) {
          layer.w[static_cast<size_t>(i) * G + g] =
              wih.values[static_cast<size_t>(g) * layer.in + i];
        }
        for (int i = 0; i < layer.hidden; ++i) {
          layer.w[static_cast<size_t>(layer.in + i) * G + g] =
              whh.values[static_cast<size_t>(g) * layer.hidden + i];
        }
      }
      layer.b.resize(G);
      for (int g = 0; g < G; ++g) layer.b[g] = bih.values[g] + bhh.values[g];
      b.layers.push_back(std::move(layer));
    }
    if (by_name.count(prefix + ".h0")) {
      const NamedTensor& h0 = get(prefix + ".h0");
      b.num_initial_states = static_cast<int>(h0.sizes[0]);
      b.h0 = h0.values;
      b.c0 = get(prefix + ".c0").values;
    }
    return b;
  };

  FastWeights w;
  w.frame_dim = file.layout.frame_dim();
  w.num_styles = static_cast<int>(file.styles.size());
  w.num_contents = static_cast<int>(file.contents.size());
  w.num_joints = file.layout.num_joints;
  w.latent = file.network.latent_dim;
  w.encoder1 = linear("encoder.fc1");
  w.encoder2 = linear("encoder.fc2");
  w.neutral = branch("neutral_branch", file.network.neutral_layers);
  for (int b = 0; b + 1 < w.num_styles; ++b) {
    w.styles.push_back(branch("style_branches." + std::to_string(b), file.network.style_layers));
  }
  w.decoder1 = linear("decoder.fc1");
  w.decoder2 = linear("decoder.fc2");
  w.decoder3 = linear("decoder.fc3");
  w.decoder4 = linear("decoder.fc4");
  // The decoder's rotation statistics are the normalizer's first 4J values (networks.h).
  const int J = file.layout.num_joints;
  w.rotation_mean.assign(file.normalizer.mean.begin(), file.normalizer.mean.begin() + 4 * J);
  w.rotation_std.assign(file.normalizer.std.begin(), file.normalizer.std.begin() + 4 * J);
  return w;
}

}  // namespace styleerd
