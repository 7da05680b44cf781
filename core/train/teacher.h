// Teaching a trained model a new style from a few clips (issue 17; `styleerd teach`).
//
// Style-ERD keeps each non-neutral style in one residual recurrent branch (with its learned
// initial state) and conditions encoder and decoder on one-hots over the style vocabulary
// (networks.h). A new style is therefore:
//   - add_style(): the model file with NAME inserted into the sorted vocabulary. Every tensor
//     that depends on a style index moves with its style: the branches are renumbered around
//     the new one, and the encoder's and decoder's first layers get one input column more, at
//     the new style's place (the content columns of the encoder move along). The new branch,
//     its initial state and both new columns start as copies of `copy_from`'s, so the taught
//     model starts as that style. Every old style's transfer is unchanged: its weights are
//     the same numbers, and the new column meets a zero weight.
//   - teach_style(): trains only the new branch, its initial state and the two new columns
//     (gradients of every other entry masked, and the old values written back at the end)
//     against the clips, with the trainer's objective restricted to the new style:
//       L_gen = w_rec L_rec(clips, reconstructed as NAME)
//             + w_adv L_adv(neutral windows -> NAME) + w_per L_per + w_content L_content
//     against a critic that gets a new style input (a copy of copy_from's column of its
//     conditioning MLP) and keeps training: clip windows under NAME are real, transfers are
//     fake, and neutral windows under NAME are fakes too (the matching-aware pairs of
//     TrainOptions::w_mismatch), so the transfer is pushed away from neutral towards the
//     clips. Neutral windows come from a folder of neutral takes (bandai2 train/).
//     With w_stats > 0 (the default, 4) a statistics term is added, per content of the clips:
//       w_stats * mean over contents c of |mean_T - mean_C|^2 + |std_T - std_C|^2
//     (averaged over the features), where mean_C, std_C are the per-feature statistics
//     (normalized positions and velocities) of the clips' windows of content c and mean_T,
//     std_T those of the transfers of stats_batch neutral windows of content c drawn every
//     step: a walk is pushed to walk as the clips walk. Contents of the clips that no neutral
//     window has are pooled: the rest of the clips against neutral windows of any content.
// The critic and the content classifier D_C come from the model's training checkpoint when
// it has one (MODEL.ckpt/ or MODEL's name with .ckpt beside it, with the model's
// vocabularies); otherwise D_C is trained on the neutral windows first and the critic starts
// fresh (slower to converge).
//
// Choices, measured where the teacher runs (TeachSummary):
//   - copy_from ("the nearest existing branch"): the style whose transfers of the fixed
//     neutral evaluation windows have per-feature statistics (mean and standard deviation of
//     every normalized position and velocity) closest to the clips' (mean squared
//     difference): style_distance().
//   - a clip's content: its file name's when the name carries a content of the model
//     (dataset-1/2_{content}_{style}_{id}, Xia names), else the content D_C reads most in its
//     windows (highest mean probability): "nearest known content".
//   - the best so far: every eval_every steps, the transfers of the evaluation windows get a
//     style distance to the clips and a D_C content accuracy; the best is the latest state
//     whose content accuracy is at least content_keep times that of the untouched inputs
//     (the highest accuracy while none is). On bandai2 val/ the distance is a poor guide:
//     taught from bandai1's angry walks and run, the state of lowest distance (step 50 of 400)
//     had an FMD against real angry takes of 0.33, the last state 0.19 (docs/RESULTS.md), so
//     the lowest distance is only an option (keep_lowest_distance). Checkpoints write it to
//     out_path + ".ckpt.model" every checkpoint_minutes; the end (or a cancel) writes it to
//     out_path; a failure never writes out_path.
// Clips on any skeleton are mapped as `styleerd stylize` maps them (Stylizer::prepare:
// retarget to the model skeleton, resample to its rate, features).
// Torch-free header.
#pragma once

#include "core/model/offline_only.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/model/model_file.h"
#include "core/motion/result.h"

namespace styleerd {

// `file` with style `name` inserted at its sorted place (see the header comment); the new
// style's weights are copies of style `copy_from`'s (an index into file.styles, not the
// neutral style). Errors: a name that is empty, has characters other than letters, digits,
// '-' and '_', or is already a style; copy_from out of range or neutral; weights that do not
// match the metadata.
Result<ModelFile> add_style(const ModelFile& file, const std::string& name, int copy_from);

// Bounds teach_style holds TeachOptions to (`styleerd teach` declares its flags with them).
inline constexpr int kMinTeachBatchSize = 2;
inline constexpr double kMaxTeachLossWeight = 1000.0;

struct TeachOptions {
  std::string model_path;               // the trained model
  std::string checkpoint_dir;           // "" : beside the model (see the header comment)
  bool use_checkpoint = true;           // false: train D_C and a fresh critic
  std::vector<std::string> clip_paths;  // 1 to 20 motion files (BVH, glTF, GLB)
  // Each clip also taught mirrored left for right (core/motion/mirror.h, on the model
  // skeleton from the model's standing pose), its content's left and right swapped.
  bool mirror = false;
  std::string name;                      // the new style
  std::string neutral_dir;               // folder of neutral takes (labelled as for training)
  std::string neutral_style = "normal";  // their style label in that folder
  std::string out_path;                  // the new model file

  int steps = 400;                    // generator steps
  double time_limit_minutes = 0.0;    // 0: none; otherwise stop (keeping the best) before it
  int batch_size = 32;                // neutral windows per step (as many clip windows)
  int clip_stride_frames = 4;         // between the clips' windows (they are few)
  int max_neutral_files = 120;        // neutral takes read (evenly spread over the folder)
  int eval_windows = 192;             // fixed neutral windows for the best-so-far measure
  int eval_every = 25;                // steps between measures
  double content_keep = 0.97;         // see "the best so far"
  bool keep_last = false;             // the last state, admissible or not
  bool keep_lowest_distance = false;  // the admissible state closest to the clips
  int classifier_epochs = 8;          // D_C's, when there is no checkpoint
  double checkpoint_minutes = 1.0;
  uint64_t seed = 1;
  int num_threads = 2;

  double w_rec = 1.0, w_adv = 1.0, w_per = 1.0;
  double w_content = 32.0;  // chosen on bandai2 val/ (docs/RESULTS.md, "A heavier content term")
  double w_gp = 128.0, w_mismatch = 4.0;
  // The statistics term (see the header comment): weight, and neutral windows per content per
  // step.
  double w_stats = 4.0;  // chosen on bandai2 val/ (docs/RESULTS.md, "Taught styles")
  int stats_batch = 16;
  // With the statistics term, also at a random intensity alpha each step: the transfer's
  // statistics a share alpha of the way from the alpha-0 transfer's to the clips'.
  bool stats_alphas = false;
  double lr_generator = 3e-3, lr_discriminator = 2e-4;  // lr_generator: as w_stats

  bool progress = true;                       // progress line on stderr
  const std::atomic<bool>* cancel = nullptr;  // set (Ctrl+C, the editor): stop, keep the best
  // Called after every step with (step, steps) (the editor's progress bar); may be empty.
  std::function<void(int, int)> on_step;
  std::string command_line;  // recorded in the model's notes
};

struct TeachClip {
  std::string path;
  int frames = 0;   // on the model skeleton, at the model's rate
  int windows = 0;  // training windows
  std::string content;
  std::string content_source;  // "file name" or "nearest known content: D_C reads it in 83%"
};

struct TeachSummary {
  std::string name;
  int style_index = -1;                                         // in the new vocabulary
  std::string copied_from;                                      // the nearest existing style
  std::vector<std::pair<std::string, double>> style_distances;  // every old style, at the start
  std::vector<TeachClip> clips;
  int neutral_takes = 0, neutral_windows = 0;
  bool from_checkpoint = false;  // critic and D_C from the model's checkpoint
  // The statistics term (w_stats > 0): its contents ("(pooled)" for the clips' contents no
  // neutral window has), its value at the first step and its running mean at the last.
  std::vector<std::string> stats_contents;
  double stats_first = 0.0, stats_last = 0.0;
  int steps = 0;  // trained
  int best_step = 0;
  double initial_distance = 0.0, best_distance = 0.0;
  double input_content_accuracy = 0.0, best_content_accuracy = 0.0;
  bool cancelled = false;  // stopped by options.cancel (the best so far was written)
  bool timed_out = false;  // stopped by the time limit
  double seconds = 0.0;
};

Result<TeachSummary> teach_style(const TeachOptions& options);

}  // namespace styleerd
