#include "core/judge/logistic_regression.h"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

using namespace styleerd;

namespace {

// Three Gaussian blobs in 2D (std 0.5) around (0, 0), (2, 0), (0, 2); labels 0, 1, 2.
void blobs(int per_class, uint32_t seed, std::vector<float>& rows, std::vector<int>& labels) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 0.5f);
  const float centres[3][2] = {{0, 0}, {2, 0}, {0, 2}};
  for (int i = 0; i < per_class; ++i) {
    for (int k = 0; k < 3; ++k) {
      rows.push_back(centres[k][0] + noise(rng));
      rows.push_back(centres[k][1] + noise(rng));
      labels.push_back(k);
    }
  }
}

}  // namespace

TEST_CASE("Logistic regression refuses bad training data", "[logistic]") {
  const std::vector<float> rows = {0, 1, 2, 3};
  const std::vector<int> labels = {0, 1};
  LogisticOptions o;
  CHECK_THAT(train_logistic({}, {}, 2, 2, o).error(), Catch::Contains("no training rows"));
  CHECK_THAT(train_logistic(rows, labels, 2, 1, o).error(), Catch::Contains("2+ classes"));
  CHECK_THAT(train_logistic(rows, labels, 3, 2, o).error(),
             Catch::Contains("4 floats for 2 rows of 3"));
  const std::vector<int> bad = {0, 2};
  CHECK_THAT(train_logistic(rows, bad, 2, 2, o).error(), Catch::Contains("label 2 outside [0, 2)"));
  LogisticModel m;
  m.num_classes = 2;
  m.dim = 2;
  CHECK_FALSE(fit_temperature(m, {}, {}));
}

TEST_CASE("Logistic regression separates blobs, deterministically", "[logistic]") {
  std::vector<float> rows, test_rows;
  std::vector<int> labels, test_labels;
  blobs(100, 1, rows, labels);
  blobs(100, 2, test_rows, test_labels);
  LogisticOptions o;
  double loss = 0.0;
  Result<LogisticModel> m = train_logistic(rows, labels, 2, 3, o, &loss);
  REQUIRE(m);
  CHECK(loss < 0.3);
  // The blobs overlap a little (centres 4 std apart): above 95% on fresh samples.
  CHECK(score_logistic(*m, test_rows, test_labels).accuracy > 0.95);
  std::vector<float> p(3);
  m->probabilities(std::vector<float>{2.0f, 0.0f}, p);
  CHECK(p[1] > 0.9f);
  CHECK(p[0] + p[1] + p[2] == Approx(1.0));
  Result<LogisticModel> again = train_logistic(rows, labels, 2, 3, o);
  REQUIRE(again);
  CHECK(again->weights == m->weights);
  CHECK(again->bias == m->bias);
}

TEST_CASE("Temperature scaling undoes overconfidence", "[logistic]") {
  std::vector<float> rows, held_rows;
  std::vector<int> labels, held_labels;
  blobs(100, 1, rows, labels);
  blobs(100, 3, held_rows, held_labels);
  Result<LogisticModel> m = train_logistic(rows, labels, 2, 3, LogisticOptions{});
  REQUIRE(m);
  Result<float> t0 = fit_temperature(*m, held_rows, held_labels);
  REQUIRE(t0);
  // Logits four times too large: the fitted temperature is four times larger, and the NLL
  // and calibration error come back to what they were.
  LogisticModel sharp = *m;
  for (float& w : sharp.weights) w *= 4.0f;
  for (float& b : sharp.bias) b *= 4.0f;
  const LogisticScore before = score_logistic(sharp, held_rows, held_labels);
  Result<float> t = fit_temperature(sharp, held_rows, held_labels);
  REQUIRE(t);
  CHECK(*t == Approx(4.0f * *t0).epsilon(0.02));
  sharp.temperature = *t;
  const LogisticScore after = score_logistic(sharp, held_rows, held_labels);
  CHECK(after.nll < before.nll);
  CHECK(after.calibration_error < before.calibration_error);
  CHECK(after.accuracy == before.accuracy);
}
