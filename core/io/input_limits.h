// The limits every reader puts on an untrusted file, so that no input can exhaust the stack,
// the memory or the user's patience (issue 16; docs/RELIABILITY.md lists them). Each is far
// above what real files need: a 100k-frame clip, a 500-joint rig, a 100 MB glTF.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace styleerd {

// Joints of one skeleton (BVH joints, glTF skeleton nodes).
inline constexpr int kMaxJoints = 10'000;
// Nodes of one glTF document.
inline constexpr int kMaxGltfNodes = 200'000;
// Frames of one clip, and frames x joints (100k frames of a 1000-joint rig).
inline constexpr int64_t kMaxFrames = 1'000'000;
inline constexpr int64_t kMaxFrameJoints = 100'000'000;
// Frame rates a clip may have, and its longest duration: kMaxFrames at 30 fps (9 h 15 min), so
// that resampling to the model's 30 fps never makes more than kMaxFrames.
inline constexpr double kMinFps = 1.0;
inline constexpr double kMaxFps = 1000.0;
inline constexpr double kMaxDurationSeconds = kMaxFrames / 30.0;
// Nesting of JSON arrays and objects (glTF, joint maps, model metadata); real files nest
// under 10 levels.
inline constexpr int kMaxJsonDepth = 128;

// "" when text's arrays and objects nest at most max_depth deep, else the problem (with the
// byte offset where the limit is passed). Strings are skipped, so brackets inside them do not
// count. Run before a recursive JSON parser sees the text.
std::string json_nesting_problem(std::string_view text, int max_depth = kMaxJsonDepth);

}  // namespace styleerd
