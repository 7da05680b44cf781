#include "core/model/model_file.h"

#include <catch2/catch.hpp>

#include <fstream>

#include "core/io/atomic_file.h"
#include "core/model/networks.h"
#include "tests/core/model/network_fixture.h"
#include "tests/test_paths.h"

namespace styleerd {
namespace {

std::string saved_model_bytes() {
  torch::manual_seed(7);
  const ModelFile file = test::model_file_fixture();
  StyleErd net(file);
  ModelFile with_weights = file;
  with_weights.weights = save_generator_weights(net);
  return serialize_model_file(with_weights);
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

TEST_CASE("Model file: missing, non-model and truncated files are clear errors") {
  const auto dir = test::temp_dir("model-file-bad");
  Result<ModelFile> missing = read_model_file((dir / "none.model").string());
  REQUIRE_FALSE(missing.ok());
  CHECK_THAT(missing.error(), Catch::Contains("none.model") && Catch::Contains("cannot open"));

  const std::string bvh = (dir / "walk.model").string();
  write_bytes(bvh, "HIERARCHY\nROOT Hips\n{\n");
  Result<ModelFile> not_model = read_model_file(bvh);
  REQUIRE_FALSE(not_model.ok());
  CHECK_THAT(not_model.error(), Catch::Contains("walk.model") && Catch::Contains("not a StyleERD"));

  const std::string bytes = saved_model_bytes();
  // Cut at many places: inside the header, the metadata and the weights.
  for (size_t cut :
       {size_t{4}, size_t{10}, size_t{20}, size_t{200}, bytes.size() / 2, bytes.size() - 1}) {
    INFO("cut at " << cut << " of " << bytes.size());
    Result<ModelFile> truncated = parse_model_file(bytes.substr(0, cut), "cut.model");
    REQUIRE_FALSE(truncated.ok());
    CHECK_THAT(truncated.error(), Catch::Contains("cut.model"));
  }
  Result<ModelFile> trailing = parse_model_file(bytes + "xx", "long.model");
  REQUIRE_FALSE(trailing.ok());
  CHECK_THAT(trailing.error(), Catch::Contains("unexpected bytes"));
}

TEST_CASE("Model file: wrong version and inconsistent metadata are rejected") {
  std::string bytes = saved_model_bytes();
  std::string wrong_version = bytes;
  const uint32_t version = 99;
  std::memcpy(wrong_version.data() + 8, &version, sizeof(version));
  Result<ModelFile> v = parse_model_file(wrong_version, "v99.model");
  REQUIRE_FALSE(v.ok());
  CHECK_THAT(v.error(), Catch::Contains("version 99"));

  ModelFile bad = test::model_file_fixture();
  bad.normalizer.mean.pop_back();
  CHECK_THAT(bad.validate(), Catch::Contains("normalization"));
  const auto dir = test::temp_dir("model-file-meta");
  Status written = write_model_file(bad, (dir / "bad.model").string());
  REQUIRE_FALSE(written.ok());
  CHECK_FALSE(std::filesystem::exists(dir / "bad.model"));

  bad = test::model_file_fixture();
  bad.neutral_style = "calm";
  CHECK_THAT(bad.validate(), Catch::Contains("calm"));
  bad = test::model_file_fixture();
  bad.styles = {"proud", "normal"};
  CHECK_THAT(bad.validate(), Catch::Contains("sorted"));

  // Corrupt JSON inside an otherwise well-formed file.
  std::string corrupt = bytes;
  const size_t brace = corrupt.find('{');
  REQUIRE(brace != std::string::npos);
  corrupt[brace] = '#';
  Result<ModelFile> c = parse_model_file(corrupt, "corrupt.model");
  REQUIRE_FALSE(c.ok());
  CHECK_THAT(c.error(), Catch::Contains("metadata"));
}

TEST_CASE("Model file: weights that do not match the network are rejected") {
  torch::manual_seed(8);
  ModelFile file = test::model_file_fixture();
  StyleErd small(file);
  ModelFile other = file;
  other.network.style_layers = 2;  // the stored network has fewer layers
  StyleErd different(other);
  const std::string weights = save_generator_weights(different);
  Status loaded = load_generator_weights(small, weights, "mismatch.model");
  REQUIRE_FALSE(loaded.ok());
  CHECK_THAT(loaded.error(), Catch::Contains("mismatch.model"));

  const std::string good = save_generator_weights(small);
  Status cut = load_generator_weights(small, good.substr(0, good.size() - 3), "cut.model");
  REQUIRE_FALSE(cut.ok());
  CHECK_THAT(cut.error(), Catch::Contains("truncated"));

  // A model file whose metadata and weights disagree fails in load_model, not later.
  const auto dir = test::temp_dir("model-file-mismatch");
  other.weights = weights;
  ModelFile lying = file;
  lying.weights = weights;
  REQUIRE(write_model_file(lying, (dir / "lying.model").string()).ok());
  Result<LoadedModel> model = load_model((dir / "lying.model").string());
  REQUIRE_FALSE(model.ok());
  CHECK_THAT(model.error(), Catch::Contains("lying.model") && Catch::Contains("parameter"));
}

TEST_CASE("Model file: save then load gives identical metadata and outputs") {
  torch::manual_seed(9);
  ModelFile file = test::model_file_fixture();
  file.normalizer.mean[5] = 0.25f;
  file.normalizer.std[7] = 2.5f;
  StyleErd net(file);
  const auto dir = test::temp_dir("model-file-roundtrip");
  const std::string path = (dir / "m.model").string();
  REQUIRE(save_model(file, net, path).ok());

  Result<LoadedModel> loaded = load_model(path);
  REQUIRE(loaded.ok());
  const ModelFile& back = loaded->file;
  CHECK(back.styles == file.styles);
  CHECK(back.contents == file.contents);
  CHECK(back.neutral_style == file.neutral_style);
  CHECK(back.skeleton.names == file.skeleton.names);
  CHECK(back.skeleton.parents == file.skeleton.parents);
  CHECK(back.skeleton.rest_offsets[3] == file.skeleton.rest_offsets[3]);
  CHECK(back.normalizer.mean == file.normalizer.mean);
  CHECK(back.normalizer.std == file.normalizer.std);
  CHECK(back.layout.frame_dim() == file.layout.frame_dim());
  CHECK(back.notes == "test fixture");

  net->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({2, 9, file.layout.frame_dim()});
  const torch::Tensor s = torch::one_hot(torch::tensor({0, 1}), 3).to(torch::kFloat32);
  const torch::Tensor c = torch::one_hot(torch::tensor({1, 0}), 2).to(torch::kFloat32);
  const torch::Tensor w = torch::tensor({{0.0f, 0.4f, 0.6f}, {1.0f, 0.0f, 0.0f}});
  const GeneratorOutput a = net(x, s, c, w);
  const GeneratorOutput b = loaded->generator(x, s, c, w);
  CHECK(torch::equal(a.rotations, b.rotations));
  CHECK(torch::equal(a.positions_m, b.positions_m));
  CHECK(torch::equal(a.velocities_norm, b.velocities_norm));
}

}  // namespace
}  // namespace styleerd
