// Model files for network and stylizer tests, made without LibTorch: the fixture skeleton,
// three styles (one neutral), two contents, and weights drawn at random for every parameter
// generator_parameter_shapes() lists (the range torch's default initialization uses; learned
// initial states drawn too, so they matter).
#pragma once

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "core/model/features.h"
#include "core/model/model_file.h"
#include "core/model/model_weights.h"
#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

namespace styleerd::test {

// Metadata only (no weights): identity normalization statistics.
inline ModelFile model_file_fixture(bool learned_initial_states = true) {
  ModelFile file;
  file.styles = {"angry", "normal", "proud"};
  file.contents = {"run", "walk"};
  file.neutral_style = "normal";
  file.skeleton = model_skeleton_fixture();
  file.layout.num_joints = file.skeleton.num_joints();
  file.normalizer.mean.assign(file.layout.frame_dim(), 0.0f);
  file.normalizer.std.assign(file.layout.frame_dim(), 1.0f);
  file.network.learned_initial_states = learned_initial_states;
  file.notes = "test fixture";
  return file;
}

// Weight bytes for `file`: Linear and LSTM values uniform in +-1/sqrt(fan in), initial
// states in +-0.5.
inline std::string random_weights(const ModelFile& file, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<NamedTensor> tensors = generator_parameter_shapes(file);
  // torch's default: a Linear layer's values in +-1/sqrt(its input size), an LSTM's in
  // +-1/sqrt(its hidden size).
  auto linear_fan_in = [&](const std::string& prefix) {
    for (const NamedTensor& w : tensors) {
      if (w.name == prefix + ".weight") return static_cast<float>(w.sizes[1]);
    }
    return 1.0f;
  };
  for (NamedTensor& t : tensors) {
    const bool state = t.name.ends_with(".h0") || t.name.ends_with(".c0");
    const bool lstm = t.name.find(".lstm.") != std::string::npos;
    const std::string prefix = t.name.substr(0, t.name.rfind('.'));
    const float bound = state  ? 0.5f
                        : lstm ? 1.0f / std::sqrt(static_cast<float>(file.network.lstm_hidden))
                               : 1.0f / std::sqrt(linear_fan_in(prefix));
    std::uniform_real_distribution<float> u(-bound, bound);
    t.values.resize(static_cast<size_t>(t.numel()));
    for (float& v : t.values) v = u(rng);
  }
  return serialize_weights(tensors);
}

// The small model the stylizer tests share (vocabularies elderly/normal/proud and walk/wave,
// statistics of the fixture walk), written once per test program.
// Every test process writes the same bytes (fixed seed) into one folder per checkout. Not
// temp_dir, which empties the folder: with CTest running two test processes at once, one
// process emptied it while the other was loading the model (seen under ASan as a failed
// load). Each process writes its own temporary file and renames it over the model, so a
// reader always finds a whole file.
inline std::string tiny_model_path() {
  static const std::string path = [] {
    namespace fs = std::filesystem;
    const size_t checkout = std::hash<std::string>{}(source_dir().string()) % 1000000;
    const fs::path dir = fs::temp_directory_path() /
                         ("styleerd-test-" + std::to_string(checkout) + "-stylizer-model");
    fs::create_directories(dir);
    ModelFile file;
    file.styles = {"elderly", "normal", "proud"};
    file.contents = {"walk", "wave"};
    file.neutral_style = "normal";
    file.skeleton = model_skeleton_fixture();
    file.layout.num_joints = file.skeleton.num_joints();
    file.fps = 30.0;
    Result<ClipFeatures> f = extract_features(walking_fixture(90));
    REQUIRE(f.ok());
    file.normalizer = Normalizer::fit(f->frames, file.layout.frame_dim());
    file.notes = "random weights for stylizer tests";
    file.weights = random_weights(file, 7);
    const std::string out = (dir / "tiny.model").string();
    const std::string mine = (dir / ("tiny-" + std::to_string(::getpid()) + ".model")).string();
    REQUIRE(write_model_file(file, mine).ok());
    fs::rename(mine, out);
    return out;
  }();
  return path;
}

}  // namespace styleerd::test
