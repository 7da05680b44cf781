// run_batch: every item once, one worker per thread, reports serialised, failures counted,
// exceptions caught, and cancel stopping before the next item.
#include "core/pipeline/batch_runner.h"

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

using namespace styleerd;

TEST_CASE("run_batch: nothing to do, and more threads than items") {
  int made = 0;
  BatchCounts c = run_batch(0, 4,
                            [&] {
                              ++made;
                              return BatchWork([](size_t) { return Status::Ok(); });
                            },
                            {});
  CHECK(c.done == 0);
  CHECK(made == 0);

  std::atomic<int> workers{0};
  c = run_batch(2, 8,
                [&] {
                  ++workers;
                  return BatchWork([](size_t) { return Status::Ok(); });
                },
                {});
  CHECK(c.done == 2);
  CHECK(workers.load() <= 2);
}

TEST_CASE("run_batch: every item exactly once on several threads, failures counted") {
  constexpr size_t kItems = 200;
  std::vector<std::atomic<int>> runs(kItems);
  std::mutex m;
  std::set<std::thread::id> threads;
  std::vector<size_t> reported;
  bool overlapping = false;
  std::atomic<int> in_report{0};
  const BatchCounts c = run_batch(
      kItems, 4,
      [&] {
        return BatchWork([&](size_t i) -> Status {
          {
            std::lock_guard<std::mutex> lock(m);
            threads.insert(std::this_thread::get_id());
          }
          ++runs[i];
          std::this_thread::sleep_for(std::chrono::microseconds(50));
          if (i % 10 == 3) return Error{"item " + std::to_string(i) + " is bad"};
          return Status::Ok();
        });
      },
      [&](size_t i, const Status& s) {
        if (in_report.fetch_add(1) != 0) overlapping = true;
        reported.push_back(i);
        CHECK(s.ok() == (i % 10 != 3));
        if (!s) CHECK_THAT(s.error(), Catch::Contains(std::to_string(i)));
        in_report.fetch_sub(1);
      });
  CHECK(c.done == kItems);
  CHECK(c.failed == kItems / 10);
  for (size_t i = 0; i < kItems; ++i) CHECK(runs[i].load() == 1);
  CHECK(reported.size() == kItems);
  CHECK_FALSE(overlapping);
  CHECK(threads.size() > 1);
}

TEST_CASE("run_batch: an exception is the item's error, and cancel starts nothing more") {
  BatchCounts c = run_batch(
      3, 1,
      [] {
        return BatchWork([](size_t i) -> Status {
          if (i == 1) throw std::runtime_error("boom");
          return Status::Ok();
        });
      },
      [](size_t i, const Status& s) {
        if (i == 1) CHECK_THAT(s.error(), Catch::Contains("boom"));
      });
  CHECK(c.done == 3);
  CHECK(c.failed == 1);

  std::atomic<bool> cancel{false};
  std::vector<size_t> ran;
  c = run_batch(
      10, 1,
      [&] {
        return BatchWork([&](size_t i) -> Status {
          ran.push_back(i);
          if (i == 2) cancel = true;  // as the editor's Cancel, during the third item
          return Status::Ok();
        });
      },
      {}, &cancel);
  CHECK(c.done == 3);
  CHECK(ran == std::vector<size_t>{0, 1, 2});
  CHECK(default_batch_threads() >= 1);
}
