// Model metadata for network tests: the fixture skeleton, three styles (one neutral), two
// contents and identity normalization statistics. No weights (networks start untrained).
#pragma once

#include "core/model/model_file.h"
#include "tests/core/model/model_skeleton_fixture.h"

namespace styleerd::test {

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

}  // namespace styleerd::test
