// The clip bin's model without a window: takes added, found, selected and removed (the current
// take moving as it should), what each take keeps of the style settings, and the names Export
// all writes.
#include "app/studio/clip_bin.h"

#include <catch2/catch.hpp>

#include "app/studio/stylize_settings.h"

using namespace styleerd;
using namespace styleerd::studio;

namespace {

Take take_named(const std::string& path, const std::string& name) {
  Take t;
  t.path = path;
  t.name = name;
  return t;
}

}  // namespace

TEST_CASE("ClipBin: add, find, select and remove keep the current take right") {
  ClipBin bin;
  CHECK(bin.empty());
  CHECK(bin.current() == -1);
  CHECK(bin.remove(0) == -1);  // nothing to remove
  CHECK(bin.add(take_named("/a/walk.bvh", "walk")) == 0);
  CHECK(bin.add(take_named("/a/run.glb", "run")) == 1);
  CHECK(bin.add(take_named("", "demo_walk_normal")) == 2);
  CHECK(bin.current() == 2);  // the newest is current
  CHECK(bin.find("/a/run.glb", "run") == 1);
  CHECK(bin.find("/a/run.glb", "walk") == -1);
  CHECK(bin.find("", "demo_walk_normal") == 2);

  bin.select(0);
  CHECK(bin.current() == 0);
  bin.select(7);  // out of range: ignored
  CHECK(bin.current() == 0);

  // Removing a take before the current one shifts it; the current one, the next takes over.
  bin.select(2);
  CHECK(bin.remove(0) == 1);
  CHECK(bin.take(1).name == "demo_walk_normal");
  bin.select(0);
  CHECK(bin.remove(0) == 0);
  CHECK(bin.take(0).name == "demo_walk_normal");
  // The last one: none is left current.
  CHECK(bin.remove(0) == -1);
  CHECK(bin.empty());

  // Removing the last take while it is current: the one before takes over.
  bin.add(take_named("/a/x.bvh", "x"));
  bin.add(take_named("/a/y.bvh", "y"));
  CHECK(bin.remove(1) == 0);
  CHECK(bin.remove(5) == 0);  // out of range: nothing happens
  CHECK(bin.size() == 1);
}

TEST_CASE("ClipBin: Export all's names, and the demo written as BVH") {
  ClipBin bin;
  bin.add(take_named("/takes/walk.GLB", "walk"));
  bin.add(take_named("", "demo_walk_normal"));
  const std::vector<BatchSource> sources = bin.batch_sources();
  REQUIRE(sources.size() == 2);
  CHECK(sources[0].path == "/takes/walk.GLB");
  CHECK(sources[0].relative == "walk");
  CHECK(sources[0].extension == ".glb");
  CHECK(sources[1].path.empty());
  CHECK(sources[1].extension == ".bvh");
  Result<std::vector<BatchItem>> items = plan_batch_outputs(sources, "/out", "");
  REQUIRE(items);
  CHECK((*items)[0].output == "/out/walk.glb");
  CHECK((*items)[1].output == "/out/demo_walk_normal.bvh");
  // Two takes of one name from different folders cannot share the folder.
  bin.add(take_named("/other/walk.glb", "walk"));
  Result<std::vector<BatchItem>> clash = plan_batch_outputs(bin.batch_sources(), "/out", "");
  REQUIRE_FALSE(clash);
  CHECK_THAT(clash.error(), Catch::Contains("/takes/walk.GLB") &&
                                Catch::Contains("/other/walk.glb") &&
                                Catch::Contains("would both write"));
}

TEST_CASE("Take settings: everything a take keeps goes in and out, vocabularies and online stay") {
  StyleSettings s;
  s.styles = {"active", "elderly", "normal"};
  s.contents = {"walk", "run"};
  s.input_style = 1;
  s.content = 1;
  s.labels_from_file_name = true;
  s.detected.style = "normal";
  s.detected.content = "run";
  s.detected.style_share = 0.7;
  s.detected.content_share = 0.9;
  s.detected.style_uncertain = true;
  s.detected.uncertain_reason = "unlike the training data";
  s.style_a = 2;
  s.alpha = 0.3f;
  s.style_b = 0;
  s.mix = 0.25f;
  s.use_curve = true;
  s.curve_keys = {{0.0, 0.1f}, {1.0, 0.9f}};
  s.foot_lock = false;
  s.online = true;
  s.joint_map.model_to_source = {{"Chest", "Spine1"}, {"Spine", ""}};
  const TakeSettings t = take_settings(s);

  StyleSettings other;
  other.styles = {"youthful"};
  other.contents = {"run"};
  other.online = false;
  apply_take_settings(t, other);
  CHECK(other.styles == std::vector<std::string>{"youthful"});
  CHECK(other.contents == std::vector<std::string>{"run"});
  CHECK_FALSE(other.online);
  CHECK(other.input_style == 1);
  CHECK(other.content == 1);
  CHECK(other.labels_from_file_name);
  CHECK(other.detected.style == "normal");
  CHECK(other.detected.content == "run");
  CHECK(other.detected.style_share == 0.7);
  CHECK(other.detected.content_share == 0.9);
  CHECK(other.detected.style_uncertain);
  CHECK_FALSE(other.detected.content_uncertain);
  CHECK(other.detected.uncertain_reason == "unlike the training data");
  CHECK(other.style_a == 2);
  CHECK(other.alpha == 0.3f);
  CHECK(other.style_b == 0);
  CHECK(other.mix == 0.25f);
  CHECK(other.use_curve);
  REQUIRE(other.curve_keys.size() == 2);
  CHECK(other.curve_keys[1].alpha == 0.9f);
  CHECK_FALSE(other.foot_lock);
  CHECK(other.joint_map.model_to_source == s.joint_map.model_to_source);
  // The same pipeline settings as the take had.
  s.online = false;
  const PipelineSettings a = pipeline_settings(s), b = pipeline_settings(other);
  CHECK(a.curve.target.style_a == b.curve.target.style_a);
  CHECK(a.curve.target.mix == b.curve.target.mix);
  CHECK(a.curve.alpha_at(0.5) == b.curve.alpha_at(0.5));
  CHECK(a.foot_lock == b.foot_lock);
}
