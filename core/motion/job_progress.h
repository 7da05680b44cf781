// JobProgress: how far a long job has got and whether it should stop, shared by the thread
// that runs the job and the one that shows it (the editor's progress bars and Cancel).
//
// Units are frames of the clip the job is about: each long step (a stylizer's prepare, the
// decode, the foot lock, retargeting back, a writer) is given a part of the job's units
// (ProgressPart) and reports them as its loop goes, a loop over other frames (the model's rate,
// joints) scaled to them, so a job's total is known before it starts
// (StylizePipeline::export_units) and done() rises to it, never back. A step checks cancelled()
// every kCheckEvery iterations of its loop and then stops with cancelled_error(): nothing is
// written (writers write a temporary file that is dropped), and is_cancelled() tells that
// result apart from a failure. A step given no JobProgress (the default) reports nothing and
// checks nothing: one test of a null pointer per loop iteration.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "core/motion/result.h"

namespace styleerd {

// The message of a cancelled job's result: a status, not a problem of any file.
inline constexpr const char* kCancelledMessage = "cancelled";
inline Error cancelled_error() { return Error{kCancelledMessage}; }
inline bool is_cancelled(const Status& status) {
  return !status.ok() && status.error() == kCancelledMessage;
}
template <typename T>
bool is_cancelled(const Result<T>& result) {
  return !result.ok() && result.error() == kCancelledMessage;
}

class JobProgress {
 public:
  JobProgress() = default;
  // A part of a bigger job (one take of a batch): what it reports counts for the parent too,
  // and it is cancelled when the parent is.
  explicit JobProgress(JobProgress* parent) : parent_(parent) {}
  JobProgress(const JobProgress&) = delete;
  JobProgress& operator=(const JobProgress&) = delete;

  // The units the whole job will report (add them before it starts).
  void add_total(int64_t units) { total_.fetch_add(units, std::memory_order_relaxed); }
  int64_t total() const { return total_.load(std::memory_order_relaxed); }
  int64_t done() const { return done_.load(std::memory_order_relaxed); }
  // done / total, in [0, 1]; 0 while there is no total.
  double fraction() const {
    const int64_t t = total();
    return t > 0 ? std::clamp(static_cast<double>(done()) / static_cast<double>(t), 0.0, 1.0) : 0.0;
  }

  // Any thread: the job stops at its next check.
  void cancel() { cancel_.store(true, std::memory_order_relaxed); }
  bool cancelled() const {
    return cancel_.load(std::memory_order_relaxed) || (parent_ && parent_->cancelled());
  }
  // The flag itself (run_batch's cancel): this job's own, not its parent's.
  const std::atomic<bool>* cancel_flag() const { return &cancel_; }

  // The job's thread: `units` more are done.
  void report(int64_t units) {
    if (units <= 0) return;
    const int64_t now = done_.fetch_add(units, std::memory_order_relaxed) + units;
    if (parent_) parent_->report(units);
    if (on_report) on_report(now);
  }
  // Called on the job's thread after every report with done() (tests: cancel at frame k,
  // record that the reports rise).
  std::function<void(int64_t done)> on_report;

 private:
  JobProgress* parent_ = nullptr;
  std::atomic<int64_t> total_{0}, done_{0};
  std::atomic<bool> cancel_{false};
};

// A part of a job: `units` of `job`'s (none when job is null).
struct ProgressPart {
  JobProgress* job = nullptr;
  int64_t units = 0;
  bool cancelled() const { return job && job->cancelled(); }
  // The first `share` units of this part, as a part of their own (the caller reports the rest
  // itself or gives it to another sub-part).
  ProgressPart sub(int64_t share) const { return {job, std::clamp<int64_t>(share, 0, units)}; }
};

// A loop of `steps` iterations worth a part's units: after iteration i (0, 1, ... in order),
// step(i) reports the units due so far, every `check_every` iterations (a frame's work: 32;
// a joint's over every frame: 1) and at the last, and returns false once the job is cancelled
// (stop then); finish() reports whatever is left.
class ProgressSteps {
 public:
  static constexpr int64_t kCheckEvery = 32;
  ProgressSteps(ProgressPart part, int64_t steps, int64_t check_every = kCheckEvery)
      : part_(part),
        steps_(std::max<int64_t>(steps, 1)),
        check_every_(std::max<int64_t>(check_every, 1)) {}
  bool step(int64_t i) {
    if (part_.job == nullptr) return true;
    const int64_t n = i + 1;
    if (n % check_every_ != 0 && n < steps_) return true;
    advance_to(std::min(n, steps_) * part_.units / steps_);
    return !part_.job->cancelled();
  }
  // The rest of the part's units; false when the job is cancelled.
  bool finish() {
    if (part_.job == nullptr) return true;
    advance_to(part_.units);
    return !part_.job->cancelled();
  }

 private:
  void advance_to(int64_t units) {
    if (units > reported_) part_.job->report(units - reported_);
    reported_ = std::max(reported_, units);
  }
  ProgressPart part_;
  int64_t steps_;
  int64_t check_every_;
  int64_t reported_ = 0;
};

}  // namespace styleerd
