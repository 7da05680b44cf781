#include "core/judge/motion_judges.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include "core/judge/perturbation.h"

namespace styleerd {

namespace {

// Feature rows of a set of takes with their labels.
struct WindowSet {
  int dim = 0;
  std::vector<float> rows;
  std::vector<int> styles, contents;
  size_t size() const { return styles.size(); }
};

int index_in(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

Status add_windows(const ClipFeatures& f, const MotionJoints& joints, int length, int stride,
                   int style, int content, WindowSet& set) {
  const int used = motion_window_length(f.num_frames, length);
  for (int start : motion_window_starts(f.num_frames, used, stride)) {
    const size_t at = set.rows.size();
    set.rows.resize(at + static_cast<size_t>(set.dim));
    if (Status s = motion_window_features(f, joints, start, used,
                                          std::span(set.rows).subspan(at, set.dim));
        !s)
      return s;
    set.styles.push_back(style);
    set.contents.push_back(content);
  }
  return Status::Ok();
}

// The plausible turning of a content: from half its training takes' least peak turn (when
// they all turn more than 10 degrees; else from 0) to 1.5 times their most plus 10 degrees.
constexpr double kTurnSlackBelow = 0.5, kTurnSlackAbove = 1.5, kTurnSlackDegrees = 10.0;

std::string where(const JudgeTake& t) {
  return t.model_clip && !t.model_clip->name.empty() ? t.model_clip->name : std::string("a take");
}

// The clip's windows (and short windows), clean and perturbed copies, into `set`.
Status take_windows(const JudgeTake& take, const MotionJoints& joints, const MotionJudgeOptions& o,
                    int copies, std::mt19937& rng, int style, int content, WindowSet& set,
                    double* clean_turn_degrees = nullptr) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int copy = 0; copy <= copies; ++copy) {
    Clip clip = *take.model_clip;
    // copy 0 clean; 1 noise and blur; 2 noise or blur alone, alternating.
    const bool noise = copy == 1 || (copy >= 2 && copy % 2 == 0);
    const bool blur = copy == 1 || (copy >= 2 && copy % 2 == 1);
    if (copy > 0 && noise) clip = add_rotation_noise(clip, 0.5f + 2.0f * unit(rng), rng());
    if (copy > 0 && blur) clip = blur_clip(clip, rng() % 2 ? 5 : 3);
    Result<ClipFeatures> f = extract_features(clip);
    if (!f) return Error{where(take) + ": " + f.error()};
    if (copy == 0 && clean_turn_degrees) {
      *clean_turn_degrees = peak_turn_degrees(*f, o.window_frames);
    }
    if (Status s = add_windows(*f, joints, o.window_frames, o.stride_frames, style, content, set);
        !s)
      return Error{where(take) + ": " + s.error()};
    if (f->num_frames > o.short_window_frames && o.short_window_frames < o.window_frames) {
      if (Status s = add_windows(*f, joints, o.short_window_frames, o.short_window_frames, style,
                                 content, set);
          !s)
        return Error{where(take) + ": " + s.error()};
    }
  }
  return Status::Ok();
}

void standardize_all(const Normalizer& s, WindowSet& set) {
  for (size_t i = 0; i < set.size(); ++i) {
    s.normalize(std::span(set.rows).subspan(i * set.dim, static_cast<size_t>(set.dim)));
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

// Root mean square z-distance of a standardized row to the nearest group (per-group mean and
// std of the standardized training rows).
double nearest_group_distance(std::span<const float> z, const std::vector<std::vector<float>>& mean,
                              const std::vector<std::vector<float>>& std) {
  double best = 1e300;
  for (size_t c = 0; c < mean.size(); ++c) {
    double sum = 0.0;
    for (size_t d = 0; d < z.size(); ++d) {
      const double e = (z[d] - mean[c][d]) / std[c][d];
      sum += e * e;
    }
    best = std::min(best, std::sqrt(sum / static_cast<double>(z.size())));
  }
  return best;
}

std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f%%", 100.0 * share);
  return text;
}

}  // namespace

int MotionJudges::find_style(const std::string& name) const {
  return index_in(style_.classes, name);
}
int MotionJudges::find_content(const std::string& name) const {
  return index_in(content_.classes, name);
}

Status MotionJudges::finish() {
  Result<MotionJoints> j = MotionJoints::find(joint_names_);
  if (!j) return Error{j.error()};
  joints_ = *j;
  return Status::Ok();
}

Result<MotionJudges> MotionJudges::train(const std::vector<JudgeTake>& train,
                                         const std::vector<JudgeTake>& held_out,
                                         const MotionJudgeOptions& o,
                                         const std::function<void(const std::string&)>& log) {
  const auto started = std::chrono::steady_clock::now();
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  if (train.empty()) return Error{"motion judges: no training takes"};
  if (held_out.empty()) return Error{"motion judges: no held-out takes to calibrate on"};
  if (o.window_frames < kMinMotionWindowFrames || o.stride_frames < 1 ||
      o.short_window_frames < kMinMotionWindowFrames || o.augmented_copies < 0) {
    return Error{"motion judges: bad window options"};
  }
  for (const std::vector<JudgeTake>* set : {&train, &held_out}) {
    for (const JudgeTake& t : *set) {
      if (!t.model_clip) return Error{"motion judges: a take without a clip"};
    }
  }
  MotionJudges judges;
  judges.joint_names_ = train.front().model_clip->skeleton.names;
  if (Status s = judges.finish(); !s) return Error{where(train.front()) + ": " + s.error()};
  judges.window_frames_ = o.window_frames;
  judges.stride_frames_ = o.stride_frames;
  judges.min_confidence_ = o.min_confidence;
  std::set<std::string> style_set, content_set;
  for (const JudgeTake& t : train) {
    if (t.model_clip->skeleton.names != judges.joint_names_) {
      return Error{where(t) + ": not on the same skeleton as the other takes"};
    }
    style_set.insert(t.style);
    content_set.insert(t.content);
  }
  judges.style_.classes.assign(style_set.begin(), style_set.end());
  judges.content_.classes.assign(content_set.begin(), content_set.end());
  if (judges.styles().size() < 2 || judges.contents().size() < 2) {
    return Error{"motion judges: the training takes need 2 or more styles and contents"};
  }
  for (const JudgeTake& t : held_out) {
    if (judges.find_style(t.style) < 0 || judges.find_content(t.content) < 0) {
      return Error{where(t) + ": label '" + t.style + "' / '" + t.content +
                   "' is not among the training takes'"};
    }
    if (t.model_clip->skeleton.names != judges.joint_names_) {
      return Error{where(t) + ": not on the training takes' skeleton"};
    }
  }

  const int dim = motion_feature_dim();
  std::mt19937 rng(o.seed);
  WindowSet train_set, held_set, held_perturbed;
  train_set.dim = held_set.dim = held_perturbed.dim = dim;
  const size_t num_contents = judges.contents().size();
  judges.turn_min_deg_.assign(num_contents, 1e9f);
  judges.turn_max_deg_.assign(num_contents, 0.0f);
  for (const JudgeTake& t : train) {
    const int content = judges.find_content(t.content);
    double turn = 0.0;
    if (Status s = take_windows(t, judges.joints_, o, o.augmented_copies, rng,
                                judges.find_style(t.style), content, train_set, &turn);
        !s)
      return Error{s.error()};
    float& lo = judges.turn_min_deg_[static_cast<size_t>(content)];
    float& hi = judges.turn_max_deg_[static_cast<size_t>(content)];
    lo = std::min(lo, static_cast<float>(turn));
    hi = std::max(hi, static_cast<float>(turn));
  }
  for (const JudgeTake& t : held_out) {
    if (Status s = take_windows(t, judges.joints_, o, 0, rng, judges.find_style(t.style),
                                judges.find_content(t.content), held_set);
        !s)
      return Error{s.error()};
    if (Status s = take_windows(t, judges.joints_, o, 1, rng, judges.find_style(t.style),
                                judges.find_content(t.content), held_perturbed);
        !s)
      return Error{s.error()};
  }
  say("motion judges: " + std::to_string(train_set.size()) + " training windows (" +
      std::to_string(train.size()) + " takes with " + std::to_string(o.augmented_copies) +
      " perturbed copies each), " + std::to_string(held_set.size()) + " held-out windows");
  if (train_set.size() == 0) return Error{"motion judges: the training takes hold no window"};
  if (held_set.size() == 0) return Error{"motion judges: the held-out takes hold no window"};

  judges.standardizer_ = Normalizer::fit(train_set.rows, dim);
  standardize_all(judges.standardizer_, train_set);
  standardize_all(judges.standardizer_, held_set);
  standardize_all(judges.standardizer_, held_perturbed);

  std::string summary;
  for (MotionLabel label : {MotionLabel::kStyle, MotionLabel::kContent}) {
    const bool style = label == MotionLabel::kStyle;
    MotionClassifier& c = style ? judges.style_ : judges.content_;
    const std::vector<int>& y = style ? train_set.styles : train_set.contents;
    // The content judge does not see held posture (is_held_posture_feature): zero columns
    // keep zero weights, so a retarget's posture offsets cannot move its reading.
    std::vector<float> masked;
    if (!style) {
      masked = train_set.rows;
      for (size_t i = 0; i < train_set.size(); ++i)
        for (int d = 0; d < dim; ++d)
          if (is_held_posture_feature(d)) masked[i * dim + d] = 0.0f;
    }
    double loss = 0.0;
    Result<LogisticModel> m = train_logistic(style ? train_set.rows : masked, y, dim,
                                             static_cast<int>(c.classes.size()), o.logistic, &loss);
    if (!m) return Error{m.error()};
    c.model = std::move(*m);
    const std::vector<int>& held_y = style ? held_set.styles : held_set.contents;
    const LogisticScore before = score_logistic(c.model, held_set.rows, held_y);
    Result<float> t = fit_temperature(c.model, held_set.rows, held_y);
    if (!t) return Error{t.error()};
    c.model.temperature = *t;
    const LogisticScore after = score_logistic(c.model, held_set.rows, held_y);
    const LogisticScore train_score = score_logistic(c.model, train_set.rows, y);
    char line[300];
    std::snprintf(line, sizeof line,
                  "%s: train acc %.3f (loss %.3f), held-out acc %.3f, temperature %.2f, held-out "
                  "NLL %.3f -> %.3f, ECE %.3f -> %.3f",
                  style ? "style" : "content", train_score.accuracy, loss, after.accuracy, *t,
                  before.nll, after.nll, before.calibration_error, after.calibration_error);
    say(std::string("motion judges: ") + line);
    summary += std::string(summary.empty() ? "" : "; ") + line;
  }

  // Out of distribution: per content, the standardized training windows' mean and std.
  const size_t contents = judges.contents().size();
  judges.ood_mean_.assign(contents, std::vector<float>(static_cast<size_t>(dim), 0.0f));
  judges.ood_std_.assign(contents, std::vector<float>(static_cast<size_t>(dim), 1.0f));
  for (size_t c = 0; c < contents; ++c) {
    std::vector<float> rows;
    for (size_t i = 0; i < train_set.size(); ++i) {
      if (train_set.contents[i] != static_cast<int>(c)) continue;
      rows.insert(rows.end(), train_set.rows.begin() + static_cast<long>(i * dim),
                  train_set.rows.begin() + static_cast<long>((i + 1) * dim));
    }
    // A floor of 0.1 standard deviations of the whole set: one content's feature that never
    // varies (a hand held still) may not make a tiny deviation look foreign.
    const Normalizer s = Normalizer::fit(rows, dim);
    judges.ood_mean_[c] = s.mean;
    for (int d = 0; d < dim; ++d) judges.ood_std_[c][d] = std::max(0.1f, s.std[d]);
  }
  std::vector<double> scores;
  for (WindowSet* set : {&held_set, &held_perturbed}) {
    for (size_t i = 0; i < set->size(); ++i) {
      scores.push_back(nearest_group_distance(
          std::span<const float>(set->rows).subspan(i * dim, static_cast<size_t>(dim)),
          judges.ood_mean_, judges.ood_std_));
    }
  }
  std::sort(scores.begin(), scores.end());
  const size_t q = std::min(scores.size() - 1,
                            static_cast<size_t>(std::ceil(o.ood_quantile * (scores.size() - 1))));
  judges.ood_threshold_ = scores[q];
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  char line[200];
  std::snprintf(line, sizeof line,
                "; OOD threshold %.3f (%.1f%% of %zu held-out windows, clean and perturbed); "
                "%zu takes, %zu windows, %.0f s",
                judges.ood_threshold_, 100.0 * o.ood_quantile, scores.size(), train.size(),
                train_set.size(), seconds);
  judges.summary_ = summary + line;
  say(std::string("motion judges: OOD threshold ") + std::to_string(judges.ood_threshold_));
  return judges;
}

Result<std::vector<WindowReading>> MotionJudges::read_windows(const ClipFeatures& features,
                                                              const std::vector<int>& starts,
                                                              int length) const {
  const int dim = motion_feature_dim();
  std::vector<float> x(static_cast<size_t>(dim)), z(static_cast<size_t>(dim));
  std::vector<WindowReading> out;
  out.reserve(starts.size());
  for (int start : starts) {
    if (Status s = motion_window_features(features, joints_, start, length, x); !s)
      return Error{s.error()};
    z = x;
    standardizer_.normalize(z);
    WindowReading r;
    r.style.resize(style_.classes.size());
    r.content.resize(content_.classes.size());
    style_.model.probabilities(z, r.style);
    content_.model.probabilities(z, r.content);
    r.ood_score = static_cast<float>(nearest_group_distance(z, ood_mean_, ood_std_));
    out.push_back(std::move(r));
  }
  return out;
}

Result<std::vector<int>> MotionJudges::classify(MotionLabel label, const ClipFeatures& features,
                                                const std::vector<int>& starts, int length) const {
  Result<std::vector<WindowReading>> r = read_windows(features, starts, length);
  if (!r) return Error{r.error()};
  std::vector<int> out;
  for (const WindowReading& w : *r) {
    const std::vector<float>& p = label == MotionLabel::kStyle ? w.style : w.content;
    out.push_back(static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin()));
  }
  return out;
}

Result<MotionReading> MotionJudges::read_clip(const Clip& model_clip, int stride) const {
  if (model_clip.skeleton.names != joint_names_) {
    return Error{"the clip is not on the motion judges' skeleton (" +
                 std::to_string(joint_names_.size()) + " joints from " +
                 (joint_names_.empty() ? std::string("?") : joint_names_.front()) + ")"};
  }
  Result<ClipFeatures> f = extract_features(model_clip);
  if (!f) return Error{f.error()};
  return read_clip(*f, stride);
}

Result<MotionReading> MotionJudges::read_clip(const ClipFeatures& features, int stride) const {
  if (features.num_frames < kMinMotionWindowFrames) {
    return Error{"the clip has " + std::to_string(features.num_frames) +
                 " frames; the motion judges need at least " +
                 std::to_string(kMinMotionWindowFrames)};
  }
  const int length = motion_window_length(features.num_frames, window_frames_);
  const std::vector<int> starts =
      motion_window_starts(features.num_frames, length, std::max(1, stride));
  Result<std::vector<WindowReading>> windows = read_windows(features, starts, length);
  if (!windows) return Error{windows.error()};
  MotionReading out;
  out.windows = static_cast<int>(windows->size());
  std::vector<double> style_sum(styles().size(), 0.0), content_sum(contents().size(), 0.0);
  std::vector<double> ood;
  for (const WindowReading& w : *windows) {
    for (size_t k = 0; k < w.style.size(); ++k) style_sum[k] += w.style[k];
    for (size_t k = 0; k < w.content.size(); ++k) content_sum[k] += w.content[k];
    ood.push_back(w.ood_score);
  }
  const auto best_style = std::max_element(style_sum.begin(), style_sum.end());
  const auto best_content = std::max_element(content_sum.begin(), content_sum.end());
  out.style = styles()[static_cast<size_t>(best_style - style_sum.begin())];
  out.content = contents()[static_cast<size_t>(best_content - content_sum.begin())];
  out.style_confidence = *best_style / out.windows;
  out.content_confidence = *best_content / out.windows;
  out.ood_score = median(ood);
  out.out_of_distribution = out.ood_score > ood_threshold_;
  std::string reason;
  auto add_reason = [&](const std::string& r) { reason += (reason.empty() ? "" : "; ") + r; };
  char text[200];
  if (out.out_of_distribution) {
    std::snprintf(text, sizeof text, "unlike the training data (distance %.2f, limit %.2f)",
                  out.ood_score, ood_threshold_);
    add_reason(text);
  }
  out.style_uncertain = out.out_of_distribution || out.style_confidence < min_confidence_;
  out.content_uncertain = out.out_of_distribution || out.content_confidence < min_confidence_;
  if (!out.out_of_distribution && (out.style_uncertain || out.content_uncertain)) {
    add_reason("confidence under " + percent(min_confidence_));
  }
  out.turn_degrees = peak_turn_degrees(features, window_frames_);
  const size_t c = static_cast<size_t>(best_content - content_sum.begin());
  if (c < turn_min_deg_.size()) {
    const double lo =
        turn_min_deg_[c] > kTurnSlackDegrees ? kTurnSlackBelow * turn_min_deg_[c] : 0.0;
    const double hi = kTurnSlackAbove * turn_max_deg_[c] + kTurnSlackDegrees;
    if (out.turn_degrees < lo || out.turn_degrees > hi) {
      out.content_uncertain = true;
      std::snprintf(text, sizeof text, "the clip turns %.0f degrees, %s takes %.0f to %.0f",
                    out.turn_degrees, out.content.c_str(), turn_min_deg_[c], turn_max_deg_[c]);
      add_reason(text);
    }
  }
  out.uncertain_reason = reason;
  return out;
}

}  // namespace styleerd
