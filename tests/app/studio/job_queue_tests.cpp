#include "app/studio/job_queue.h"

#include <chrono>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

using namespace styleerd::studio;

TEST_CASE("JobQueue with nothing to do is idle and drains nothing", "[job_queue]") {
  JobQueue q;
  CHECK(q.idle());
  CHECK(q.drain() == 0);
}

TEST_CASE("JobQueue runs jobs in order off the main thread and returns results", "[job_queue]") {
  JobQueue q;
  const std::thread::id main_id = std::this_thread::get_id();
  std::vector<int> order;
  bool off_main = true;
  for (int i = 0; i < 5; ++i) {
    q.submit([&q, &off_main, &order, main_id, i] {
      if (std::this_thread::get_id() == main_id) off_main = false;
      q.post([&order, i] { order.push_back(i); });
    });
  }
  // Results run only when the main thread drains them.
  int drained = 0;
  for (int tries = 0; tries < 2000 && drained < 5; ++tries) {
    drained += q.drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  CHECK(drained == 5);
  CHECK(off_main);
  CHECK(order == std::vector<int>{0, 1, 2, 3, 4});
  CHECK(q.idle());
}
