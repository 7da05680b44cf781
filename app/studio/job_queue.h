// JobQueue: one worker thread for long work (loading, stylizing, exporting) and a queue of
// results that the main thread drains once per frame (Tracy's RunQueue). Jobs run in the
// order submitted, one at a time, so objects used only by jobs (the Stylizer) need no lock.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace styleerd::studio {

class JobQueue {
 public:
  JobQueue();
  ~JobQueue();  // finishes the running job, drops the queued ones, joins the worker
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  // Runs job on the worker thread.
  void submit(std::function<void()> job);
  // From a job: runs result on the main thread at the next drain().
  void post(std::function<void()> result);
  // Main thread: runs every posted result. Returns how many ran.
  int drain();
  // True when no job is queued or running and no result waits to be drained.
  bool idle() const;

 private:
  void run();
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  std::deque<std::function<void()>> results_;
  int running_ = 0;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace styleerd::studio
