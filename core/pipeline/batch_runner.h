// run_batch: the items of a batch (batch_plan.h) on a pool of threads. Each thread makes its
// own worker first (in practice a Stylizer and a StylizePipeline on one shared, read-only
// StylizerModel: a pipeline is not thread-safe, a model is) and then takes the next item
// until none is left. `styleerd stylize` and the editor's Export all run on it.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

#include "core/motion/result.h"

namespace styleerd {

// One thread's work: item index -> its status. An exception it throws becomes an error.
using BatchWork = std::function<Status(size_t item)>;

struct BatchCounts {
  size_t done = 0;    // items that ran (ok or failed)
  size_t failed = 0;  // of those, how many failed
};

// Runs items [0, count) on `threads` threads (at least one, never more than count). Items are
// started in index order; `done(item, status)` is called once per finished item, one call at a
// time, in the order they finish. Once *cancel is true no further item starts (the running ones
// finish); the items never started get no `done` call. Returns when every thread has stopped.
BatchCounts run_batch(size_t count, int threads, const std::function<BatchWork()>& make_work,
                      const std::function<void(size_t item, const Status& status)>& done,
                      const std::atomic<bool>* cancel = nullptr);

// Threads to use when none are asked for: the machine's hardware threads (at least 1).
int default_batch_threads();

}  // namespace styleerd
