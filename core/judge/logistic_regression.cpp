#include "core/judge/logistic_regression.h"

#include <algorithm>
#include <cmath>

namespace styleerd {

namespace {

void softmax(std::span<float> v) {
  const float top = *std::max_element(v.begin(), v.end());
  double sum = 0.0;
  for (float& x : v) {
    x = std::exp(x - top);
    sum += x;
  }
  for (float& x : v) x = static_cast<float>(x / sum);
}

Status check_data(std::span<const float> rows, std::span<const int> labels, int dim,
                  int num_classes) {
  if (dim <= 0 || num_classes < 2) return Error{"logistic regression: needs dim > 0, 2+ classes"};
  if (labels.empty()) return Error{"logistic regression: no training rows"};
  if (rows.size() != labels.size() * static_cast<size_t>(dim)) {
    return Error{"logistic regression: " + std::to_string(rows.size()) + " floats for " +
                 std::to_string(labels.size()) + " rows of " + std::to_string(dim)};
  }
  for (int y : labels) {
    if (y < 0 || y >= num_classes) {
      return Error{"logistic regression: label " + std::to_string(y) + " outside [0, " +
                   std::to_string(num_classes) + ")"};
    }
  }
  return Status::Ok();
}

}  // namespace

void LogisticModel::raw_logits(std::span<const float> z, std::span<float> logits) const {
  for (int k = 0; k < num_classes; ++k) {
    const float* w = weights.data() + static_cast<size_t>(k) * dim;
    double s = bias[k];
    for (int d = 0; d < dim; ++d) s += static_cast<double>(w[d]) * z[d];
    logits[k] = static_cast<float>(s);
  }
}

void LogisticModel::probabilities(std::span<const float> z, std::span<float> p) const {
  raw_logits(z, p);
  for (int k = 0; k < num_classes; ++k) p[k] /= temperature;
  softmax(p.subspan(0, static_cast<size_t>(num_classes)));
}

Result<LogisticModel> train_logistic(std::span<const float> rows, std::span<const int> labels,
                                     int dim, int num_classes, const LogisticOptions& options,
                                     double* final_loss) {
  if (Status s = check_data(rows, labels, dim, num_classes); !s) return Error{s.error()};
  const size_t n = labels.size();
  const size_t k_count = static_cast<size_t>(num_classes);
  std::vector<double> class_weight(k_count, 1.0);
  if (options.balance_classes) {
    std::vector<double> counts(k_count, 0.0);
    for (int y : labels) counts[static_cast<size_t>(y)] += 1.0;
    size_t present = 0;
    for (double c : counts) present += c > 0 ? 1 : 0;
    for (size_t k = 0; k < k_count; ++k) {
      class_weight[k] = counts[k] > 0 ? static_cast<double>(n) / (present * counts[k]) : 0.0;
    }
  }
  LogisticModel m;
  m.num_classes = num_classes;
  m.dim = dim;
  const size_t params = k_count * static_cast<size_t>(dim) + k_count;
  std::vector<double> theta(params, 0.0), grad(params), adam_m(params, 0.0), adam_v(params, 0.0);
  std::vector<double> logits(k_count);
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;
  double loss = 0.0;
  for (int it = 1; it <= options.iterations; ++it) {
    std::fill(grad.begin(), grad.end(), 0.0);
    loss = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const float* x = rows.data() + i * dim;
      double top = -1e300;
      for (size_t k = 0; k < k_count; ++k) {
        const double* w = theta.data() + k * dim;
        double s = theta[k_count * dim + k];
        for (int d = 0; d < dim; ++d) s += w[d] * x[d];
        logits[k] = s;
        top = std::max(top, s);
      }
      double sum = 0.0;
      for (double& l : logits) {
        l = std::exp(l - top);
        sum += l;
      }
      const size_t y = static_cast<size_t>(labels[i]);
      const double weight = class_weight[y] / static_cast<double>(n);
      loss -= weight * std::log(std::max(1e-300, logits[y] / sum));
      for (size_t k = 0; k < k_count; ++k) {
        const double g = weight * (logits[k] / sum - (k == y ? 1.0 : 0.0));
        if (g == 0.0) continue;
        double* gw = grad.data() + k * dim;
        for (int d = 0; d < dim; ++d) gw[d] += g * x[d];
        grad[k_count * dim + k] += g;
      }
    }
    for (size_t p = 0; p < k_count * dim; ++p) {
      loss += 0.5 * options.l2 * theta[p] * theta[p];
      grad[p] += options.l2 * theta[p];
    }
    const double c1 = 1.0 - std::pow(kBeta1, it), c2 = 1.0 - std::pow(kBeta2, it);
    for (size_t p = 0; p < params; ++p) {
      adam_m[p] = kBeta1 * adam_m[p] + (1 - kBeta1) * grad[p];
      adam_v[p] = kBeta2 * adam_v[p] + (1 - kBeta2) * grad[p] * grad[p];
      theta[p] -= options.learning_rate * (adam_m[p] / c1) / (std::sqrt(adam_v[p] / c2) + kEps);
    }
  }
  m.weights.assign(theta.begin(), theta.begin() + static_cast<long>(k_count * dim));
  m.bias.assign(theta.begin() + static_cast<long>(k_count * dim), theta.end());
  if (final_loss) *final_loss = loss;
  return m;
}

Result<float> fit_temperature(const LogisticModel& model, std::span<const float> rows,
                              std::span<const int> labels) {
  if (Status s = check_data(rows, labels, model.dim, model.num_classes); !s)
    return Error{s.error()};
  const size_t n = labels.size();
  std::vector<float> logits(n * static_cast<size_t>(model.num_classes));
  for (size_t i = 0; i < n; ++i) {
    model.raw_logits(
        rows.subspan(i * model.dim, static_cast<size_t>(model.dim)),
        std::span(logits).subspan(i * model.num_classes, static_cast<size_t>(model.num_classes)));
  }
  auto nll = [&](double log_t) {
    const double t = std::exp(log_t);
    double total = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const float* l = logits.data() + i * model.num_classes;
      double top = -1e300;
      for (int k = 0; k < model.num_classes; ++k) top = std::max(top, l[k] / t);
      double sum = 0.0;
      for (int k = 0; k < model.num_classes; ++k) sum += std::exp(l[k] / t - top);
      total -= l[labels[i]] / t - top - std::log(sum);
    }
    return total / static_cast<double>(n);
  };
  // Golden-section search; the NLL is unimodal in log T for fixed logits.
  double a = std::log(0.05), b = std::log(20.0);
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = nll(c), fd = nll(d);
  for (int it = 0; it < 60; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - ratio * (b - a);
      fc = nll(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + ratio * (b - a);
      fd = nll(d);
    }
  }
  return static_cast<float>(std::exp(0.5 * (a + b)));
}

LogisticScore score_logistic(const LogisticModel& model, std::span<const float> rows,
                             std::span<const int> labels) {
  LogisticScore score;
  const size_t n = labels.size();
  if (n == 0 || rows.size() != n * static_cast<size_t>(model.dim)) return score;
  std::vector<float> p(static_cast<size_t>(model.num_classes));
  constexpr int kBins = 10;
  double bin_conf[kBins] = {}, bin_hits[kBins] = {}, bin_count[kBins] = {};
  for (size_t i = 0; i < n; ++i) {
    model.probabilities(rows.subspan(i * model.dim, static_cast<size_t>(model.dim)), p);
    const auto best = std::max_element(p.begin(), p.end());
    const bool hit = best - p.begin() == labels[i];
    score.nll -= std::log(std::max(1e-30f, p[static_cast<size_t>(labels[i])]));
    score.accuracy += hit ? 1.0 : 0.0;
    const int bin = std::min(kBins - 1, static_cast<int>(*best * kBins));
    bin_conf[bin] += *best;
    bin_hits[bin] += hit ? 1.0 : 0.0;
    bin_count[bin] += 1.0;
  }
  for (int b = 0; b < kBins; ++b) {
    if (bin_count[b] > 0) score.calibration_error += std::abs(bin_conf[b] - bin_hits[b]);
  }
  score.nll /= static_cast<double>(n);
  score.accuracy /= static_cast<double>(n);
  score.calibration_error /= static_cast<double>(n);
  return score;
}

}  // namespace styleerd
