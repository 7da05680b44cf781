#include "core/model/clip_labels.h"

#include <catch2/catch.hpp>

using namespace styleerd;

TEST_CASE("Labels from file names: no match gives -1", "[clip_labels]") {
  const std::vector<std::string> styles = {"elderly", "normal"};
  const std::vector<std::string> contents = {"walk", "run"};
  GuessedLabels g = guess_labels("", styles, contents);
  CHECK(g.style == -1);
  CHECK(g.content == -1);
  g = guess_labels("/clips/old_13_000.bvh", styles, contents);
  CHECK(g.style == -1);
  CHECK(g.content == -1);
  g = guess_labels("walker_normals.bvh", styles, contents);  // substrings do not count
  CHECK(g.style == -1);
  CHECK(g.content == -1);
}

TEST_CASE("Labels from Bandai-style file names", "[clip_labels]") {
  const std::vector<std::string> styles = {"elderly", "normal"};
  const std::vector<std::string> contents = {"walk", "walk-turn-left"};
  GuessedLabels g =
      guess_labels("/data/dataset-2_walk-turn-left_elderly_011.bvh", styles, contents);
  CHECK(g.style == 0);
  CHECK(g.content == 1);
  g = guess_labels("Dataset-2_WALK_Normal_3.GLB", styles, contents);
  CHECK(g.style == 1);
  CHECK(g.content == 0);
}
