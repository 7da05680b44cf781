// Which files a batch reads and writes: folders expanded, output names, and every refusal
// (missing inputs, files given twice, collisions, an output that is an input, OUT_DIR a file).
#include "core/pipeline/batch_plan.h"

#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "tests/test_paths.h"

using namespace styleerd;
namespace fs = std::filesystem;

namespace {

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x";
}

}  // namespace

TEST_CASE("expand_batch_inputs: missing inputs, non-motion files, empty folders, duplicates") {
  const fs::path dir = test::temp_dir("batch-plan-errors");
  touch(dir / "notes.txt");
  fs::create_directories(dir / "empty");
  touch(dir / "takes" / "a.bvh");

  Result<std::vector<BatchSource>> r = expand_batch_inputs({(dir / "nope.bvh").string()}, false);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error(), Catch::Contains("nope.bvh") && Catch::Contains("no such file or folder"));

  r = expand_batch_inputs({(dir / "notes.txt").string()}, false);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error(), Catch::Contains("notes.txt") && Catch::Contains("not a motion file"));

  r = expand_batch_inputs({(dir / "empty").string()}, false);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error(), Catch::Contains("empty") && Catch::Contains("no .bvh, .gltf or .glb"));

  // The same file named twice, directly or through its folder.
  const std::string a = (dir / "takes" / "a.bvh").string();
  r = expand_batch_inputs({a, a}, false);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error(), Catch::Contains("a.bvh is given twice"));
  r = expand_batch_inputs({(dir / "takes").string(), a}, false);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error(), Catch::Contains("given twice"));
}

TEST_CASE("expand_batch_inputs: a folder's motion files in name order, subfolders on request") {
  const fs::path dir = test::temp_dir("batch-plan-folders");
  touch(dir / "b_walk.bvh");
  touch(dir / "a_run.GLB");
  touch(dir / "c.gltf");
  touch(dir / "readme.txt");
  touch(dir / "day2" / "d.bvh");

  Result<std::vector<BatchSource>> r = expand_batch_inputs({dir.string()}, false);
  REQUIRE(r);
  REQUIRE(r->size() == 3);
  CHECK((*r)[0].relative == "a_run");
  CHECK((*r)[0].extension == ".glb");
  CHECK((*r)[1].relative == "b_walk");
  CHECK((*r)[2].relative == "c");
  CHECK((*r)[2].extension == ".gltf");

  r = expand_batch_inputs({dir.string()}, true);
  REQUIRE(r);
  REQUIRE(r->size() == 4);
  CHECK((*r)[3].relative == "day2/d");
  CHECK((*r)[3].path == (dir / "day2" / "d.bvh").string());

  // Files given one by one keep only their names, in the order given.
  r = expand_batch_inputs({(dir / "day2" / "d.bvh").string(), (dir / "c.gltf").string()}, false);
  REQUIRE(r);
  REQUIRE(r->size() == 2);
  CHECK((*r)[0].relative == "d");
  CHECK((*r)[1].relative == "c");
}

TEST_CASE("plan_batch_outputs: names, extensions and every refusal") {
  const fs::path dir = test::temp_dir("batch-plan-outputs");
  touch(dir / "in" / "walk.bvh");
  touch(dir / "in" / "run.glb");
  touch(dir / "other" / "walk.bvh");
  touch(dir / "a_file.bvh");
  const std::vector<BatchSource> two = {{(dir / "in" / "walk.bvh").string(), "walk", ".bvh"},
                                        {(dir / "in" / "run.glb").string(), "run", ".glb"}};
  const std::string out = (dir / "out").string();

  SECTION("each input's name and extension, or the chosen one") {
    Result<std::vector<BatchItem>> r = plan_batch_outputs(two, out, "");
    REQUIRE(r);
    REQUIRE(r->size() == 2);
    CHECK((*r)[0].output == (fs::path(out) / "walk.bvh").string());
    CHECK((*r)[1].output == (fs::path(out) / "run.glb").string());
    CHECK((*r)[1].input == two[1].path);
    r = plan_batch_outputs(two, out, ".gltf");
    REQUIRE(r);
    CHECK((*r)[0].output == (fs::path(out) / "walk.gltf").string());
    CHECK((*r)[1].output == (fs::path(out) / "run.gltf").string());
    CHECK_FALSE(fs::exists(out));  // planning creates nothing
  }
  SECTION("OUT_DIR an existing file, or named like one") {
    Result<std::vector<BatchItem>> r = plan_batch_outputs(two, (dir / "a_file.bvh").string(), "");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error(), Catch::Contains("a_file.bvh") && Catch::Contains("not a folder"));
    r = plan_batch_outputs(two, (dir / "new.bvh").string(), "");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error(), Catch::Contains("new.bvh") && Catch::Contains("not a folder"));
  }
  SECTION("two inputs writing one name: both named") {
    const std::vector<BatchSource> same = {two[0],
                                           {(dir / "other" / "walk.bvh").string(), "walk", ".bvh"}};
    Result<std::vector<BatchItem>> r = plan_batch_outputs(same, out, "");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error(), Catch::Contains((dir / "in" / "walk.bvh").string()) &&
                              Catch::Contains((dir / "other" / "walk.bvh").string()) &&
                              Catch::Contains("would both write"));
    // Different extensions made equal by --ext collide too; kept apart they do not.
    const std::vector<BatchSource> formats = {two[0],
                                              {(dir / "in" / "walk.glb").string(), "walk", ".glb"}};
    CHECK(plan_batch_outputs(formats, out, ""));
    CHECK_FALSE(plan_batch_outputs(formats, out, "bvh"));
  }
  SECTION("an output that is an input") {
    Result<std::vector<BatchItem>> r = plan_batch_outputs(two, (dir / "in").string(), "");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error(), Catch::Contains("is the input") && Catch::Contains("walk.bvh"));
    // Through another spelling of the folder too.
    r = plan_batch_outputs(two, (dir / "in" / ".." / "in").string(), "");
    CHECK_FALSE(r);
    // Another format into the input's folder is fine.
    CHECK(plan_batch_outputs(two, (dir / "in").string(), "gltf"));
  }
  SECTION("a bad extension, a source with no format or no name") {
    Result<std::vector<BatchItem>> r = plan_batch_outputs(two, out, "fbx");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error(), Catch::Contains("fbx"));
    r = plan_batch_outputs({{"", "demo_walk", ""}}, out, "");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error(), Catch::Contains("demo_walk") && Catch::Contains("no output format"));
    CHECK(plan_batch_outputs({{"", "demo_walk", ""}}, out, ".bvh"));
    r = plan_batch_outputs({{"", "../escape", ".bvh"}}, out, "");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error(), Catch::Contains("no usable output name"));
  }
}

TEST_CASE("parse_motion_extension") {
  CHECK(*parse_motion_extension("bvh") == ".bvh");
  CHECK(*parse_motion_extension(".GLB") == ".glb");
  CHECK(*parse_motion_extension("gltf") == ".gltf");
  CHECK_FALSE(parse_motion_extension(""));
  CHECK_THAT(parse_motion_extension("obj").error(), Catch::Contains("'obj'"));
}
