// BatchPlan: which files a batch stylization reads and what it writes, decided before any work
// so that every refusal comes first (`styleerd stylize DIR_OR_FILES... -o OUT_DIR`, the
// editor's Export all). No model, no LibTorch; it only looks at the file system.
//
//   inputs ...... each file as given, each folder as its .bvh, .gltf and .glb files (by name;
//                 with `recursive` its subfolders' too, keeping their relative folders)
//   outputs ..... OUT_DIR/<relative folder>/<input stem><extension>, the extension the
//                 input's unless one is chosen
//   refusals .... a missing input, a file that is no motion file, a folder without one, the
//                 same file given twice, OUT_DIR an existing non-folder, two inputs that would
//                 write the same output, an output that is one of the inputs, an OUT_DIR
//                 named like a motion file (out.bvh) that does not exist yet
#pragma once

#include <string>
#include <vector>

#include "core/motion/result.h"

namespace styleerd {

// One input of a batch.
struct BatchSource {
  std::string path;       // the file to read ("" for a clip with no file, e.g. the demo walk)
  std::string relative;   // the output's path below OUT_DIR without extension ("walk_001",
                          // "day2/walk_001")
  std::string extension;  // the input's (".bvh"), used when the plan chooses none
};

struct BatchItem {
  std::string input;   // BatchSource::path
  std::string output;  // the file to write
};

// The motion files named by `args` (files and folders), in order: a folder's files sorted by
// name. Errors name the argument: "PATH: no such file or folder", "PATH: not a motion file
// (expected .bvh, .gltf or .glb)", "PATH: no .bvh, .gltf or .glb file in the folder",
// "PATH is given twice".
Result<std::vector<BatchSource>> expand_batch_inputs(const std::vector<std::string>& args,
                                                     bool recursive);

// Each source's output in `out_dir`, with `extension` (".bvh", ".gltf" or ".glb"; "" keeps
// each input's). Refuses (naming the files) an unknown extension, an `out_dir` that exists and
// is no folder, two sources with the same output, and an output that is one of the inputs.
// Creates nothing.
Result<std::vector<BatchItem>> plan_batch_outputs(const std::vector<BatchSource>& sources,
                                                  const std::string& out_dir,
                                                  const std::string& extension);

// ".bvh" for "bvh", "BVH" or ".bvh" (any of .bvh, .gltf, .glb); an error naming the value
// otherwise.
Result<std::string> parse_motion_extension(const std::string& value);

}  // namespace styleerd
