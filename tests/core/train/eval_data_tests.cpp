#include "core/train/eval_data.h"

#include <catch2/catch.hpp>

#include <fstream>

#include "tests/core/model/model_skeleton_fixture.h"
#include "tests/test_paths.h"

using namespace styleerd;

TEST_CASE("Loading labelled clips reports bad folders and files", "[eval_data]") {
  auto missing = load_labeled_clips("/nonexistent/styleerd");
  REQUIRE_FALSE(missing);
  CHECK(missing.error().find("/nonexistent/styleerd: not a folder") == 0);

  auto dir = test::temp_dir("eval-data-bad");
  auto empty = load_labeled_clips(dir.string());
  REQUIRE_FALSE(empty);
  CHECK(empty.error().find("no motion clips") != std::string::npos);

  std::ofstream(dir / "unlabelled.bvh") << "HIERARCHY\n";
  auto unlabelled = load_labeled_clips(dir.string());
  REQUIRE_FALSE(unlabelled);
  CHECK(unlabelled.error().find("unlabelled.bvh: no style and content labels") !=
        std::string::npos);

  std::filesystem::remove(dir / "unlabelled.bvh");
  std::ofstream(dir / "dataset-2_walk_proud_001.bvh") << "HIERARCHY\nROOT\n";
  auto broken = load_labeled_clips(dir.string());
  REQUIRE_FALSE(broken);
  CHECK(broken.error().find("dataset-2_walk_proud_001.bvh") != std::string::npos);
}
