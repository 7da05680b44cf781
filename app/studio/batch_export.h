// BatchExport: the editor's "Export all", every take of the clip bin stylized with its own
// settings and written into one folder, on a thread of its own (so the editor's worker stays
// free for the current take) through the same batch runner as `styleerd stylize DIR`. The
// main thread polls progress() and messages() once a frame. Progress is counted in frames
// across every take (StylizePipeline::export_units: prepare, stylize, foot lock and write of
// each), so the bar moves inside a long take. cancel() stops the takes in progress within a
// few dozen frames, wherever they are (prepare, decode, foot lock, the write) and starts no
// other: a take stopped is not written and no file is left half written or replaced (the
// writers write a temporary file and rename it only when complete); the takes written before
// stay.
//
// No window and no GL: unit tests drive it directly.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/model/stylizer_model.h"
#include "core/motion/clip.h"
#include "core/pipeline/batch_plan.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::studio {

// One take to export: its clip, how it is labelled and stylized, and its name in the folder.
struct ExportTake {
  Clip clip;
  std::string path;       // the file it came from ("" for the demo walk): labels by name
  std::string name;       // the output's stem
  std::string extension;  // the input's (".bvh" for the demo)
  LabelRequest labels;
  PipelineSettings settings;
  JointMap joint_map;  // the take's overrides of the joint matching (empty: automatic)
};

class BatchExport {
 public:
  struct Progress {
    size_t total = 0, done = 0;  // takes finished (written, failed or dropped by a cancel)
    size_t written = 0, failed = 0;
    double fraction = 0.0;  // of every take's frames (export_units), 0 to 1
    bool running = false;
    bool cancelled = false;
  };

  BatchExport() = default;
  ~BatchExport();  // cancels and joins
  BatchExport(const BatchExport&) = delete;
  BatchExport& operator=(const BatchExport&) = delete;

  // Plans the outputs (folder/<name><extension>, `extension` "" keeping each take's) and
  // starts. Fails without starting on a refusal (batch_plan.h: two takes with one name, an
  // output that is an input, a folder that is a file) or while an export runs.
  Status start(std::shared_ptr<const StylizerModel> model, LabelDetector detector,
               std::vector<ExportTake> takes, const std::string& folder,
               const std::string& extension, int threads);
  void cancel() { job_->cancel(); }
  Progress progress() const;
  // The lines since the last call: "Exported IN -> OUT", "Export all: NAME failed: why",
  // "Export all: NAME cancelled: OUT not written", and at the end the summary (after a cancel:
  // which takes were written, which were stopped and which never started).
  std::vector<std::string> messages();
  // Waits for the thread (after the last take or a cancel).
  void join();

 private:
  Status export_one(size_t index, StylizePipeline& pipeline);
  std::string summary(double seconds) const;  // under mutex_
  enum class Outcome { kNotStarted, kWritten, kFailed, kCancelled };

  std::shared_ptr<const StylizerModel> model_;
  LabelDetector detector_;
  std::vector<ExportTake> takes_;
  std::vector<BatchItem> items_;
  // The whole export's frames and its cancel; replaced at each start (after the join).
  std::unique_ptr<JobProgress> job_ = std::make_unique<JobProgress>();
  std::vector<Outcome> outcomes_;  // per take, under mutex_
  std::atomic<bool> running_{false};
  std::atomic<size_t> done_{0}, written_{0}, failed_{0};
  mutable std::mutex mutex_;
  std::vector<std::string> messages_;
  std::thread thread_;
};

}  // namespace styleerd::studio
