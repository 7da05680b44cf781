#include "core/pipeline/batch_runner.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <new>
#include <string>
#include <thread>
#include <vector>

namespace styleerd {

namespace {

Status run_item(const BatchWork& work, size_t item) {
  try {
    return work(item);
  } catch (const std::bad_alloc&) {
    return Error{"out of memory"};
  } catch (const std::exception& e) {
    return Error{std::string("unexpected error: ") + e.what()};
  }
}

}  // namespace

int default_batch_threads() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

BatchCounts run_batch(size_t count, int threads, const std::function<BatchWork()>& make_work,
                      const std::function<void(size_t item, const Status& status)>& done,
                      const std::atomic<bool>* cancel) {
  BatchCounts counts;
  if (count == 0) return counts;
  std::atomic<size_t> next{0};
  std::mutex report;
  auto loop = [&] {
    const BatchWork work = make_work();
    while (!(cancel && cancel->load())) {
      const size_t item = next.fetch_add(1);
      if (item >= count) break;
      const Status status = run_item(work, item);
      std::lock_guard<std::mutex> lock(report);
      ++counts.done;
      if (!status) ++counts.failed;
      if (done) done(item, status);
    }
  };
  const size_t pool = std::clamp<size_t>(static_cast<size_t>(std::max(threads, 1)), 1, count);
  std::vector<std::thread> workers;
  for (size_t t = 1; t < pool; ++t) workers.emplace_back(loop);
  loop();  // this thread is one of the pool
  for (std::thread& w : workers) w.join();
  return counts;
}

}  // namespace styleerd
