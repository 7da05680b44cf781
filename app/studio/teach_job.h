// TeachJob: the editor's Style > Teach new style (issue 17 item 4). The editor links neither
// LibTorch nor core/train (docs/ARCHITECTURE.md), so teaching runs `styleerd-train teach` as a
// child process and reads its `--progress-lines` output ("progress STEP STEPS", one line a
// step; every other line is the command's own text) on a thread of its own. The main thread
// polls progress() and messages() once a frame.
//
// Files: the child writes a part file beside the output (teach_part_path: a hidden name in the
// same folder), which is renamed to the output only when the command succeeded and the output
// still does not exist; a failed, cancelled or crashed run removes the part file (and the
// command's own checkpoint of it), so no run ever overwrites or removes a model. start()
// refuses an output that exists.
//
// Stopping: stop_and_keep() sends SIGINT, on which the command writes the best state so far
// and exits as after its last step (the run then ends as a success); cancel() sends SIGTERM
// and keeps nothing. The destructor cancels.
//
// No window and no GL: unit tests drive it, with a stand-in for styleerd-train.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/motion/result.h"

namespace styleerd::studio {

inline constexpr int kMaxTeachClips = 20;          // as `styleerd teach`
inline constexpr size_t kMaxStyleNameLength = 32;  // the editor's lists stay readable
inline constexpr int kDefaultTeachSteps = 400;     // the command's default (TeachOptions::steps)

// "" when `name` can be a new style of a model with `styles`, else why not: empty, too long,
// characters other than letters, digits, '-' and '_' (as `styleerd teach`), or already one of
// `styles` (in any case of letters: "Angry" beside "angry" would be two styles that read alike).
std::string style_name_problem(const std::string& name, const std::vector<std::string>& styles);

// Where a taught model goes by default: beside `model_path`, "<stem>_<name>.model".
std::string taught_model_path(const std::string& model_path, const std::string& name);

// The part file the child writes for `out_path`: ".<file name>.teaching" in the same folder.
std::string teach_part_path(const std::string& out_path);

// The offline tools binary: $STYLEERD_TRAIN when set, else `styleerd-train` beside the editor,
// or in the build tree's app/cli/ (build/app/studio/styleerd-studio next to
// build/app/cli/styleerd-train), else the first on $PATH; "" when none is executable.
std::string find_offline_tools(const std::string& executable_path);

struct TeachRequest {
  std::string tools;               // styleerd-train (find_offline_tools)
  std::string name;                // the new style
  std::vector<std::string> clips;  // 1 to kMaxTeachClips motion files
  std::string model_path;          // the model to start from
  std::string out_path;            // the taught model (must not exist)
  std::string neutral_dir;         // "": the command's default (the shared bandai2/train)
  int steps = kDefaultTeachSteps;
  int neutral_takes = 0;  // neutral takes read from the folder; 0: the command's default (120)
};

// The child's command line, argv[0] first: tools teach --name NAME --model MODEL -o PART
// --steps N [--neutral DIR] [--neutral-takes N] --progress-lines CLIP... (clips made absolute, so
// none reads as a flag).
std::vector<std::string> teach_command(const TeachRequest& request);

// "progress 12 400" -> {12, 400}; nullopt for every other line (and for 0 steps, a step past
// the last, trailing words).
struct TeachStep {
  int step = 0, steps = 0;
};
std::optional<TeachStep> parse_progress_line(const std::string& line);

class TeachJob {
 public:
  struct Progress {
    bool running = false;
    bool finished = false;  // a run ended since start(); ok, cancelled or failed below
    bool ok = false;        // the taught model is at out_path
    bool cancelled = false;
    bool stopped = false;  // stop_and_keep() ended it early (the best so far was kept)
    int step = 0, steps = 0;
    double first_step_seconds = 0.0;  // when step 1 was done (the rest before it is loading)
    std::string status;               // the command's last line of text
    std::string error;                // why it failed ("" when ok or cancelled)
    double seconds = 0.0;
    // Seconds left at the rate of the steps after the first; < 0 until two steps are done.
    double seconds_left() const;
  };

  TeachJob() = default;
  ~TeachJob();  // cancels a run and waits for it
  TeachJob(const TeachJob&) = delete;
  TeachJob& operator=(const TeachJob&) = delete;

  // Starts the child. Refused, starting nothing: a run in progress, no tools, no clips or more
  // than kMaxTeachClips, a clip that is not a file, a bad name (style_name_problem with no
  // styles), an output that exists or whose folder does not.
  Status start(TeachRequest request);
  void stop_and_keep();
  void cancel();
  Progress progress() const;
  // The command's lines of text (not its progress lines) since the last call.
  std::vector<std::string> messages();
  const TeachRequest& request() const { return request_; }
  // Waits for the run's thread (after the end or a stop).
  void join();

 private:
  void read_child(int fd);
  void finish(int wait_status);
  void signal_child(int signal);

  TeachRequest request_;
  std::string part_path_;
  std::chrono::steady_clock::time_point started_;
  mutable std::mutex mutex_;
  pid_t pid_ = -1;  // while the child is not reaped
  Progress progress_;
  bool cancel_requested_ = false, stop_requested_ = false;
  std::vector<std::string> messages_;
  std::string command_error_;  // the command's last "styleerd teach: WHY"
  std::thread thread_;
};

}  // namespace styleerd::studio
