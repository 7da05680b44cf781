#include "core/motion/job_progress.h"

#include <catch2/catch.hpp>

#include <vector>

using namespace styleerd;

TEST_CASE("JobProgress: reports add up, the fraction stays in [0, 1], a cancel is seen") {
  JobProgress job;
  CHECK(job.fraction() == 0.0);  // no total yet
  job.add_total(10);
  job.report(4);
  job.report(0);
  job.report(-3);  // ignored: progress never goes back
  CHECK(job.done() == 4);
  CHECK(job.fraction() == Approx(0.4));
  job.report(20);
  CHECK(job.fraction() == 1.0);
  CHECK_FALSE(job.cancelled());
  CHECK_FALSE(job.cancel_flag()->load());
  job.cancel();
  CHECK(job.cancelled());
  CHECK(job.cancel_flag()->load());
}

TEST_CASE("JobProgress: a part reports to its parent and stops with it, not the other way") {
  JobProgress batch;
  batch.add_total(100);
  JobProgress take(&batch);
  take.add_total(40);
  take.report(10);
  CHECK(take.done() == 10);
  CHECK(batch.done() == 10);
  CHECK(batch.fraction() == Approx(0.1));
  JobProgress other(&batch);
  other.cancel();
  CHECK(other.cancelled());
  CHECK_FALSE(batch.cancelled());
  CHECK_FALSE(take.cancelled());
  batch.cancel();
  CHECK(take.cancelled());
  CHECK_FALSE(take.cancel_flag()->load());  // its own flag: run_batch watches the batch's
}

TEST_CASE("ProgressSteps: a loop's units arrive in rising reports and all by its end") {
  JobProgress job;
  std::vector<int64_t> seen;
  job.on_report = [&](int64_t done) { seen.push_back(done); };
  job.add_total(1000);
  ProgressSteps steps({&job, 1000}, 100);
  for (int i = 0; i < 100; ++i) REQUIRE(steps.step(i));
  REQUIRE(steps.finish());
  CHECK(job.done() == 1000);
  REQUIRE_FALSE(seen.empty());
  for (size_t i = 1; i < seen.size(); ++i) CHECK(seen[i] > seen[i - 1]);
  CHECK(seen.back() == 1000);
  // Every kCheckEvery steps and the last: 32, 64, 96 and 100 of the 100.
  CHECK(seen.size() == 4);

  // More steps than units, a finish before the loop's end: never more than the part.
  JobProgress small;
  ProgressSteps many({&small, 3}, 1000);
  for (int i = 0; i < 500; ++i) REQUIRE(many.step(i));
  CHECK(small.done() <= 2);
  REQUIRE(many.finish());
  REQUIRE(many.finish());
  CHECK(small.done() == 3);
}

TEST_CASE(
    "ProgressSteps: stops at the first check after a cancel, and with no job checks nothing") {
  JobProgress job;
  job.add_total(640);
  job.on_report = [&](int64_t done) {
    if (done >= 100) job.cancel();  // cancelled while step 100 or so runs
  };
  ProgressSteps steps({&job, 640}, 640);
  int stopped_at = -1;
  for (int i = 0; i < 640; ++i) {
    if (!steps.step(i)) {
      stopped_at = i;
      break;
    }
  }
  CHECK(stopped_at == 127);  // the check after 100: step 128 of 640
  CHECK(job.done() < 640);
  CHECK_FALSE(steps.finish());

  ProgressSteps none({}, 10);
  for (int i = 0; i < 10; ++i) CHECK(none.step(i));
  CHECK(none.finish());

  ProgressPart part{&job, 10};
  CHECK(part.cancelled());
  CHECK(part.sub(4).units == 4);
  CHECK(part.sub(40).units == 10);
  CHECK(part.sub(-1).units == 0);
  CHECK_FALSE(ProgressPart{}.cancelled());
}

TEST_CASE("is_cancelled tells a cancelled job from a failure and from success") {
  CHECK(is_cancelled(Status(cancelled_error())));
  CHECK_FALSE(is_cancelled(Status::Ok()));
  CHECK_FALSE(is_cancelled(Status(Error{"walk.bvh: cancelled by the reader"})));
  CHECK(is_cancelled(Result<int>(cancelled_error())));
  CHECK_FALSE(is_cancelled(Result<int>(3)));
  CHECK_FALSE(is_cancelled(Result<int>(Error{"x"})));
}
