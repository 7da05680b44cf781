// The flags of `styleerd stylize`, shared by its one-file form (cmd_stylize.cpp) and its batch
// form (cmd_stylize_batch.cpp): parsed once, the style names checked against the model.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "core/io/motion_file.h"
#include "core/model/stylizer.h"
#include "core/motion/retarget.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::cli {

extern const char* const kStylizeHelp;

// What the flags ask for, beside the input and output names.
struct StylizeFlags {
  std::string model_path;
  std::string style_name;
  double alpha = 1.0;
  ReadOptions read_options;  // --animation, --unit (warnings: set per file)
  StyleCurve curve;          // after parse_model_flags
  LabelRequest labels;       // --input-style, --content (file_name: set per file)
  std::optional<JointMap> map;
  bool online = false, foot_lock = true, canonical_rest = false, torch = false;
};

// The flag set of `stylize` (-o is --output).
Args stylize_args(const std::vector<std::string>& argv);

// Prints "styleerd stylize: MESSAGE" and the help to stderr; returns 2.
int stylize_usage_error(const std::string& message);

// The flags that need no model (--style present, --alpha, --animation, --unit); "" or the
// usage error.
std::string parse_plain_flags(const Args& args, StylizeFlags& flags);

// The flags checked against the model (--style, --mix, --input-style, --content) and the files
// they name (--alpha-curve, --map). Returns 0, else the exit code after saying why (2 for a
// bad name, 1 for a file that cannot be read).
int parse_model_flags(const Args& args, const Stylizer& stylizer, StylizeFlags& flags);

// The label detector stored beside the model (motion_judges.txt); none when it is absent, a
// warning when it cannot be read.
LabelDetector detector_beside(const std::string& model_path);

// Sets the LibTorch generator on the stylizer when --torch asks for it; "" or why not.
std::string use_torch_if_asked(const StylizeFlags& flags, const CliContext& context,
                               Stylizer& stylizer);

// The batch form: several inputs, folders, or -o an existing folder (cmd_stylize_batch.cpp).
int run_stylize_batch(const Args& args, StylizeFlags flags, const CliContext& context);

// True when the command line asks for the batch form: more than one input, an input that is a
// folder, or -o naming an existing folder or ending in '/'.
bool is_batch_request(const Args& args);

}  // namespace styleerd::cli
