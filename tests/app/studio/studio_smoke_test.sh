#!/usr/bin/env bash
# The editor's GUI smoke test: runs the real styleerd-studio under Xvfb with a script, then
# checks what it left behind with studio_smoke_check.
# Usage: studio_smoke_test.sh STUDIO CHECKER WORKDIR
# Exit 77 (CTest: skipped) when xvfb-run is absent.
set -euo pipefail
studio=$1 checker=$2 work=$3
if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "skipped: xvfb-run is not installed (apt-get install xvfb xauth)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work/config"
# A private config folder: the test neither reads nor changes the user's settings.
export STYLEERD_STUDIO_CONFIG_DIR="$work/config"

# The model-dependent steps (stylized export, online mode) run when the editor finds a model;
# the first run reports that in its status file.
cat >"$work/probe.script" <<SCRIPT
demo
play 12
screenshot $work/demo.png
export-frames $work/frames png 8
quit
SCRIPT
xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/probe.script" \
  --status "$work/probe.json"
model_loaded=$(grep -c '"model_loaded": true' "$work/probe.json" || true)

if [ "$model_loaded" = 1 ]; then
  cat >"$work/main.script" <<SCRIPT
demo
style elderly
alpha 0.8
play 15
export $work/demo_stylized.bvh
open $work/demo_stylized.bvh
input-style normal
content walk
style active
curve-key 0 0.3
curve-key 3 1
pace off
smooth on
input-detail full
feet-follow on
online on
play 25
screenshot $work/studio.png
export $work/stylized.glb
export $work/stylized.gltf
export-frames $work/exr exr 8
quit
SCRIPT
  xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/main.script" \
    --status "$work/main.json"
  grep -q '"pace_from_stride": false' "$work/main.json" && grep -q '"smooth": true' "$work/main.json" &&
    grep -q '"input_detail": "full"' "$work/main.json" &&
    grep -q '"feet_follow_input": true' "$work/main.json" &&
    grep -q '"feet_held_frames": [1-9]' "$work/main.json" ||
    { echo "main: the pace, smoothing, input detail and feet settings did not take, or no foot was held"; cat "$work/main.json"; exit 1; }
  "$checker" --status "$work/main.json" --screenshot "$work/studio.png" \
    --motion "$work/demo_stylized.bvh" --motion "$work/stylized.glb" \
    --motion "$work/stylized.gltf" --frames "$work/exr" exr 8
else
  echo "note: no model found; checking the input and reference viewports and the frame export"
fi
"$checker" --status "$work/probe.json" --screenshot "$work/demo.png" --frames "$work/frames" png 8

# Drag and drop, through the drop callback's path: a file that does not exist is reported in
# the editor (and counted as the script's one failure) and leaves the open clip alone; a real
# file dropped next becomes the input. With a model the dropped file must be a humanoid (the
# stylized demo exported above), else stylizing it would be a second error.
if [ "$model_loaded" = 1 ]; then
  fixture=$work/demo_stylized.bvh
else
  fixture=$(cd "$(dirname "$0")/../../data/bvh" && pwd)/six_channels.bvh
fi
cat >"$work/drop.script" <<SCRIPT
demo
drop $work/no such file.bvh
wait
drop $fixture
wait
play 3
quit
SCRIPT
rc=0
xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/drop.script" \
  --status "$work/drop.json" || rc=$?
test "$rc" = 1 || { echo "drop script: exit code $rc, expected 1 (one failed drop)"; exit 1; }
grep -q '"script_failures": 1' "$work/drop.json" || { echo "drop: expected one failure"; exit 1; }
grep -q '"errors": 1' "$work/drop.json" || { echo "drop: expected one error message"; exit 1; }
grep -q '"last_error": "Cannot open .*no such file.bvh' "$work/drop.json" ||
  { echo "drop: the error does not name the missing file"; cat "$work/drop.json"; exit 1; }
grep -q "\"input_name\": \"$(basename "$fixture" .bvh)\"" "$work/drop.json" ||
  { echo "drop: the dropped file is not the input"; cat "$work/drop.json"; exit 1; }
# With a model (and the motion judges beside it), the label detector read the dropped clip,
# whose name carries no labels: a certain reading became the input's content, an uncertain one
# left the default walk.
if [ "$model_loaded" = 1 ] && [ -f "$(dirname "$0")/../../../assets/models/motion_judges.txt" ]; then
  grep -q '"detected_style": "[a-z]' "$work/drop.json" ||
    { echo "drop: the label detector did not run"; cat "$work/drop.json"; exit 1; }
  if grep -q '"detected_content_uncertain": false' "$work/drop.json"; then
    detected=$(sed -n 's/.*"detected_content": "\(.*\)".*/\1/p' "$work/drop.json")
  else
    grep -q '"detected_content_uncertain": true' "$work/drop.json" ||
      { echo "drop: no detected_content_uncertain"; cat "$work/drop.json"; exit 1; }
    detected=walk
  fi
  grep -q "\"input_content\": \"$detected\"" "$work/drop.json" ||
    { echo "drop: the input content is not $detected"; cat "$work/drop.json"; exit 1; }
fi
# The clip bin: two clips opened into it, each with its own settings; switching back to the
# first brings its settings back; Export all writes both with their own settings; switching is
# an undoable step, and a removed take comes back with Ctrl+Z. Without a model the takes and
# the switch are checked, and Export all must refuse with a message.
if [ "$model_loaded" = 1 ]; then
  take_a=$work/demo_stylized.bvh take_b=$work/stylized.glb
else
  take_a=$(cd "$(dirname "$0")/../../data/bvh" && pwd)/six_channels.bvh
  take_b=$(cd "$(dirname "$0")/../../data/bvh" && pwd)/names_end_sites.bvh
fi
name_a=$(basename "$take_a"); name_a=${name_a%.*}
name_b=$(basename "$take_b"); name_b=${name_b%.*}
cat >"$work/bin.script" <<SCRIPT
open $take_a
alpha 0.5
open $take_b
alpha 0.75
take 1
play 3
screenshot $work/bin.png
export-all $work/all
quit
SCRIPT
rc=0
xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/bin.script" \
  --status "$work/bin.json" || rc=$?
grep -q "\"takes\": \[\s*\"$name_a\",\s*\"$name_b\"\s*\]" <(tr -d '\n' <"$work/bin.json") ||
  { echo "bin: expected the takes $name_a and $name_b"; cat "$work/bin.json"; exit 1; }
grep -q '"current_take": 0' "$work/bin.json" || { echo "bin: take 1 is not current"; exit 1; }
grep -q '"alpha": 0.5,' "$work/bin.json" ||
  { echo "bin: the first take did not keep its alpha"; cat "$work/bin.json"; exit 1; }
if [ "$model_loaded" = 1 ]; then
  test "$rc" = 0 || { echo "bin script: exit code $rc"; cat "$work/bin.json"; exit 1; }
  test -f "$work/all/$name_a.bvh" && test -f "$work/all/$name_b.glb" ||
    { echo "bin: Export all did not write both takes"; ls -la "$work/all" || true; exit 1; }
  test "$(ls "$work/all" | wc -l)" = 2 || { echo "bin: extra files in the export"; ls -la "$work/all"; exit 1; }
  "$checker" --status "$work/bin.json" --motion "$work/all/$name_a.bvh" \
    --motion "$work/all/$name_b.glb"
  cat >"$work/bin_undo.script" <<SCRIPT
open $take_a
alpha 0.5
open $take_b
alpha 0.75
take 1
undo
remove-take
undo
quit
SCRIPT
  xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/bin_undo.script" \
    --status "$work/bin_undo.json"
  # Undo of the switch: the second take is current again with its alpha; after removing it,
  # undo reopens it into the bin with its settings.
  grep -q "\"takes\": \[\s*\"$name_a\",\s*\"$name_b\"\s*\]" <(tr -d '\n' <"$work/bin_undo.json") ||
    { echo "bin undo: expected both takes back"; cat "$work/bin_undo.json"; exit 1; }
  grep -q '"current_take": 1' "$work/bin_undo.json" &&
    grep -q '"alpha": 0.75,' "$work/bin_undo.json" &&
    grep -q "\"input_name\": \"$name_b\"" "$work/bin_undo.json" ||
    { echo "bin undo: the removed take did not come back with its alpha"; cat "$work/bin_undo.json"; exit 1; }
else
  test "$rc" = 1 || { echo "bin script without a model: exit code $rc, expected 1"; exit 1; }
  grep -q '"last_error": "Export all: no model is loaded' "$work/bin.json" ||
    { echo "bin: Export all without a model must say so"; cat "$work/bin.json"; exit 1; }
fi

# Edit > Mirror take: the demo walk mirrored, written under the config folder and opened as a
# take (in the demo's place, as any opened file); a second run mirrors it under a new name,
# never over the first; a rig without left and right joints is refused with a message.
cat >"$work/mirror.script" <<SCRIPT
mirror-take
wait
open $(cd "$(dirname "$0")/../../data/bvh" && pwd)/six_channels.bvh
mirror-take
wait
quit
SCRIPT
rc=0
STYLEERD_STUDIO_CONFIG_DIR=$work/config_mirror xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
  --script "$work/mirror.script" --status "$work/mirror.json" || rc=$?
test "$rc" = 1 || { echo "mirror script: exit code $rc, expected 1 (one refused)"; cat "$work/mirror.json"; exit 1; }
grep -q '"script_failures": 1' "$work/mirror.json" || { echo "mirror: expected one failure"; cat "$work/mirror.json"; exit 1; }
grep -q '"last_error": "Cannot mirror .*six_channels.bvh: cannot mirror: no joint has a left or right partner' "$work/mirror.json" ||
  { echo "mirror: the refusal does not name the file and the problem"; cat "$work/mirror.json"; exit 1; }
grep -q '"takes": \[\s*"demo_walk_normal_mirrored",\s*"six_channels"\s*\]' <(tr -d '\n' <"$work/mirror.json") ||
  { echo "mirror: expected the mirrored demo and the refused rig as takes"; cat "$work/mirror.json"; exit 1; }
cat >"$work/mirror_again.script" <<SCRIPT
mirror-take
wait
quit
SCRIPT
STYLEERD_STUDIO_CONFIG_DIR=$work/config_mirror xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
  --script "$work/mirror_again.script" --status "$work/mirror_again.json"
test -f "$work/config_mirror/mirrored/demo_walk_normal_mirrored.bvh" &&
  test -f "$work/config_mirror/mirrored/demo_walk_normal_mirrored_2.bvh" ||
  { echo "mirror: expected two mirrored files"; ls -la "$work/config_mirror/mirrored" || true; exit 1; }
test "$(ls "$work/config_mirror/mirrored" | wc -l)" = 2 || { echo "mirror: extra files"; ls -la "$work/config_mirror/mirrored"; exit 1; }
grep -q '"input_name": "demo_walk_normal_mirrored_2"' "$work/mirror_again.json" ||
  { echo "mirror again: the new take is not current"; cat "$work/mirror_again.json"; exit 1; }
"$checker" --motion "$work/config_mirror/mirrored/demo_walk_normal_mirrored.bvh"

# Cancel inside a take: Export all of a short take and a long one (the demo export's motion
# repeated to 12,000 frames) into a folder that holds both from a first export; cancelled at
# 35% of the frames, i.e. inside the long take. The long take's earlier file must be as it was,
# no file half written or temporary left, the log must say what was and was not written, and
# the clip bin and settings unchanged. Then a single-take export cancelled mid-write leaves no
# file, and a frame render cancelled mid-take keeps only whole frames.
if [ "$model_loaded" = 1 ]; then
  awk -v times=70 '
    /^Frames:/ { next }
    /^Frame Time:/ { frame_time = $0; motion = 1; next }
    !motion { print; next }
    { frames[n++] = $0 }
    END {
      print "Frames: " n * times; print frame_time
      for (t = 0; t < times; ++t) for (i = 0; i < n; ++i) print frames[i]
    }' "$work/demo_stylized.bvh" >"$work/long_take.bvh"
  long_frames=$(sed -n 's/^Frames: //p' "$work/long_take.bvh")
  test "$long_frames" -ge 12000 || { echo "cancel: the long take has only $long_frames frames"; exit 1; }
  cat >"$work/cancel_first.script" <<SCRIPT
open $take_a
open $work/long_take.bvh
export-all $work/cancel_all
quit
SCRIPT
  xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/cancel_first.script" \
    --status "$work/cancel_first.json"
  test -f "$work/cancel_all/long_take.bvh" && test -f "$work/cancel_all/$name_a.bvh" ||
    { echo "cancel: the first Export all did not write both"; ls -la "$work/cancel_all"; exit 1; }
  cp "$work/cancel_all/long_take.bvh" "$work/long_take_earlier.bvh"
  cp "$work/cancel_all/$name_a.bvh" "$work/take_a_earlier.bvh"
  cat >"$work/cancel.script" <<SCRIPT
open $take_a
open $work/long_take.bvh
alpha 0.6
export-cancel-at 0.35 $work/cancel_all_at.png
export-all $work/cancel_all
export-cancel-at 0.3
export $work/cancel_single.glb
export-range 0 -1
export-cancel-at 0.2
export-frames $work/cancel_frames png 60
quit
SCRIPT
  rc=0
  xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/cancel.script" \
    --status "$work/cancel.json" >"$work/cancel.out" || rc=$?
  test "$rc" = 0 || { echo "cancel script: exit code $rc (a cancel is no failure)"; cat "$work/cancel.json"; exit 1; }
  grep -q "script: cancelling at" "$work/cancel.out" ||
    { echo "cancel: the export was never cancelled"; cat "$work/cancel.out"; exit 1; }
  test "$(ls -A "$work/cancel_all" | sort | tr '\n' ' ')" = "$(printf '%s\n' "$name_a.bvh" long_take.bvh | sort | tr '\n' ' ')" ||
    { echo "cancel: the folder holds other files"; ls -la "$work/cancel_all"; exit 1; }
  cmp -s "$work/cancel_all/long_take.bvh" "$work/long_take_earlier.bvh" ||
    { echo "cancel: the cancelled take replaced its earlier file"; exit 1; }
  cmp -s "$work/cancel_all/$name_a.bvh" "$work/take_a_earlier.bvh" ||
    { echo "cancel: the short take's file is not a whole export"; exit 1; }
  grep -q '"Export all cancelled: 1 written, 0 failed; written: '"$name_a"'; stopped mid-take, not written: long_take; no file left half written' \
    "$work/cancel.json" && grep -q '"Export all: long_take cancelled: .*/long_take.bvh not written"' "$work/cancel.json" ||
    { echo "cancel: the log does not say what was and was not written"; cat "$work/cancel.json"; exit 1; }
  grep -q '"Export cancelled: .*cancel_single.glb not written"' "$work/cancel.json" ||
    { echo "cancel: the log does not say the single export was not written"; cat "$work/cancel.json"; exit 1; }
  grep -q '"Frame export cancelled: [0-9]* of 60 frames written (frames 0-[0-9]*, .*; frames [0-9]*-59 not written"' "$work/cancel.json" ||
    { echo "cancel: the log does not say which frames were written"; cat "$work/cancel.json"; exit 1; }
  grep -q "\"takes\": \[\s*\"$name_a\",\s*\"long_take\"\s*\]" <(tr -d '\n' <"$work/cancel.json") &&
    grep -q '"alpha": 0.6' "$work/cancel.json" && grep -q '"current_take": 1' "$work/cancel.json" ||
    { echo "cancel: the bin or the settings changed"; cat "$work/cancel.json"; exit 1; }
  test -f "$work/cancel_all_at.png" || { echo "cancel: no screenshot at the cancel"; exit 1; }
  test ! -e "$work/cancel_single.glb" || { echo "cancel: the cancelled export left a file"; exit 1; }
  frames_written=$(ls "$work/cancel_frames" | wc -l)
  test "$frames_written" -ge 1 && test "$frames_written" -lt 60 &&
    test -z "$(ls "$work/cancel_frames" | grep -v '^frame_[0-9]*\.png$' || true)" ||
    { echo "cancel: frame render left $frames_written files"; ls -la "$work/cancel_frames"; exit 1; }
  "$checker" --status "$work/cancel.json" --motion "$work/cancel_all/$name_a.bvh"
fi

# The Mapping panel: reassigning a joint re-stylizes the take (the export changes), a refused
# reassignment (a source joint taken from a required model joint) keeps the mapping and says
# why, undo brings the automatic mapping back (the export is the first one's bytes again), and
# Save map writes the mapping. A map the user made is remembered for the rig: the next start
# on the same rig maps itself, until Forget. Its own config folder, so no other part of the
# test meets the remembered map.
if [ "$model_loaded" = 1 ]; then
  rig=$work/demo_stylized.bvh
  cat >"$work/map.script" <<SCRIPT
open $rig
style elderly
show mapping
export $work/map_auto.bvh
map-joint Spine synthesize
export $work/map_spine.bvh
map-save $work/rig.map.json
screenshot $work/mapping.png
undo
export $work/map_undone.bvh
map-joint Neck synthesize
export $work/map_neck.bvh
map-joint Hand_L LowerArm_L
export $work/map_refused.bvh
quit
SCRIPT
  rc=0
  STYLEERD_STUDIO_CONFIG_DIR=$work/config_map xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
    --script "$work/map.script" --status "$work/map.json" || rc=$?
  test "$rc" = 1 || { echo "map script: exit code $rc, expected 1 (one refused)"; cat "$work/map.json"; exit 1; }
  grep -q '"script_failures": 1' "$work/map.json" || { echo "map: expected one failure"; exit 1; }
  grep -q '"mapping_refused": "map Hand_L to LowerArm_L: .*LowerArm_L' "$work/map.json" ||
    { echo "map: the refusal does not give the matcher's reason"; cat "$work/map.json"; exit 1; }
  cmp -s "$work/map_auto.bvh" "$work/map_spine.bvh" &&
    { echo "map: synthesizing the spine did not change the output"; exit 1; }
  cmp -s "$work/map_neck.bvh" "$work/map_refused.bvh" ||
    { echo "map: a refused reassignment changed the output"; exit 1; }
  cmp -s "$work/map_auto.bvh" "$work/map_undone.bvh" ||
    { echo "map: undo did not bring the automatic mapping's output back"; exit 1; }
  grep -q '"Hand_L": "Hand_L"' "$work/rig.map.json" && ! grep -q '"Spine"' "$work/rig.map.json" ||
    { echo "map: Save map wrote the wrong mapping"; cat "$work/rig.map.json"; exit 1; }
  grep -q '"joint_map": {\s*"Neck": ""\s*}' <(tr -d '\n' <"$work/map.json") ||
    { echo "map: the refusal did not keep the take's map"; cat "$work/map.json"; exit 1; }
  # The next start on the same rig maps itself with the remembered map; Forget drops it.
  cat >"$work/map_again.script" <<SCRIPT
open $rig
quit
SCRIPT
  STYLEERD_STUDIO_CONFIG_DIR=$work/config_map xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
    --script "$work/map_again.script" --status "$work/map_again.json"
  grep -q '"joint_map": {\s*"Neck": ""\s*}' <(tr -d '\n' <"$work/map_again.json") &&
    grep -q '"map_remembered": true' "$work/map_again.json" &&
    grep -q '"model": "Neck",\s*"source": ""' <(tr -d '\n' <"$work/map_again.json" | sed 's/"method": "[a-z]*",\s*//g') ||
    { echo "map: the rig's map was not remembered"; cat "$work/map_again.json"; exit 1; }
  "$checker" --status "$work/map_again.json" --motion "$work/map_spine.bvh"
  printf 'open %s\nmap-forget\nquit\n' "$rig" >"$work/map_forget.script"
  STYLEERD_STUDIO_CONFIG_DIR=$work/config_map xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
    --script "$work/map_forget.script" --status "$work/map_forget.json"
  grep -q '"map_remembered": false' "$work/map_forget.json" ||
    { echo "map: Forget did not forget"; cat "$work/map_forget.json"; exit 1; }
  STYLEERD_STUDIO_CONFIG_DIR=$work/config_map xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
    --script "$work/map_again.script" --status "$work/map_after.json"
  grep -q '"joint_map": {}' "$work/map_after.json" ||
    { echo "map: a forgotten map was used"; cat "$work/map_after.json"; exit 1; }
  # A remembered file that cannot be read: said in the log (not an error), automatic mapping.
  printf 'open %s\nmap-joint Neck synthesize\nquit\n' "$rig" >"$work/map_remember.script"
  STYLEERD_STUDIO_CONFIG_DIR=$work/config_map xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
    --script "$work/map_remember.script" --status "$work/map_remember.json"
  test "$(ls "$work/config_map/joint_maps" | wc -l)" = 1 ||
    { echo "map: expected one remembered map"; ls -la "$work/config_map/joint_maps"; exit 1; }
  for f in "$work"/config_map/joint_maps/*.json; do printf '{"joints": {"Neck": 3' >"$f"; done
  STYLEERD_STUDIO_CONFIG_DIR=$work/config_map xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
    --script "$work/map_again.script" --status "$work/map_corrupt.json"
  grep -q '"joint_map": {}' "$work/map_corrupt.json" &&
    grep -q '"errors": 0' "$work/map_corrupt.json" &&
    grep -q '"mapping_error": ""' "$work/map_corrupt.json" &&
    grep -q '"last_warning": "remembered joint map: .*joint_maps/.*json: .*using the automatic mapping"' \
      "$work/map_corrupt.json" ||
    { echo "map: a corrupt remembered map"; cat "$work/map_corrupt.json"; exit 1; }
  # The panel says the stored map is not used, and why (not "remembered").
  grep -q '"map_remembered_problem": "remembered joint map: .*joint_maps/.*json: ' \
    "$work/map_corrupt.json" ||
    { echo "map: the panel does not say the stored map is unused"; cat "$work/map_corrupt.json"; exit 1; }
  # A mapping the matcher accepts but no body has (the chest on a shoulder) is used, with a
  # warning in the panel that names the joints.
  printf 'open %s\nshow mapping\nmap-joint Chest Shoulder_L\nscreenshot %s\nquit\n' "$rig" \
    "$work/mapping_warning.png" >"$work/map_anatomy.script"
  STYLEERD_STUDIO_CONFIG_DIR=$work/config_anatomy xvfb-run -a -s "-screen 0 1280x800x24" \
    "$studio" --script "$work/map_anatomy.script" --status "$work/map_anatomy.json"
  grep -q '"Neck (Neck) is not below Chest (Shoulder_L) in the clip.s hierarchy"' \
    "$work/map_anatomy.json" && grep -q '"clipped_labels": \[\]' "$work/map_anatomy.json" ||
    { echo "map: no anatomy warning for the chest on a shoulder"; cat "$work/map_anatomy.json"; exit 1; }
fi

# Style > Teach new style (issue 17 item 4), with a model, the shared bandai1 angry clips and
# bandai2's train/ as the neutral takes (a short run: 2 steps on 4 neutral takes): a duplicate
# and a bad name are refused; the taught model is saved where asked, loaded, remembered for the
# next start and its new style is style A with the teaching clips as its references; a teach
# that fails and one cancelled write nothing and keep the model. Its own config folder.
teach_shared=${STYLEERD_SHARED_DATA:-$(dirname "$0")/../../../../shared/data}
teach_clips="$teach_shared/bandai1/styles/dataset-1_walk_angry_001.bvh
$teach_shared/bandai1/styles/dataset-1_walk_angry_002.bvh
$teach_shared/bandai1/styles/dataset-1_run_angry_001.bvh"
teach_ready=1
for f in $teach_clips; do test -f "$f" || teach_ready=0; done
test -d "$teach_shared/bandai2/train" || teach_ready=0
if [ "$model_loaded" != 1 ]; then
  echo "note: no model; the Teach flow is not checked"
elif [ "$teach_ready" != 1 ]; then
  echo "note: shared data absent ($teach_shared: bandai1/styles angry clips, bandai2/train); the Teach flow is not checked"
else
  mkdir -p "$work/taught"
  taught=$work/taught/default_sneaky.model
  {
    for f in $teach_clips; do echo "open $f"; done
    cat <<SCRIPT
teach-steps 2
teach-neutral-takes 4
teach-neutral $teach_shared/bandai2/train
teach-output $taught
teach sneaky
teach-wait-step 1
play 2
screenshot $work/teach_progress.png
wait
style sneaky
play 3
export $work/taught_sneaky.bvh
quit
SCRIPT
  } >"$work/teach.script"
  rc=0
  STYLEERD_STUDIO_CONFIG_DIR=$work/config_teach xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
    --script "$work/teach.script" --status "$work/teach.json" || rc=$?
  test "$rc" = 0 || { echo "teach: exit code $rc"; cat "$work/teach.json"; exit 1; }
  grep -q '"result": "Taught .sneaky. from 3 clips in' "$work/teach.json" &&
    grep -q "\"model_path\": \"$taught\"" "$work/teach.json" &&
    grep -q '"style_a": "sneaky"' "$work/teach.json" ||
    { echo "teach: the taught model is not loaded with sneaky as style A"; cat "$work/teach.json"; exit 1; }
  grep -q '"styles": \[[^]]*"normal",\s*"sneaky",\s*"youthful"' <(tr -d '\n' <"$work/teach.json") ||
    { echo "teach: sneaky is not in the style list"; cat "$work/teach.json"; exit 1; }
  grep -q "\"reference_files\": \[\s*\"$teach_shared/bandai1/styles/dataset-1_walk_angry_001.bvh\"" \
    <(tr -d '\n' <"$work/teach.json") ||
    { echo "teach: the teaching clips are not the references"; cat "$work/teach.json"; exit 1; }
  test "$(ls -A "$work/taught")" = "$(basename "$taught")" ||
    { echo "teach: expected only the taught model"; ls -la "$work/taught"; exit 1; }
  "$checker" --status "$work/teach.json" --screenshot "$work/teach_progress.png" \
    --motion "$work/taught_sneaky.bvh"
  grep -q "\"model_path\": \"$taught\"" "$work/config_teach/settings.json" ||
    { echo "teach: the taught model is not remembered"; cat "$work/config_teach/settings.json"; exit 1; }
  # The next start reopens the taught model. Names refused (one the model now has, one with a
  # '.'); a teach that fails (no such neutral folder) and one cancelled at its first step write
  # nothing and leave the model loaded.
  {
    echo "open $(echo "$teach_clips" | head -1)"
    cat <<SCRIPT
style sneaky
teach Sneaky
teach bad.name
teach-steps 400
teach-neutral-takes 4
teach-neutral $work/no_such_folder
teach-output $work/taught/failed.model
teach failing
wait
teach-neutral $teach_shared/bandai2/train
teach-output $work/taught/cancelled.model
teach cancelled
teach-wait-step 1
teach-cancel
wait
quit
SCRIPT
  } >"$work/teach_again.script"
  rc=0
  STYLEERD_STUDIO_CONFIG_DIR=$work/config_teach xvfb-run -a -s "-screen 0 1280x800x24" "$studio" \
    --script "$work/teach_again.script" --status "$work/teach_again.json" \
    2>"$work/teach_again.log" || rc=$?
  test "$rc" = 1 || { echo "teach again: exit code $rc, expected 1 (three failures)"; cat "$work/teach_again.json"; exit 1; }
  grep -q '"script_failures": 3' "$work/teach_again.json" &&
    grep -q '"last_error": "Teaching .failing. failed: .*no_such_folder' "$work/teach_again.json" ||
    { echo "teach again: the failure does not say why"; cat "$work/teach_again.json"; exit 1; }
  grep -q "teach_again.script:3: The model already has a style 'sneaky'" "$work/teach_again.log" &&
    grep -q "teach_again.script:4: The name may hold only letters, digits, '-' and '_' (not '.')" \
      "$work/teach_again.log" ||
    { echo "teach again: the refused names"; cat "$work/teach_again.log"; exit 1; }
  grep -q '"result": "Cancelled after' "$work/teach_again.json" &&
    grep -q "\"model_path\": \"$taught\"" "$work/teach_again.json" &&
    grep -q '"style_a": "sneaky"' "$work/teach_again.json" ||
    { echo "teach again: not the taught model after the cancel"; cat "$work/teach_again.json"; exit 1; }
  test "$(ls -A "$work/taught")" = "$(basename "$taught")" ||
    { echo "teach again: a failed or cancelled teach left a file"; ls -la "$work/taught"; exit 1; }
fi

# Nothing cut off: at 1280x800, 1920x1080 and a narrow window, with a two-style mix (the
# longest viewport label), the longest content name and the Export and Log windows open, every
# label checked against the width it is given fits (the status lists any that did not).
for size in "1280 800" "1920 1080" "900 640"; do
  set -- $size
  cat >"$work/layout.script" <<SCRIPT
window $1 $2
demo
content raise-up-right-hand
style exhausted
style-b masculine
mix 0.5
show export
show log
show mapping
play 3
screenshot $work/layout_$1x$2.png
quit
SCRIPT
  xvfb-run -a -s "-screen 0 1920x1080x24" "$studio" --script "$work/layout.script" \
    --status "$work/layout_$1.json"
  grep -q '"clipped_labels": \[\]' "$work/layout_$1.json" ||
    { echo "layout $1x$2: text is cut off:"; grep -A8 clipped_labels "$work/layout_$1.json"; exit 1; }
done

# Undo and redo: two alpha edits, one undone then done again, one undone; the Edit menu's
# label names the step. Needs no model (alpha is an edit either way).
cat >"$work/undo.script" <<SCRIPT
demo
alpha 0.3
alpha 0.6
undo
redo
undo
quit
SCRIPT
xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/undo.script" \
  --status "$work/undo.json"
grep -q '"alpha": 0.3' "$work/undo.json" || { echo "undo: alpha is not back at 0.3"; cat "$work/undo.json"; exit 1; }
grep -q '"redo_steps": 1' "$work/undo.json" || { echo "undo: expected one step to redo"; exit 1; }
grep -q '"undo_steps": 1' "$work/undo.json" || { echo "undo: expected one step left to undo"; exit 1; }
grep -q '"undo_label": "alpha 0.30"' "$work/undo.json" ||
  { echo "undo: the step is not named after the edit"; cat "$work/undo.json"; exit 1; }
# The session's look persists: the next start reads alpha 0.3 back.
grep -q '"alpha": 0.30*[0-9]*,' "$work/config/settings.json" ||
  { echo "session: alpha was not saved"; cat "$work/config/settings.json"; exit 1; }

# Skinned meshes. Our textured fixture always; a skin that cannot be loaded falls back to bones
# with a warning (not an error); CesiumMan from the shared interchange files when present: its
# mesh must cover far more of the input viewport than its bones do.
data_dir=$(cd "$(dirname "$0")/../../data" && pwd)
# (With a model these 2-joint fixtures fail to stylize, which is an error of its own.)
cat >"$work/fallback.script" <<SCRIPT
open $data_dir/gltf/textured_bad_image.gltf
play 2
quit
SCRIPT
xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/fallback.script" \
  --status "$work/fallback.json"
grep -q '"input_mesh_problem": ".*textured_bad_image.gltf: image 0 .*cannot be decoded' \
  "$work/fallback.json" || { echo "mesh: the failed skin is not reported"; cat "$work/fallback.json"; exit 1; }
grep -q '"input_mesh_triangles": 0' "$work/fallback.json" ||
  { echo "mesh: a failed skin must leave no mesh"; exit 1; }
grep -q '"last_error": ".*cannot be decoded' "$work/fallback.json" &&
  { echo "mesh: a failed skin must be a warning, not an error"; exit 1; }
cat >"$work/mesh.script" <<SCRIPT
open $data_dir/gltf/textured_skin.gltf
play 2
quit
SCRIPT
xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/mesh.script" \
  --status "$work/mesh.json"
grep -q '"input_mesh_triangles": 2' "$work/mesh.json" ||
  { echo "mesh: the fixture's quad was not loaded"; cat "$work/mesh.json"; exit 1; }
grep -q '"mesh_triangles_drawn": [1-9]' "$work/mesh.json" ||
  { echo "mesh: no mesh triangle was drawn"; cat "$work/mesh.json"; exit 1; }
shared=${STYLEERD_SHARED_DATA:-$(dirname "$0")/../../../../shared/data}
cesium=$shared/interchange/CesiumMan.gltf
if [ -f "$cesium" ]; then
  cat >"$work/cesium.script" <<SCRIPT
open $cesium
play 10
display mesh
screenshot $work/cesium_mesh.png
display bones
screenshot $work/cesium_bones.png
display mesh+bones
screenshot $work/cesium_both.png
display mesh
quit
SCRIPT
  xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --script "$work/cesium.script" \
    --status "$work/cesium.json"
  "$checker" --status "$work/cesium.json" --mesh "$work/cesium_mesh.png" "$work/cesium_bones.png" \
    "$work/cesium_both.png"
else
  echo "note: $cesium is missing (shared data absent); CesiumMan's mesh not checked"
fi
# --max-fps caps the render rate (the editor's hour-long memory run uses it, RELIABILITY.md):
# 20 frames at most 10 a second take at least 1.9 s; a value that is no rate from 1 to 1000 is
# refused with a message.
cat >"$work/cap.script" <<SCRIPT
demo
measure-fps 20
quit
SCRIPT
xvfb-run -a -s "-screen 0 1280x800x24" "$studio" --max-fps 10 --script "$work/cap.script" \
  --status "$work/cap.json" >"$work/cap.log"
capped=$(sed -n 's/.*"measured_fps": \([0-9.e+-]*\).*/\1/p' "$work/cap.json")
awk -v fps="$capped" 'BEGIN { exit !(fps > 0 && fps <= 10.5) }' ||
  { echo "--max-fps 10: measured $capped fps"; exit 1; }
for bad in "0:0 not in [1, 1000]" "abc:'abc' is not a number" "2000:2000 not in [1, 1000]" \
           "10x:'10x' is not a number"; do
  rc=0
  "$studio" --max-fps "${bad%%:*}" --script "$work/cap.script" 2>"$work/cap_bad.txt" || rc=$?
  test "$rc" = 2 || { echo "--max-fps ${bad%%:*}: exit code $rc, expected 2"; exit 1; }
  grep -qF -- "styleerd-studio: --max-fps: ${bad#*:}" "$work/cap_bad.txt" ||
    { echo "--max-fps ${bad%%:*}: message"; cat "$work/cap_bad.txt"; exit 1; }
done
# The flags' help is generated (no window needed); an unknown flag or a flag without its value
# is refused.
"$studio" --help >"$work/help.txt"
grep -q "^usage: styleerd-studio \[options\] \[FILE...\]" "$work/help.txt" &&
  grep -q -- "^  --max-fps N " "$work/help.txt" && grep -qF "(in [1, 1000])" "$work/help.txt" ||
  { echo "--help:"; cat "$work/help.txt"; exit 1; }
for args in "--bogus:The following argument was not expected: --bogus" \
            "--script:--script needs a value"; do
  rc=0
  "$studio" ${args%%:*} 2>"$work/flag_bad.txt" || rc=$?
  test "$rc" = 2 && grep -qF -- "styleerd-studio: ${args#*:}" "$work/flag_bad.txt" ||
    { echo "${args%%:*}: exit code $rc"; cat "$work/flag_bad.txt"; exit 1; }
done
# Settings persisted beside the private config.
test -s "$work/config/settings.json"
echo "smoke test passed"
