#include "core/model/model_file.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <fstream>

#include "core/io/atomic_file.h"
#include "core/io/crc32.h"
#include "core/model/model_weights.h"
#include "core/model/stylizer_model.h"
#include "tests/core/model/network_fixture.h"
#include "tests/test_paths.h"

namespace styleerd {
namespace {

std::string saved_model_bytes() {
  ModelFile file = test::model_file_fixture();
  file.weights = test::random_weights(file, 7);
  return serialize_model_file(file);
}

// `bytes` (a format-2 file whose body was edited) with its checksum made right again, so
// the reader's later checks are reached.
std::string resealed(const std::string& bytes) {
  std::string body = bytes.substr(0, bytes.size() - sizeof(uint32_t));
  const uint32_t sum = crc32(body);
  body.append(reinterpret_cast<const char*>(&sum), sizeof(sum));
  return body;
}

// A format-1 file (no checksum) with the same contents: what older programs wrote.
std::string version_1_bytes(const std::string& version_2) {
  std::string old = version_2.substr(0, version_2.size() - sizeof(uint32_t));
  const uint32_t one = 1;
  std::memcpy(old.data() + 8, &one, sizeof(one));
  return old;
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
  // Trailing bytes: corruption in format 2, and in format 1 (no checksum) "unexpected bytes".
  Result<ModelFile> trailing = parse_model_file(bytes + "xx", "long.model");
  REQUIRE_FALSE(trailing.ok());
  CHECK_THAT(trailing.error(), Catch::Contains("long.model") && Catch::Contains("corrupt"));
  Result<ModelFile> trailing_v1 = parse_model_file(version_1_bytes(bytes) + "xx", "long1.model");
  REQUIRE_FALSE(trailing_v1.ok());
  CHECK_THAT(trailing_v1.error(),
             Catch::Contains("long1.model") && Catch::Contains("unexpected bytes"));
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
  Result<ModelFile> c = parse_model_file(resealed(corrupt), "corrupt.model");
  REQUIRE_FALSE(c.ok());
  CHECK_THAT(c.error(), Catch::Contains("corrupt.model") && Catch::Contains("metadata"));
}

TEST_CASE("Model file: a checksum catches every flipped byte, and format 1 files still load") {
  const std::string bytes = saved_model_bytes();
  REQUIRE(parse_model_file(bytes, "good.model").ok());
  // The stored CRC-32 is that of everything before it.
  uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  CHECK(stored == crc32(std::string_view(bytes).substr(0, bytes.size() - 4)));
  CHECK(crc32("123456789") == 0xCBF43926u);

  // A flipped bit anywhere after the version (metadata, lengths, weights, the checksum
  // itself) is reported as corruption, never loaded.
  const size_t step = std::max<size_t>(1, bytes.size() / 400);
  int corrupt = 0, tried = 0;
  for (size_t at = 12; at < bytes.size(); at += step) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    Result<ModelFile> r = parse_model_file(flipped, "flipped.model");
    ++tried;
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("flipped.model"));
    if (r.error().find("corrupt") != std::string::npos) ++corrupt;
  }
  CHECK(corrupt == tried);

  // Format 1 (no checksum) loads with the same contents; writing it again gives format 2.
  const std::string old = version_1_bytes(bytes);
  Result<ModelFile> v1 = parse_model_file(old, "v1.model");
  REQUIRE(v1.ok());
  CHECK(v1->format_version == 1);
  CHECK(v1->weights == parse_model_file(bytes, "v2.model")->weights);
  CHECK(serialize_model_file(*v1) == bytes);
}

TEST_CASE("Model file: weights that do not match the metadata are rejected at load") {
  const auto dir = test::temp_dir("model-file-mismatch");
  ModelFile file = test::model_file_fixture();
  ModelFile other = file;
  other.network.style_layers = 2;  // the stored network has fewer layers
  ModelFile lying = file;
  lying.weights = test::random_weights(other, 8);
  REQUIRE(write_model_file(lying, (dir / "lying.model").string()).ok());
  Result<std::shared_ptr<const StylizerModel>> model =
      StylizerModel::load((dir / "lying.model").string());
  REQUIRE_FALSE(model.ok());
  CHECK_THAT(model.error(), Catch::Contains("lying.model") && Catch::Contains("parameter"));

  file.weights = test::random_weights(file, 8);
  REQUIRE(fast_weights_from(file, "good.model").ok());
  file.weights.resize(file.weights.size() - 3);
  Result<FastWeights> cut = fast_weights_from(file, "cut.model");
  REQUIRE_FALSE(cut.ok());
  CHECK_THAT(cut.error(), Catch::Contains("cut.model") && Catch::Contains("truncated"));
}

TEST_CASE("Model file: save then load gives identical metadata and weights") {
  ModelFile file = test::model_file_fixture();
  file.normalizer.mean[5] = 0.25f;
  file.normalizer.std[7] = 2.5f;
  file.weights = test::random_weights(file, 9);
  const auto dir = test::temp_dir("model-file-roundtrip");
  const std::string path = (dir / "m.model").string();
  REQUIRE(write_model_file(file, path).ok());

  Result<ModelFile> loaded = read_model_file(path);
  REQUIRE(loaded.ok());
  const ModelFile& back = *loaded;
  CHECK(back.format_version == kModelFormatVersion);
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
  CHECK(back.weights == file.weights);
}

}  // namespace
}  // namespace styleerd

namespace styleerd {
namespace {

TEST_CASE("Model file: integers in the metadata that are floats or out of range are errors") {
  // The metadata rewritten with `from` replaced by `to`, its length and checksum made right.
  const std::string bytes = saved_model_bytes();
  auto edited = [&](const std::string& from, const std::string& to) {
    uint64_t size = 0;
    std::memcpy(&size, bytes.data() + 12, sizeof(size));
    std::string metadata = bytes.substr(20, size);
    const size_t at = metadata.find(from);
    REQUIRE(at != std::string::npos);
    metadata.replace(at, from.size(), to);
    std::string out = bytes.substr(0, 12);
    const uint64_t new_size = metadata.size();
    out.append(reinterpret_cast<const char*>(&new_size), sizeof(new_size));
    out += metadata;
    out += bytes.substr(20 + size);
    return resealed(out);
  };
  const ModelFile fixture = test::model_file_fixture();
  const std::string joints = "\"num_joints\":" + std::to_string(fixture.layout.num_joints);
  for (const std::string& bad :
       {std::string("\"num_joints\":4.07e25"), std::string("\"num_joints\":-4.07e25"),
        std::string("\"num_joints\":99999999999"), std::string("\"num_joints\":2.5")}) {
    INFO(bad);
    Result<ModelFile> r = parse_model_file(edited(joints, bad), "ints.model");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("ints.model") && Catch::Contains("num_joints"));
  }
  Result<ModelFile> layers =
      parse_model_file(edited("\"decoder_hidden\":[", "\"decoder_hidden\":[1e30,"), "d.model");
  REQUIRE_FALSE(layers.ok());
  CHECK_THAT(layers.error(), Catch::Contains("decoder_hidden"));
}

}  // namespace
}  // namespace styleerd
