// Multinomial logistic regression on standardized features (features.h Normalizer) with L2
// regularization, and a temperature for calibrated probabilities (Guo et al. 2017, "On Calibration
// of Modern Neural Networks": one scalar fitted on held-out data by negative log-likelihood). Plain
// C++, deterministic: full-batch Adam from zero weights, no random state.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/motion/result.h"

namespace styleerd {

struct LogisticModel {
  int num_classes = 0, dim = 0;
  std::vector<float> weights;  // num_classes * dim, row per class, on standardized features
  std::vector<float> bias;     // num_classes
  float temperature = 1.0f;    // logits are divided by it

  // Probabilities (softmax of logits / temperature) of a standardized row.
  void probabilities(std::span<const float> z, std::span<float> p) const;
  // The same at temperature 1 (for fitting the temperature).
  void raw_logits(std::span<const float> z, std::span<float> logits) const;
};

struct LogisticOptions {
  double l2 = 1e-3;      // weight decay on the weights (not the bias), per sample
  int iterations = 400;  // full-batch Adam steps
  double learning_rate = 0.05;
  bool balance_classes = true;  // each class weighs the same in the loss
};

// Trains on standardized rows (rows.size() == labels.size() * dim), labels in
// [0, num_classes). Fails on empty data, a bad label or a size mismatch.
Result<LogisticModel> train_logistic(std::span<const float> rows, std::span<const int> labels,
                                     int dim, int num_classes, const LogisticOptions& options,
                                     double* final_loss = nullptr);

// The temperature in [0.05, 20] minimizing the mean negative log-likelihood of `labels`
// (golden-section search on log T). Fails on empty data.
Result<float> fit_temperature(const LogisticModel& model, std::span<const float> rows,
                              std::span<const int> labels);

// Mean negative log-likelihood and accuracy of a model (at its temperature) on rows.
struct LogisticScore {
  double nll = 0.0, accuracy = 0.0;
  // Expected calibration error over 10 equal-width confidence bins (Guo et al. 2017).
  double calibration_error = 0.0;
};
LogisticScore score_logistic(const LogisticModel& model, std::span<const float> rows,
                             std::span<const int> labels);

}  // namespace styleerd
