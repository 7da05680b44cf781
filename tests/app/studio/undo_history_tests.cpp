#include "app/studio/undo_history.h"

#include <catch2/catch.hpp>

using namespace styleerd::studio;

namespace {

const std::vector<std::string> kStyles = {"normal", "elderly", "exhausted"};
const std::vector<std::string> kContents = {"walk", "run"};

EditSnapshot walk() {
  EditSnapshot s;
  s.clip_path = "/clips/walk.bvh";
  s.clip_name = "walk";
  s.input_style = 0;
  s.content = 0;
  s.style_a = 1;
  return s;
}

}  // namespace

TEST_CASE("UndoHistory has nothing to undo or redo at the start", "[undo]") {
  UndoHistory h;
  h.reset(walk());
  CHECK_FALSE(h.can_undo());
  CHECK_FALSE(h.can_redo());
  CHECK_FALSE(h.undo(walk()).has_value());
  CHECK_FALSE(h.redo(walk()).has_value());
  CHECK(h.undo_label().empty());
  // Seeing the same state again records nothing.
  CHECK_FALSE(h.observe(walk(), false, kStyles, kContents));
  CHECK(h.num_undo() == 0);
}

TEST_CASE("UndoHistory records one named step per edit and undoes it", "[undo]") {
  UndoHistory h;
  h.reset(walk());
  EditSnapshot edited = walk();
  edited.style_a = 2;
  REQUIRE(h.observe(edited, false, kStyles, kContents));
  CHECK(h.undo_label() == "style A exhausted");
  std::optional<EditSnapshot> back = h.undo(edited);
  REQUIRE(back.has_value());
  CHECK(back->style_a == 1);
  CHECK(*back == walk());
  CHECK(h.redo_label() == "style A exhausted");
  std::optional<EditSnapshot> again = h.redo(*back);
  REQUIRE(again.has_value());
  CHECK(again->style_a == 2);
  CHECK(h.undo_label() == "style A exhausted");
  CHECK_FALSE(h.can_redo());
}

TEST_CASE("UndoHistory makes a slider drag one step", "[undo]") {
  UndoHistory h;
  h.reset(walk());
  EditSnapshot s = walk();
  // The alpha slider is held over many frames: nothing is recorded while it is.
  for (float a = 0.95f; a > 0.3f; a -= 0.05f) {
    s.alpha = a;
    CHECK_FALSE(h.observe(s, true, kStyles, kContents));
  }
  s.alpha = 0.3f;
  CHECK(h.observe(s, false, kStyles, kContents));
  CHECK(h.num_undo() == 1);
  CHECK(h.undo_label() == "alpha 0.30");
  std::optional<EditSnapshot> back = h.undo(s);
  REQUIRE(back.has_value());
  CHECK(back->alpha == 1.0f);
}

TEST_CASE("UndoHistory drops the redo steps when a new edit is made", "[undo]") {
  UndoHistory h;
  h.reset(walk());
  EditSnapshot a = walk();
  a.mix = 0.2f;
  a.style_b = 2;
  REQUIRE(h.observe(a, false, kStyles, kContents));
  CHECK(h.undo_label() == "2 settings");
  std::optional<EditSnapshot> back = h.undo(a);
  REQUIRE(back);
  CHECK(h.can_redo());
  EditSnapshot b = *back;
  b.foot_lock = false;
  REQUIRE(h.observe(b, false, kStyles, kContents));
  CHECK(h.undo_label() == "foot lock off");
  CHECK_FALSE(h.can_redo());
  EditSnapshot c = b;
  c.follow_stride = false;
  REQUIRE(h.observe(c, false, kStyles, kContents));
  CHECK(h.undo_label() == "input's pace");
  EditSnapshot d = c;
  d.smooth_output = true;
  REQUIRE(h.observe(d, false, kStyles, kContents));
  CHECK(h.undo_label() == "smoothing on");
  EditSnapshot e = d;
  e.input_residual = styleerd::InputResidual::kFull;
  REQUIRE(h.observe(e, false, kStyles, kContents));
  CHECK(h.undo_label() == "input detail full");
  EditSnapshot f = e;
  f.via_neutral = false;
  REQUIRE(h.observe(f, false, kStyles, kContents));
  CHECK(h.undo_label() == "style to style direct");
  EditSnapshot g = f;
  REQUIRE(g.lock_own_stance);  // the default
  g.lock_own_stance = false;
  REQUIRE(h.observe(g, false, kStyles, kContents));
  CHECK(h.undo_label() == "lock to the input's contacts");
  EditSnapshot k = g;
  k.lock_own_stance = true;
  REQUIRE(h.observe(k, false, kStyles, kContents));
  CHECK(h.undo_label() == "lock to the stylized stance");
  EditSnapshot m = k;
  REQUIRE_FALSE(m.feet_follow_input);  // the default
  m.feet_follow_input = true;
  REQUIRE(h.observe(m, false, kStyles, kContents));
  CHECK(h.undo_label() == "feet follow the input's");
  EditSnapshot held = m;
  held.feet_follow_input = false;
  REQUIRE(h.observe(held, false, kStyles, kContents));
  CHECK(h.undo_label() == "feet held where they land");
}

TEST_CASE("UndoHistory takes in the editor's own changes without a step", "[undo]") {
  UndoHistory h;
  h.reset(walk());
  EditSnapshot detected = walk();
  detected.content = 1;  // the detector's reading
  h.rebase(detected);
  CHECK_FALSE(h.observe(detected, false, kStyles, kContents));
  CHECK_FALSE(h.can_undo());
}

TEST_CASE("UndoHistory names opening a clip and alpha key edits", "[undo]") {
  EditSnapshot before = walk();
  EditSnapshot after = walk();
  after.clip_path = "/clips/other take.glb";
  after.clip_name = "other take";
  CHECK(describe_change(before, after, kStyles, kContents) == "open other take.glb");
  after.clip_path.clear();
  after.clip_name = "demo_walk_normal";
  CHECK(describe_change(before, after, kStyles, kContents) == "open demo_walk_normal");

  EditSnapshot keyed = walk();
  keyed.curve_keys.push_back({0.5, 0.3f});
  keyed.use_curve = true;  // the first key turns the curve on: still one edit
  CHECK(describe_change(before, keyed, kStyles, kContents) == "add alpha key");
  EditSnapshot moved = keyed;
  moved.curve_keys[0].alpha = 0.6f;
  CHECK(describe_change(keyed, moved, kStyles, kContents) == "move alpha key");
  CHECK(describe_change(moved, walk(), kStyles, kContents) == "delete alpha key");
  EditSnapshot two = walk();
  two.alpha = 0.5f;
  two.foot_lock = false;
  CHECK(describe_change(walk(), two, kStyles, kContents) == "2 settings");
  EditSnapshot none = walk();
  none.style_b = -1;
  none.style_a = 7;  // out of the vocabulary
  CHECK(describe_change(walk(), none, kStyles, kContents) == "style A ?");
}

TEST_CASE("UndoHistory keeps at most kMaxSteps steps", "[undo]") {
  UndoHistory h;
  EditSnapshot s = walk();
  h.reset(s);
  for (size_t i = 0; i < UndoHistory::kMaxSteps + 20; ++i) {
    s.alpha = static_cast<float>(i) / 1000.0f;
    REQUIRE(h.observe(s, false, kStyles, kContents));
  }
  CHECK(h.num_undo() == UndoHistory::kMaxSteps);
  // The oldest steps went first: undoing everything ends at step 20's state, not the start.
  std::optional<EditSnapshot> last;
  for (EditSnapshot current = s; h.can_undo();) {
    last = h.undo(current);
    current = *last;
  }
  REQUIRE(last);
  CHECK(last->alpha == Approx(19.0f / 1000.0f));
}

TEST_CASE("UndoHistory: a joint map change is one named step, undone and redone", "[undo]") {
  UndoHistory h;
  h.reset(walk());
  EditSnapshot mapped = walk();
  mapped.joint_map["Chest"] = "Spine1";
  CHECK_FALSE(mapped == walk());
  REQUIRE(h.observe(mapped, false, kStyles, kContents));
  CHECK(h.undo_label() == "map Chest to Spine1");
  EditSnapshot synthesized = mapped;
  synthesized.joint_map["Spine"] = "";
  REQUIRE(h.observe(synthesized, false, kStyles, kContents));
  CHECK(h.undo_label() == "synthesize Spine");
  EditSnapshot loaded = synthesized;
  loaded.joint_map = {{"Chest", "Spine2"}, {"Neck", "Neck1"}};
  REQUIRE(h.observe(loaded, false, kStyles, kContents));
  CHECK(h.undo_label() == "joint map");  // several joints at once (a loaded file)
  REQUIRE(h.observe(walk(), false, kStyles, kContents));
  CHECK(h.undo_label() == "automatic joint map");

  std::optional<EditSnapshot> back = h.undo(walk());
  REQUIRE(back.has_value());
  CHECK(back->joint_map == loaded.joint_map);
  back = h.undo(*back);
  back = h.undo(*back);
  back = h.undo(*back);
  REQUIRE(back.has_value());
  CHECK(back->joint_map.empty());
  std::optional<EditSnapshot> again = h.redo(*back);
  REQUIRE(again.has_value());
  CHECK(again->joint_map == mapped.joint_map);
  CHECK(h.undo_label() == "map Chest to Spine1");
}
