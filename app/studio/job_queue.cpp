#include "app/studio/job_queue.h"

#include <utility>

namespace styleerd::studio {

JobQueue::JobQueue() : worker_([this] { run(); }) {}

JobQueue::~JobQueue() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    jobs_.clear();
  }
  wake_.notify_all();
  worker_.join();
}

void JobQueue::submit(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
}

void JobQueue::post(std::function<void()> result) {
  std::lock_guard<std::mutex> lock(mutex_);
  results_.push_back(std::move(result));
}

int JobQueue::drain() {
  std::deque<std::function<void()>> ready;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ready.swap(results_);
  }
  for (auto& result : ready) result();
  return static_cast<int>(ready.size());
}

bool JobQueue::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return jobs_.empty() && running_ == 0 && results_.empty();
}

void JobQueue::run() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (stop_) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++running_;
    }
    job();
    std::lock_guard<std::mutex> lock(mutex_);
    --running_;
  }
}

}  // namespace styleerd::studio
