#include "core/train/evaluation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "core/motion/forward_kinematics.h"
#include "core/train/eval_metrics.h"

namespace styleerd {
namespace {

struct Counts {
  int64_t hits = 0;
  int64_t total = 0;
  void add(const std::vector<int>& predicted, int expected) {
    for (int p : predicted) hits += p == expected ? 1 : 0;
    total += static_cast<int64_t>(predicted.size());
  }
  double share() const { return total > 0 ? static_cast<double>(hits) / total : 0.0; }
};

struct SlideSum {
  double cm_s_steps = 0.0;
  int64_t steps = 0;
  void add(const FootSlide& s) {
    cm_s_steps += s.slide_cm_s * s.contact_steps;
    steps += s.contact_steps;
  }
  double mean() const { return steps > 0 ? cm_s_steps / steps : 0.0; }
};

struct SpikeSum {
  int64_t spikes = 0, frames = 0;
  void add(const Smoothness& s) {
    spikes += s.spike_frames;
    frames += s.frames;
  }
  double share() const { return frames > 0 ? static_cast<double>(spikes) / frames : 0.0; }
};

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
  return values[mid];
}

// What the judges say about one clip's windows.
struct Judged {
  std::vector<int> styles, contents;
  FeatureRows fmd;
};

Result<Judged> judge_clip(const Judges& judges, const ClipFeatures& features, int stride,
                          bool with_fmd) {
  const int length = window_length(features.num_frames, judges.window_frames());
  const std::vector<int> starts = window_starts(features.num_frames, length, stride);
  Judged out;
  if (starts.empty()) return out;  // shorter than a judge window
  auto styles = judges.classify(JudgeKind::kStyle, features, starts, length);
  if (!styles) return Error{styles.error()};
  auto contents = judges.classify(JudgeKind::kContent, features, starts, length);
  if (!contents) return Error{contents.error()};
  out.styles = std::move(*styles);
  out.contents = std::move(*contents);
  if (with_fmd) {
    auto rows = judges.fmd_features(features, starts, length);
    if (!rows) return Error{rows.error()};
    out.fmd = std::move(*rows);
  }
  return out;
}

// What the motion judges say about one clip's windows (their window length, `stride` apart).
struct MotionJudged {
  std::vector<int> styles, contents;
  std::vector<std::vector<float>> style_probabilities;  // per window, over the judges' styles
};

Result<MotionJudged> judge_motion(const MotionJudges* judges, const ClipFeatures& features,
                                  int stride) {
  MotionJudged out;
  if (!judges) return out;
  const int length = motion_window_length(features.num_frames, judges->window_frames());
  const std::vector<int> starts = motion_window_starts(features.num_frames, length, stride);
  if (starts.empty()) return out;
  // What classify() gives (the most probable class), with the probabilities kept.
  Result<std::vector<WindowReading>> read = judges->read_windows(features, starts, length);
  if (!read) return Error{read.error()};
  auto most_probable = [](const std::vector<float>& p) {
    return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
  };
  for (WindowReading& w : *read) {
    out.styles.push_back(most_probable(w.style));
    out.contents.push_back(most_probable(w.content));
    out.style_probabilities.push_back(std::move(w.style));
  }
  return out;
}

// The mean over windows of the probability of style `target` (0 without windows or target).
double mean_probability(const MotionJudged& judged, int target) {
  if (target < 0 || judged.style_probabilities.empty()) return 0.0;
  double sum = 0.0;
  for (const std::vector<float>& p : judged.style_probabilities) {
    sum += p[static_cast<size_t>(target)];
  }
  return sum / static_cast<double>(judged.style_probabilities.size());
}

// Mean distance (m) between the world positions of the same joints in two clips on one
// skeleton, over the frames both have, each clip standing on its own floor (its lowest joint
// height over the clip at 0): the stylizer retargets its input onto the model's floor, which
// moves a bandai2 clip by a few centimetres of height that the way back takes off again.
double mean_joint_distance_m(const Clip& a, const Clip& b) {
  const int frames = std::min(a.num_frames(), b.num_frames());
  const int joints = a.num_joints();
  if (frames <= 0 || joints <= 0 || b.num_joints() != joints) return 0.0;
  const std::vector<glm::vec3> pa = world_positions_all_frames(a);
  const std::vector<glm::vec3> pb = world_positions_all_frames(b);
  auto floor_of = [](const std::vector<glm::vec3>& p) {
    float lowest = p.front().y;
    for (const glm::vec3& v : p) lowest = std::min(lowest, v.y);
    return glm::vec3(0.0f, lowest, 0.0f);
  };
  const glm::vec3 floor_a = floor_of(pa), floor_b = floor_of(pb);
  double sum = 0.0;
  for (size_t k = 0; k < static_cast<size_t>(frames) * joints; ++k) {
    sum += glm::length((pa[k] - floor_a) - (pb[k] - floor_b));
  }
  return sum / (static_cast<double>(frames) * joints);
}

// Windows judged something other than `expected`.
struct Misread {
  int64_t other = 0, total = 0;
  void add(const std::vector<int>& predicted, int expected) {
    for (int p : predicted) other += p != expected ? 1 : 0;
    total += static_cast<int64_t>(predicted.size());
  }
  double share() const { return total > 0 ? static_cast<double>(other) / total : 0.0; }
};

Result<int> judge_first_frames(const Judges& judges, const ClipFeatures& features, int frames) {
  if (features.num_frames < frames) return -1;
  auto styles = judges.classify(JudgeKind::kStyle, features, {0}, frames);
  if (!styles) return Error{styles.error()};
  return styles->front();
}

Result<double> fmd(const FeatureRows& a, const FeatureRows& b, const std::string& what) {
  auto d = frechet_distance(a, b);
  if (!d) return Error{what + ": " + d.error()};
  return *d;
}

}  // namespace

Result<EvalReport> evaluate(const Judges& judges, const std::vector<LabeledClip>& test,
                            const TransferFn& transfer, const EvalOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  auto log = [&](const std::string& line) {
    if (options.log) options.log(line);
  };
  if (test.empty()) return Error{"evaluation: no test clips"};
  if (options.alphas.empty()) return Error{"evaluation: no alpha values"};
  if (options.response_frames < Judges::kMinWindowFrames) {
    return Error{"evaluation: responsiveness needs at least 10 frames"};
  }
  std::set<std::string> style_set;
  for (const LabeledClip& c : test) {
    if (judges.find_style(c.style) < 0) {
      return Error{c.path + ": style '" + c.style + "' is unknown to the judges"};
    }
    if (judges.find_content(c.content) < 0) {
      return Error{c.path + ": content '" + c.content + "' is unknown to the judges"};
    }
    if (options.motion_judges && (options.motion_judges->find_style(c.style) < 0 ||
                                  options.motion_judges->find_content(c.content) < 0)) {
      return Error{c.path + ": style '" + c.style + "' or content '" + c.content +
                   "' is unknown to the motion judges"};
    }
    style_set.insert(c.style);
  }
  const MotionJudges* motion = options.motion_judges;
  if (!style_set.count(options.neutral_style)) {
    return Error{"evaluation: no test clip has the neutral style '" + options.neutral_style + "'"};
  }
  const std::vector<std::string> styles(style_set.begin(), style_set.end());

  EvalReport report;
  report.test_clips = static_cast<int>(test.size());
  report.window_frames = judges.window_frames();
  report.stride_frames = options.stride_frames;
  report.response_frames = options.response_frames;
  report.judges_summary = judges.training_summary();
  report.has_transfer = static_cast<bool>(transfer);
  report.has_motion = motion != nullptr;
  if (motion) report.motion_summary = motion->training_summary();
  auto motion_style = [&](const std::string& s) { return motion ? motion->find_style(s) : -1; };
  auto motion_content = [&](const std::string& c) { return motion ? motion->find_content(c) : -1; };
  Misread neutral_misread, motion_neutral_misread;

  // --- The judges on real test clips, clean and perturbed ---------------------------------
  struct Condition {
    const char* name;
    float noise_degrees;
    int blur_frames;
  };
  const Condition harshest = {"noise 2 deg + 5-frame blur", 2.0f, 5};
  const Condition conditions[] = {{"clean", 0.0f, 0},
                                  {"rotation noise 1 deg", 1.0f, 0},
                                  {"rotation noise 2 deg", 2.0f, 0},
                                  {"5-frame blur", 0.0f, 5},
                                  harshest};
  std::map<std::string, FeatureRows> real_rows, real_half[2];
  std::map<std::string, Counts> real_response, clean_per_style, clean_per_content;
  std::map<std::string, Counts> motion_clean_per_style, motion_clean_per_content;
  std::map<std::string, int> real_clips;
  std::vector<FeatureRows> clean_rows(test.size());
  for (const Condition& condition : conditions) {
    const bool detector_condition =
        motion && ((condition.noise_degrees == 0.0f && condition.blur_frames == 0) ||
                   (condition.noise_degrees == harshest.noise_degrees &&
                    condition.blur_frames == harshest.blur_frames));
    DetectorAccuracy detector;
    detector.condition = condition.name;
    int neutral_clips = 0, neutral_misread_clips = 0;
    Counts style_hits, content_hits, motion_style_hits, motion_content_hits;
    for (size_t i = 0; i < test.size(); ++i) {
      const LabeledClip& c = test[i];
      const bool clean = condition.noise_degrees == 0.0f && condition.blur_frames == 0;
      ClipFeatures perturbed;
      if (!clean) {
        Clip clip = c.model_clip;
        if (condition.noise_degrees > 0.0f) {
          clip = add_rotation_noise(clip, condition.noise_degrees, static_cast<uint32_t>(i + 1));
        }
        if (condition.blur_frames > 0) clip = blur_clip(clip, condition.blur_frames);
        auto f = extract_features(clip);
        if (!f) return Error{c.path + ": " + f.error()};
        perturbed = std::move(*f);
      }
      auto judged =
          judge_clip(judges, clean ? c.features : perturbed, options.stride_frames, clean);
      if (!judged) return Error{c.path + ": " + judged.error()};
      style_hits.add(judged->styles, judges.find_style(c.style));
      content_hits.add(judged->contents, judges.find_content(c.content));
      auto motion_judged =
          judge_motion(motion, clean ? c.features : perturbed, options.stride_frames);
      if (!motion_judged) return Error{c.path + ": " + motion_judged.error()};
      motion_style_hits.add(motion_judged->styles, motion_style(c.style));
      motion_content_hits.add(motion_judged->contents, motion_content(c.content));
      if (detector_condition) {
        auto read = motion->read_clip(clean ? c.features : perturbed);
        if (read) {
          ++detector.clips;
          const bool style_ok = read->style == c.style, content_ok = read->content == c.content;
          detector.style_right += style_ok ? 1.0 : 0.0;
          detector.content_right += content_ok ? 1.0 : 0.0;
          detector.style_uncertain += read->style_uncertain ? 1.0 : 0.0;
          detector.content_uncertain += read->content_uncertain ? 1.0 : 0.0;
          const bool confident_wrong =
              (!style_ok && !read->style_uncertain && read->style_confidence > 0.8) ||
              (!content_ok && !read->content_uncertain && read->content_confidence > 0.8);
          detector.wrong_and_confident += confident_wrong ? 1 : 0;
          if (c.style == options.neutral_style) {
            ++neutral_clips;
            neutral_misread_clips += !style_ok && !read->style_uncertain ? 1 : 0;
          }
        }
      }
      if (clean) {
        motion_clean_per_style[c.style].add(motion_judged->styles, motion_style(c.style));
        motion_clean_per_content[c.content].add(motion_judged->contents, motion_content(c.content));
        if (c.style == options.neutral_style) {
          neutral_misread.add(judged->styles, judges.find_style(c.style));
          motion_neutral_misread.add(motion_judged->styles, motion_style(c.style));
        }
        clean_per_style[c.style].add(judged->styles, judges.find_style(c.style));
        clean_per_content[c.content].add(judged->contents, judges.find_content(c.content));
        FeatureRows& all = real_rows[c.style];
        all.dim = judged->fmd.dim;
        all.append(judged->fmd);
        FeatureRows& half = real_half[real_clips[c.style] % 2][c.style];
        half.dim = judged->fmd.dim;
        half.append(judged->fmd);
        ++real_clips[c.style];
        clean_rows[i] = judged->fmd;
        auto first = judge_first_frames(judges, c.features, options.response_frames);
        if (!first) return Error{c.path + ": " + first.error()};
        if (*first >= 0) real_response[c.style].add({*first}, judges.find_style(c.style));
      }
    }
    if (detector_condition && detector.clips > 0) {
      const double n = detector.clips;
      detector.style_right /= n;
      detector.content_right /= n;
      detector.style_uncertain /= n;
      detector.content_uncertain /= n;
      detector.neutral_read_as_style =
          neutral_clips > 0 ? static_cast<double>(neutral_misread_clips) / neutral_clips : 0.0;
      report.detector.push_back(detector);
    }
    report.judges.push_back({condition.name, style_hits.share(), content_hits.share(),
                             static_cast<int>(style_hits.total), motion_style_hits.share(),
                             motion_content_hits.share(),
                             static_cast<int>(motion_style_hits.total)});
    log(std::string("judges on real test clips, ") + condition.name + ": style " +
        std::to_string(style_hits.share()) + ", content " + std::to_string(content_hits.share()) +
        (motion ? "; motion judges: style " + std::to_string(motion_style_hits.share()) +
                      ", content " + std::to_string(motion_content_hits.share())
                : std::string()));
  }
  report.neutral_read_as_style = neutral_misread.share();
  report.motion_neutral_read_as_style = motion_neutral_misread.share();
  {
    Counts first;
    for (const auto& [style, counts] : real_response) {
      first.hits += counts.hits;
      first.total += counts.total;
    }
    report.judges.push_back(
        {"clean, first " + std::to_string(options.response_frames) + " frames only (style)",
         first.share(), 0.0, static_cast<int>(first.total)});
  }
  for (const std::string& s : styles) {
    report.judges_per_style.push_back({"style: " + s, clean_per_style[s].share(), 0.0,
                                       static_cast<int>(clean_per_style[s].total),
                                       motion_clean_per_style[s].share(), 0.0,
                                       static_cast<int>(motion_clean_per_style[s].total)});
  }

  // --- Floors: identity (inputs untouched) and real vs real --------------------------------
  auto inputs_of = [&](const std::string& target) {
    std::vector<size_t> inputs;
    for (size_t i = 0; i < test.size(); ++i) {
      const bool neutral = test[i].style == options.neutral_style;
      if (target == options.neutral_style ? !neutral : neutral) inputs.push_back(i);
    }
    return inputs;
  };
  // Smoothness of the real clips: the peak acceleration per (style, content) and spikes.
  std::map<std::pair<std::string, std::string>, double> real_peak;
  std::map<std::string, double> real_peak_of_style;
  std::vector<Smoothness> real_smoothness(test.size());
  {
    SpikeSum real_spikes;
    for (size_t i = 0; i < test.size(); ++i) {
      real_smoothness[i] = smoothness(test[i].model_clip);
      real_spikes.add(real_smoothness[i]);
      double& peak = real_peak[{test[i].style, test[i].content}];
      peak = std::max(peak, real_smoothness[i].peak_accel_m_s2);
      double& style_peak = real_peak_of_style[test[i].style];
      style_peak = std::max(style_peak, real_smoothness[i].peak_accel_m_s2);
    }
    report.real_spike_share = real_spikes.share();
  }
  for (const std::string& s : styles) {
    StyleResult r;
    r.style = s;
    r.real_peak_accel_max = real_peak_of_style[s];
    r.real_clips = real_clips[s];
    if (r.real_clips < 2) {
      return Error{"evaluation: style '" + s + "' has fewer than 2 real test clips"};
    }
    const std::vector<size_t> inputs = inputs_of(s);
    r.inputs = static_cast<int>(inputs.size());
    if (inputs.empty()) return Error{"evaluation: no input clips to transfer to '" + s + "'"};
    FeatureRows identity;
    SlideSum slide;
    SpikeSum spikes;
    for (size_t i : inputs) {
      identity.dim = clean_rows[i].dim;
      identity.append(clean_rows[i]);
      spikes.add(real_smoothness[i]);
      auto fs = foot_slide(test[i].model_clip, options.contact_height_m);
      if (!fs) return Error{test[i].path + ": " + fs.error()};
      slide.add(*fs);
    }
    r.foot_slide_input_cm_s = slide.mean();
    r.spike_share_input = spikes.share();
    auto id = fmd(identity, real_rows[s], "identity FMD for '" + s + "'");
    if (!id) return Error{id.error()};
    r.fmd_identity = *id;
    auto rr = fmd(real_half[0][s], real_half[1][s], "real-vs-real FMD for '" + s + "'");
    if (!rr) return Error{rr.error()};
    r.fmd_real_vs_real = *rr;
    r.real_response_accuracy = real_response[s].share();
    report.styles.push_back(std::move(r));
  }

  // --- Transferred clips -----------------------------------------------------------------
  if (transfer) {
    const size_t num_alphas = options.alphas.size();
    std::map<std::string, std::vector<FeatureRows>> rows;
    std::map<std::string, std::vector<Counts>> style_hits, content_hits;
    std::map<std::string, std::vector<Counts>> motion_style_hits, motion_content_hits;
    std::map<std::string, Counts> response, perturbed_style, perturbed_content;
    std::map<std::string, Counts> motion_perturbed_style, motion_perturbed_content;
    std::map<std::string, Counts> motion_content_kept;  // per input content, first alpha
    // Per (target, input content), first alpha: style and content hits by each family.
    std::map<std::pair<std::string, std::string>, Counts> cell_style, cell_content,
        cell_motion_style, cell_motion_content;
    std::map<std::string, SlideSum> slide_out;
    std::map<std::string, SpikeSum> spikes_out;
    std::map<std::string, std::vector<double>> peaks_out;
    std::map<std::string, std::pair<int, int>> above_real_peak;  // (above, with a real peak)
    // Per input content, at the first alpha: windows judged each content.
    std::map<std::string, std::vector<int64_t>> content_judged;
    // Per target style, at the first alpha: windows judged each style.
    std::map<std::string, std::vector<int64_t>> style_judged;
    // Intensity, per target: the motion judges' mean probability of the target per alpha
    // (summed over inputs), inputs whose probability never falls as alpha rises, and the
    // distance to the input at alpha 0.
    std::map<std::string, std::vector<double>> probability_sum;
    std::map<std::string, int> monotone, judged_inputs, alpha0_inputs;
    std::map<std::string, double> alpha0_distance_sum;
    std::vector<size_t> by_alpha(num_alphas);
    for (size_t a = 0; a < num_alphas; ++a) by_alpha[a] = a;
    std::sort(by_alpha.begin(), by_alpha.end(),
              [&](size_t x, size_t y) { return options.alphas[x] < options.alphas[y]; });
    for (const std::string& s : styles) {
      probability_sum[s].assign(num_alphas, 0.0);
      rows[s].resize(num_alphas);
      style_hits[s].resize(num_alphas);
      content_hits[s].resize(num_alphas);
      motion_style_hits[s].resize(num_alphas);
      motion_content_hits[s].resize(num_alphas);
    }
    int done = 0;
    for (size_t i = 0; i < test.size(); ++i) {
      const LabeledClip& input = test[i];
      for (const std::string& target : styles) {
        const bool neutral_input = input.style == options.neutral_style;
        if (neutral_input ? target == options.neutral_style : target != options.neutral_style) {
          continue;
        }
        std::vector<double> probability(num_alphas, 0.0);
        for (size_t a = 0; a < num_alphas; ++a) {
          auto out = transfer(input, target, options.alphas[a]);
          if (!out) return Error{input.path + " -> " + target + ": " + out.error()};
          auto features = extract_features(*out);
          if (!features) return Error{input.path + " -> " + target + ": " + features.error()};
          auto judged = judge_clip(judges, *features, options.stride_frames, true);
          if (!judged) return Error{input.path + " -> " + target + ": " + judged.error()};
          style_hits[target][a].add(judged->styles, judges.find_style(target));
          content_hits[target][a].add(judged->contents, judges.find_content(input.content));
          rows[target][a].dim = judged->fmd.dim;
          rows[target][a].append(judged->fmd);
          auto motion_judged = judge_motion(motion, *features, options.stride_frames);
          if (!motion_judged) {
            return Error{input.path + " -> " + target + ": " + motion_judged.error()};
          }
          motion_style_hits[target][a].add(motion_judged->styles, motion_style(target));
          motion_content_hits[target][a].add(motion_judged->contents,
                                             motion_content(input.content));
          probability[a] = mean_probability(*motion_judged, motion_style(target));
          if (options.alphas[a] == 0.0f) {
            alpha0_distance_sum[target] += mean_joint_distance_m(*out, input.model_clip);
            ++alpha0_inputs[target];
          }
          if (a == 0) {
            const auto cell = std::make_pair(target, input.content);
            cell_style[cell].add(judged->styles, judges.find_style(target));
            cell_content[cell].add(judged->contents, judges.find_content(input.content));
            cell_motion_style[cell].add(motion_judged->styles, motion_style(target));
            cell_motion_content[cell].add(motion_judged->contents, motion_content(input.content));
            motion_content_kept[input.content].add(motion_judged->contents,
                                                   motion_content(input.content));
            std::vector<int64_t>& judged_styles = style_judged[target];
            judged_styles.resize(judges.styles().size(), 0);
            for (int k : judged->styles) {
              if (k >= 0 && static_cast<size_t>(k) < judged_styles.size()) {
                ++judged_styles[static_cast<size_t>(k)];
              }
            }
            std::vector<int64_t>& counts = content_judged[input.content];
            counts.resize(judges.contents().size(), 0);
            for (int k : judged->contents) {
              if (k >= 0 && static_cast<size_t>(k) < counts.size())
                ++counts[static_cast<size_t>(k)];
            }
            auto first = judge_first_frames(judges, *features, options.response_frames);
            if (!first) return Error{input.path + " -> " + target + ": " + first.error()};
            if (*first >= 0) response[target].add({*first}, judges.find_style(target));
            auto fs = foot_slide(*out, options.contact_height_m);
            if (!fs) return Error{input.path + " -> " + target + ": " + fs.error()};
            slide_out[target].add(*fs);
            const Smoothness smooth = smoothness(*out);
            spikes_out[target].add(smooth);
            peaks_out[target].push_back(smooth.peak_accel_m_s2);
            if (auto peak = real_peak.find({target, input.content}); peak != real_peak.end()) {
              std::pair<int, int>& counts = above_real_peak[target];
              counts.first += smooth.peak_accel_m_s2 > peak->second ? 1 : 0;
              ++counts.second;
            }
            // The same noise per input as on its real clip, so paired outputs share it.
            const Clip perturbed = blur_clip(
                add_rotation_noise(*out, harshest.noise_degrees, static_cast<uint32_t>(i + 1)),
                harshest.blur_frames);
            auto perturbed_features = extract_features(perturbed);
            if (!perturbed_features) {
              return Error{input.path + " -> " + target + ": " + perturbed_features.error()};
            }
            auto rejudged = judge_clip(judges, *perturbed_features, options.stride_frames, false);
            if (!rejudged) return Error{input.path + " -> " + target + ": " + rejudged.error()};
            perturbed_style[target].add(rejudged->styles, judges.find_style(target));
            perturbed_content[target].add(rejudged->contents, judges.find_content(input.content));
            auto motion_rejudged = judge_motion(motion, *perturbed_features, options.stride_frames);
            if (!motion_rejudged) {
              return Error{input.path + " -> " + target + ": " + motion_rejudged.error()};
            }
            motion_perturbed_style[target].add(motion_rejudged->styles, motion_style(target));
            motion_perturbed_content[target].add(motion_rejudged->contents,
                                                 motion_content(input.content));
          }
        }
        if (motion && num_alphas > 1) {
          bool rising = true;
          for (size_t k = 1; k < num_alphas; ++k) {
            rising = rising && probability[by_alpha[k]] >= probability[by_alpha[k - 1]];
          }
          monotone[target] += rising ? 1 : 0;
          ++judged_inputs[target];
          for (size_t a = 0; a < num_alphas; ++a) probability_sum[target][a] += probability[a];
        }
      }
      if (++done % 20 == 0)
        log("transferred " + std::to_string(done) + " of " + std::to_string(test.size()) +
            " test clips");
    }
    // Style to style: every styled input to every other styled target, at the first alpha.
    if (options.style_to_style) {
      std::map<std::string, StyleToStyleResult> by_style;
      std::map<std::string, std::array<Counts, 4>> hits;  // style, content; motion style, content
      for (const LabeledClip& input : test) {
        if (input.style == options.neutral_style) continue;
        StyleToStyleResult& r = by_style[input.style];
        r.input_style = input.style;
        ++r.inputs;
        for (const std::string& target : styles) {
          if (target == options.neutral_style || target == input.style) continue;
          const std::string what = input.path + " -> " + target;
          auto out = transfer(input, target, options.alphas.front());
          if (!out) return Error{what + ": " + out.error()};
          auto features = extract_features(*out);
          if (!features) return Error{what + ": " + features.error()};
          auto judged = judge_clip(judges, *features, options.stride_frames, false);
          if (!judged) return Error{what + ": " + judged.error()};
          auto motion_judged = judge_motion(motion, *features, options.stride_frames);
          if (!motion_judged) return Error{what + ": " + motion_judged.error()};
          std::array<Counts, 4>& h = hits[input.style];
          h[0].add(judged->styles, judges.find_style(target));
          h[1].add(judged->contents, judges.find_content(input.content));
          h[2].add(motion_judged->styles, motion_style(target));
          h[3].add(motion_judged->contents, motion_content(input.content));
          ++r.transfers;
        }
      }
      for (auto& [style, r] : by_style) {
        const std::array<Counts, 4>& h = hits[style];
        r.windows = static_cast<int>(h[0].total);
        r.motion_windows = static_cast<int>(h[2].total);
        r.style_accuracy = h[0].share();
        r.content_accuracy = h[1].share();
        r.motion_style_accuracy = h[2].share();
        r.motion_content_accuracy = h[3].share();
        report.style_to_style.push_back(r);
      }
      log("transferred the styled inputs style to style");
    }
    // Mixing: every pair of styled targets on every neutral input (input by input, so that
    // each is prepared once).
    if (options.mix_transfer && motion) {
      std::vector<std::string> mixed;
      for (const std::string& s : styles) {
        if (s != options.neutral_style) mixed.push_back(s);
      }
      for (size_t x = 0; x < mixed.size(); ++x) {
        for (size_t y = x + 1; y < mixed.size(); ++y) {
          MixResult mr;
          mr.style_a = mixed[x];
          mr.style_b = mixed[y];
          mr.share = options.mix_share;
          report.mixes.push_back(mr);
        }
      }
      // A, B, both probable, content kept.
      std::vector<std::array<int64_t, 4>> hits(report.mixes.size(), {0, 0, 0, 0});
      // Per pair, windows read as each of the motion judges' styles.
      std::vector<std::vector<int64_t>> read(report.mixes.size(),
                                             std::vector<int64_t>(motion->styles().size(), 0));
      for (const LabeledClip& input : test) {
        if (input.style != options.neutral_style) continue;
        for (size_t k = 0; k < report.mixes.size(); ++k) {
          MixResult& mr = report.mixes[k];
          const int ia = motion_style(mr.style_a), ib = motion_style(mr.style_b);
          const int content = motion_content(input.content);
          auto out = options.mix_transfer(input, mr.style_a, mr.style_b, mr.share);
          const std::string what = input.path + " -> " + mr.style_a + "+" + mr.style_b;
          if (!out) return Error{what + ": " + out.error()};
          auto features = extract_features(*out);
          if (!features) return Error{what + ": " + features.error()};
          auto judged = judge_motion(motion, *features, options.stride_frames);
          if (!judged) return Error{what + ": " + judged.error()};
          ++mr.inputs;
          for (size_t w = 0; w < judged->styles.size(); ++w) {
            const std::vector<float>& p = judged->style_probabilities[w];
            hits[k][0] += judged->styles[w] == ia ? 1 : 0;
            hits[k][1] += judged->styles[w] == ib ? 1 : 0;
            hits[k][2] += ia >= 0 && ib >= 0 && p[static_cast<size_t>(ia)] >= 0.2f &&
                                  p[static_cast<size_t>(ib)] >= 0.2f
                              ? 1
                              : 0;
            hits[k][3] += w < judged->contents.size() && judged->contents[w] == content ? 1 : 0;
            if (const int r = judged->styles[w]; r >= 0 && r < static_cast<int>(read[k].size()))
              ++read[k][static_cast<size_t>(r)];
            ++mr.windows;
          }
        }
      }
      for (size_t k = 0; k < report.mixes.size(); ++k) {
        MixResult& mr = report.mixes[k];
        if (mr.windows == 0) continue;
        const double n = static_cast<double>(mr.windows);
        mr.read_a = hits[k][0] / n;
        mr.read_b = hits[k][1] / n;
        mr.read_either = (hits[k][0] + hits[k][1]) / n;
        mr.both_probable = hits[k][2] / n;
        mr.content_kept = hits[k][3] / n;
        const int ia = motion_style(mr.style_a), ib = motion_style(mr.style_b);
        int64_t most = 0;
        for (size_t c = 0; c < read[k].size(); ++c) {
          if (static_cast<int>(c) == ia || static_cast<int>(c) == ib || read[k][c] <= most)
            continue;
          most = read[k][c];
          mr.most_read_other = motion->styles()[c];
          mr.most_read_other_share = read[k][c] / n;
        }
      }
      log("mixed " + std::to_string(report.mixes.size()) + " pairs of styles");
    }
    for (StyleResult& r : report.styles) {
      for (size_t a = 0; a < num_alphas; ++a) {
        AlphaResult ar;
        ar.alpha = options.alphas[a];
        auto d = fmd(rows[r.style][a], real_rows[r.style], "FMD for '" + r.style + "'");
        if (!d) return Error{d.error()};
        ar.fmd = *d;
        ar.style_accuracy = style_hits[r.style][a].share();
        ar.content_accuracy = content_hits[r.style][a].share();
        ar.windows = static_cast<int>(style_hits[r.style][a].total);
        ar.motion_style_accuracy = motion_style_hits[r.style][a].share();
        ar.motion_content_accuracy = motion_content_hits[r.style][a].share();
        ar.motion_windows = static_cast<int>(motion_style_hits[r.style][a].total);
        const int n = judged_inputs[r.style];
        ar.motion_target_probability = n > 0 ? probability_sum[r.style][a] / n : 0.0;
        r.alphas.push_back(ar);
      }
      r.inputs_monotone = monotone[r.style];
      r.inputs_judged_over_alphas = judged_inputs[r.style];
      if (alpha0_inputs[r.style] > 0) {
        r.alpha0_joint_distance_cm = 100.0 * alpha0_distance_sum[r.style] / alpha0_inputs[r.style];
      }
      r.response_accuracy = response[r.style].share();
      r.perturbed_style_accuracy = perturbed_style[r.style].share();
      r.perturbed_content_accuracy = perturbed_content[r.style].share();
      r.motion_perturbed_style_accuracy = motion_perturbed_style[r.style].share();
      r.motion_perturbed_content_accuracy = motion_perturbed_content[r.style].share();
      {
        const std::vector<int64_t>& counts = style_judged[r.style];
        const int expected = judges.find_style(r.style);
        int64_t total = 0, worst = 0;
        for (size_t k = 0; k < counts.size(); ++k) {
          total += counts[k];
          if (static_cast<int>(k) == expected || counts[k] <= worst) continue;
          worst = counts[k];
          r.most_confused_style = judges.styles()[k];
        }
        if (total > 0) r.most_confused_style_share = static_cast<double>(worst) / total;
      }
      r.foot_slide_output_cm_s = slide_out[r.style].mean();
      r.spike_share_output = spikes_out[r.style].share();
      r.median_peak_accel_output = median(peaks_out[r.style]);
      r.outputs_above_real_peak = above_real_peak[r.style].first;
      r.outputs_with_real_peak = above_real_peak[r.style].second;
    }
    for (const auto& [content, counts] : content_judged) {
      ContentResult cr;
      cr.content = content;
      cr.real_windows = static_cast<int>(clean_per_content[content].total);
      cr.real_accuracy = clean_per_content[content].share();
      cr.motion_real_accuracy = motion_clean_per_content[content].share();
      cr.motion_transferred_accuracy = motion_content_kept[content].share();
      const int expected = judges.find_content(content);
      int64_t total = 0, worst = 0, family = 0;
      for (size_t k = 0; k < counts.size(); ++k) {
        total += counts[k];
        if (content_family(judges.contents()[k]) == content_family(content)) family += counts[k];
        if (static_cast<int>(k) == expected || counts[k] <= worst) continue;
        worst = counts[k];
        cr.most_confused = judges.contents()[k];
      }
      cr.transferred_windows = static_cast<int>(total);
      if (total > 0) {
        cr.transferred_accuracy =
            expected >= 0 ? static_cast<double>(counts[static_cast<size_t>(expected)]) / total
                          : 0.0;
        cr.most_confused_share = static_cast<double>(worst) / static_cast<double>(total);
        cr.family_accuracy = static_cast<double>(family) / static_cast<double>(total);
      }
      report.contents.push_back(cr);
    }
    for (const auto& [cell, counts] : cell_style) {
      CellResult c;
      c.target = cell.first;
      c.content = cell.second;
      c.windows = static_cast<int>(counts.total);
      c.style_accuracy = counts.share();
      c.content_accuracy = cell_content[cell].share();
      c.motion_windows = static_cast<int>(cell_motion_style[cell].total);
      c.motion_style_accuracy = cell_motion_style[cell].share();
      c.motion_content_accuracy = cell_motion_content[cell].share();
      report.cells.push_back(c);
    }
  }
  report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

namespace {

std::string fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}
std::string percent(double share) { return fixed(100.0 * share, 1) + "%"; }

}  // namespace

double AlphaResult::headline_style_accuracy() const {
  return motion_windows > 0 ? std::min(style_accuracy, motion_style_accuracy) : style_accuracy;
}

double AlphaResult::headline_content_accuracy() const {
  return motion_windows > 0 ? std::min(content_accuracy, motion_content_accuracy)
                            : content_accuracy;
}

std::string content_family(const std::string& content) {
  for (const char* prefix : {"raise-up-", "wave-"}) {
    const std::string p = prefix;
    if (content.size() > p.size() && content.compare(0, p.size(), p) == 0) {
      return content.substr(p.size());
    }
  }
  const std::string turn = "-turn-";
  if (const size_t at = content.find(turn); at != std::string::npos && at > 0) {
    return content.substr(0, at);
  }
  return content;
}

std::string format_markdown(const EvalReport& report) {
  // A stream rather than chains of std::string + (GCC 12 warns falsely on those).
  std::ostringstream md;
  if (report.has_transfer && !report.styles.empty() && !report.styles.front().alphas.empty()) {
    // The headline: the mean over target styles at the first alpha, by each family, and the
    // lower of the two (issue 14 item 2).
    double sums[6] = {0, 0, 0, 0, 0, 0};
    for (const StyleResult& r : report.styles) {
      const AlphaResult& a = r.alphas.front();
      sums[0] += a.style_accuracy;
      sums[1] += a.content_accuracy;
      sums[2] += a.motion_style_accuracy;
      sums[3] += a.motion_content_accuracy;
      sums[4] += a.headline_style_accuracy();
      sums[5] += a.headline_content_accuracy();
    }
    const double count = static_cast<double>(report.styles.size());
    md << "### Headline (alpha " << fixed(report.styles.front().alphas.front().alpha, 1)
       << ", mean over target styles)\n\n| judges | style accuracy | content accuracy "
          "|\n|---|---:|---:|\n| conv judges | "
       << percent(sums[0] / count) << " | " << percent(sums[1] / count) << " |\n";
    if (report.has_motion) {
      md << "| motion judges | " << percent(sums[2] / count) << " | " << percent(sums[3] / count)
         << " |\n";
    }
    md << "| **headline** (per target, the lower of the families) | **" << percent(sums[4] / count)
       << "** | **" << percent(sums[5] / count) << "** |\n\n";
  }
  md << "### Judges on real test clips\n\n"
     << "Windows of " << report.window_frames << " frames, stride " << report.stride_frames << ", "
     << report.test_clips << " test clips. Judges " << report.judges_summary << ".";
  const bool motion = report.has_motion;
  if (motion) {
    md << " Motion judges (hand-made features, logistic regression; their own windows every "
       << report.stride_frames << " frames): " << report.motion_summary << ".";
  }
  md << "\n\n| condition | windows | style accuracy | content accuracy |"
     << (motion ? " motion windows | motion style | motion content |" : "")
     << "\n|---|---:|---:|---:|" << (motion ? "---:|---:|---:|" : "") << "\n";
  for (const JudgeAccuracy& j : report.judges) {
    const bool style_only = j.condition.find("(style)") != std::string::npos;
    md << "| " << j.condition << " | " << j.windows << " | " << percent(j.style_accuracy) << " | "
       << (style_only ? std::string("-") : percent(j.content_accuracy)) << " |";
    if (motion && style_only) md << " - | - | - |";
    if (motion && !style_only) {
      md << " " << j.motion_windows << " | " << percent(j.motion_style_accuracy) << " | "
         << percent(j.motion_content_accuracy) << " |";
    }
    md << "\n";
  }
  md << "\nStyle judge per real style (clean): ";
  for (size_t i = 0; i < report.judges_per_style.size(); ++i) {
    const JudgeAccuracy& j = report.judges_per_style[i];
    md << (i ? ", " : "") << j.condition.substr(7) << " " << percent(j.style_accuracy);
    if (motion) md << " (motion " << percent(j.motion_style_accuracy) << ")";
  }
  md << ". Real neutral windows judged another style: " << percent(report.neutral_read_as_style);
  if (motion) md << " (motion judges " << percent(report.motion_neutral_read_as_style) << ")";
  md << ".\n\n";
  if (!report.detector.empty()) {
    md << "### The motion judges as the label detector, whole real clips\n\n"
       << "Each clip read once (its windows every 15 frames averaged): labels right, called "
          "uncertain (a guess, not used), and wrong while certain above 80% confidence.\n\n"
       << "| condition | clips | style right | content right | style uncertain | content "
          "uncertain | wrong and certain > 80% | neutral read as a style |\n"
          "|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const DetectorAccuracy& d : report.detector) {
      md << "| " << d.condition << " | " << d.clips << " | " << percent(d.style_right) << " | "
         << percent(d.content_right) << " | " << percent(d.style_uncertain) << " | "
         << percent(d.content_uncertain) << " | " << d.wrong_and_confident << " | "
         << percent(d.neutral_read_as_style) << " |\n";
    }
    md << "\n";
  }
  md << "### Per target style\n\n";

  const size_t num_alphas =
      report.has_transfer && !report.styles.empty() ? report.styles.front().alphas.size() : 0;
  md << "| target | inputs | FMD real vs real | FMD identity |";
  for (size_t a = 0; a < num_alphas; ++a) {
    const std::string al = fixed(report.styles.front().alphas[a].alpha, 1);
    md << " FMD a=" << al << " | style acc a=" << al << " | content acc a=" << al << " |";
    if (motion) md << " motion style a=" << al << " | motion content a=" << al << " |";
  }
  md << " style acc first " << report.response_frames
     << " frames (real / transferred) | foot slide cm/s (input / output) |\n|---|---:|---:|---:|";
  for (size_t a = 0; a < num_alphas; ++a)
    md << (motion ? "---:|---:|---:|---:|---:|" : "---:|---:|---:|");
  md << "---:|---:|\n";

  auto or_dash = [&](const std::string& text) {
    return report.has_transfer ? text : std::string("-");
  };
  double sums[6] = {0, 0, 0, 0, 0, 0};
  std::vector<double> alpha_sums(5 * num_alphas, 0.0);
  for (const StyleResult& r : report.styles) {
    md << "| " << r.style << " | " << r.inputs << " | " << fixed(r.fmd_real_vs_real, 2) << " | "
       << fixed(r.fmd_identity, 2) << " |";
    for (size_t a = 0; a < num_alphas; ++a) {
      const AlphaResult& ar = r.alphas[a];
      md << " " << fixed(ar.fmd, 2) << " | " << percent(ar.style_accuracy) << " | "
         << percent(ar.content_accuracy) << " |";
      if (motion) {
        md << " " << percent(ar.motion_style_accuracy) << " | "
           << percent(ar.motion_content_accuracy) << " |";
      }
      alpha_sums[5 * a] += ar.fmd;
      alpha_sums[5 * a + 1] += ar.style_accuracy;
      alpha_sums[5 * a + 2] += ar.content_accuracy;
      alpha_sums[5 * a + 3] += ar.motion_style_accuracy;
      alpha_sums[5 * a + 4] += ar.motion_content_accuracy;
    }
    md << " " << percent(r.real_response_accuracy) << " / " << or_dash(percent(r.response_accuracy))
       << " | " << fixed(r.foot_slide_input_cm_s, 2) << " / "
       << or_dash(fixed(r.foot_slide_output_cm_s, 2)) << " |\n";
    sums[0] += r.fmd_real_vs_real;
    sums[1] += r.fmd_identity;
    sums[2] += r.real_response_accuracy;
    sums[3] += r.response_accuracy;
    sums[4] += r.foot_slide_input_cm_s;
    sums[5] += r.foot_slide_output_cm_s;
  }
  const double n = static_cast<double>(std::max<size_t>(1, report.styles.size()));
  md << "| **mean** | | " << fixed(sums[0] / n, 2) << " | " << fixed(sums[1] / n, 2) << " |";
  for (size_t a = 0; a < num_alphas; ++a) {
    md << " " << fixed(alpha_sums[5 * a] / n, 2) << " | " << percent(alpha_sums[5 * a + 1] / n)
       << " | " << percent(alpha_sums[5 * a + 2] / n) << " |";
    if (motion) {
      md << " " << percent(alpha_sums[5 * a + 3] / n) << " | " << percent(alpha_sums[5 * a + 4] / n)
         << " |";
    }
  }
  md << " " << percent(sums[2] / n) << " / " << or_dash(percent(sums[3] / n)) << " | "
     << fixed(sums[4] / n, 2) << " / " << or_dash(fixed(sums[5] / n, 2)) << " |\n";
  md << "\nMeans are over target styles. FMD: Frechet distance of the autoencoder features of "
        "judge windows against all real test windows of the target style; real vs real compares "
        "two disjoint halves of those clips (half the samples each, so it carries more "
        "small-sample bias). Accuracies are shares of windows. Foot slide: mean horizontal "
        "speed of heel and toe joints within 2.5 cm of their lowest height. Evaluation took "
     << fixed(report.seconds, 0) << " s.\n";
  if (report.has_transfer && !report.styles.empty() && !report.styles.front().alphas.empty()) {
    md << "\nMost frequent wrong style judgement per target (alpha "
       << fixed(report.styles.front().alphas.front().alpha, 1) << "): ";
    bool first = true;
    for (const StyleResult& r : report.styles) {
      if (r.most_confused_style.empty()) continue;
      md << (first ? "" : ", ") << r.style << " -> " << r.most_confused_style << " ("
         << percent(r.most_confused_style_share) << ")";
      first = false;
    }
    md << (first ? "none" : "") << ".\n";
  }
  if (report.has_transfer && !report.styles.empty() && !report.styles.front().alphas.empty()) {
    md << "\n### Smoothness (alpha " << fixed(report.styles.front().alphas.front().alpha, 1)
       << ")\n\n"
       << "Spike frames: frames where a joint's speed jumps to more than 3 times both "
          "neighbouring steps' (above 0.5 m/s), or a single frame is displaced and comes back; "
          "real clips of the evaluated set: "
       << fixed(100.0 * report.real_spike_share, 3)
       << "% of frames (goal for outputs: at most 0.1%). Above real peak: outputs whose largest "
          "joint acceleration exceeds that of every real clip (of the evaluated set) of the target "
          "style and the "
          "input's content.\n\n"
       << "| target | spike frames (input / output) | above real peak | median peak accel "
          "output, m/s^2 | largest real peak of the style, m/s^2 |\n|---|---:|---:|---:|---:|\n";
    for (const StyleResult& r : report.styles) {
      md << "| " << r.style << " | " << fixed(100.0 * r.spike_share_input, 3) << "% / "
         << fixed(100.0 * r.spike_share_output, 3) << "% | " << r.outputs_above_real_peak << " of "
         << r.outputs_with_real_peak << " | " << fixed(r.median_peak_accel_output, 1) << " | "
         << fixed(r.real_peak_accel_max, 1) << " |\n";
    }
  }
  if (report.has_transfer && !report.styles.empty() && report.has_motion &&
      report.styles.front().alphas.size() > 1) {
    const std::vector<AlphaResult>& alphas = report.styles.front().alphas;
    md << "\n### Intensity: the target's probability over alpha\n\n"
       << "The motion judges' probability of the target style (mean over windows, then over "
          "inputs) at each alpha; monotone: inputs whose probability never falls as alpha rises "
          "(goal: every input). At alpha 0: the mean joint distance of the transfers to their "
          "inputs (world positions, model skeleton; goal for neutral inputs: at most 1 cm).\n\n"
       << "| target |";
    for (const AlphaResult& a : alphas) md << " P(target) a=" << fixed(a.alpha, 1) << " |";
    md << " monotone | joint distance at alpha 0, cm |\n|---|";
    for (size_t a = 0; a < alphas.size(); ++a) md << "---:|";
    md << "---:|---:|\n";
    for (const StyleResult& r : report.styles) {
      md << "| " << r.style << " |";
      for (const AlphaResult& a : r.alphas)
        md << " " << fixed(a.motion_target_probability, 3) << " |";
      md << " " << r.inputs_monotone << " of " << r.inputs_judged_over_alphas << " | "
         << (r.alpha0_joint_distance_cm < 0.0 ? std::string("-")
                                              : fixed(r.alpha0_joint_distance_cm, 2))
         << " |\n";
    }
  }
  if (!report.style_to_style.empty()) {
    const bool with_motion = report.has_motion;
    md << "\n### Style to style (alpha " << fixed(report.styles.front().alphas.front().alpha, 1)
       << ", styled inputs to every other styled target)\n\n"
       << "Shares of the transferred windows judged the target style and the input's content "
          "(goal: content kept in at least 90%)"
       << (with_motion ? "; lowest: the lower content figure of the two families" : "")
       << ".\n\n| input style | inputs | transfers | style acc | content acc |"
       << (with_motion ? " motion style | motion content | lowest content |" : "") << "\n|---|"
       << "---:|---:|---:|---:|" << (with_motion ? "---:|---:|---:|" : "") << "\n";
    double sums[5] = {0, 0, 0, 0, 0};
    for (const StyleToStyleResult& r : report.style_to_style) {
      const double lowest = std::min(r.content_accuracy, r.motion_content_accuracy);
      md << "| " << r.input_style << " | " << r.inputs << " | " << r.transfers << " | "
         << percent(r.style_accuracy) << " | " << percent(r.content_accuracy) << " |";
      if (with_motion) {
        md << " " << percent(r.motion_style_accuracy) << " | " << percent(r.motion_content_accuracy)
           << " | " << percent(lowest) << " |";
      }
      md << "\n";
      sums[0] += r.style_accuracy;
      sums[1] += r.content_accuracy;
      sums[2] += r.motion_style_accuracy;
      sums[3] += r.motion_content_accuracy;
      sums[4] += lowest;
    }
    const double n = static_cast<double>(report.style_to_style.size());
    md << "| **mean** | | | " << percent(sums[0] / n) << " | " << percent(sums[1] / n) << " |";
    if (with_motion) {
      md << " " << percent(sums[2] / n) << " | " << percent(sums[3] / n) << " | "
         << percent(sums[4] / n) << " |";
    }
    md << "\n";
  }
  if (!report.mixes.empty()) {
    md << "\n### Mixing two styles (alpha 1, share of B " << fixed(report.mixes.front().share, 2)
       << ", neutral inputs, motion judges)\n\n"
       << "Windows whose most probable style is A, B, either, and windows where both A and B have "
          "probability at least 0.2 (goal for a 50/50 mix: either in at least 90% of windows, "
          "each with probability at least 0.2), and windows that keep the input's content. Two "
          "styles are mixed at full strength (stylizer.h).\n\n"
       << "| A + B | inputs | windows | read A | read B | read A or B | both at least 0.2 | "
          "content kept | read most as another style |\n|---|---:|---:|---:|---:|---:|---:|---:|"
          "---|\n";
    double sums[5] = {0, 0, 0, 0, 0};
    for (const MixResult& m : report.mixes) {
      md << "| " << m.style_a << " + " << m.style_b << " | " << m.inputs << " | " << m.windows
         << " | " << percent(m.read_a) << " | " << percent(m.read_b) << " | "
         << percent(m.read_either) << " | " << percent(m.both_probable) << " | "
         << percent(m.content_kept) << " | "
         << (m.most_read_other.empty()
                 ? std::string("-")
                 : m.most_read_other + " (" + percent(m.most_read_other_share) + ")")
         << " |\n";
      sums[0] += m.read_a;
      sums[1] += m.read_b;
      sums[2] += m.read_either;
      sums[3] += m.both_probable;
      sums[4] += m.content_kept;
    }
    const double n = static_cast<double>(report.mixes.size());
    md << "| **mean** | | | " << percent(sums[0] / n) << " | " << percent(sums[1] / n) << " | "
       << percent(sums[2] / n) << " | " << percent(sums[3] / n) << " | " << percent(sums[4] / n)
       << " | |\n";
  }
  if (report.has_transfer && !report.styles.empty() && !report.styles.front().alphas.empty()) {
    md << "\n### Transfers judged under noise and blur (alpha "
       << fixed(report.styles.front().alphas.front().alpha, 1) << ")\n\n"
       << "The same transferred clips judged again after 2 degrees of rotation noise and a "
          "5-frame blur, the judges' harshest condition on real clips above. A judgement that "
          "rests on patterns too fine to be motion (an adversarial pattern for the judges) would "
          "not survive it.\n\n"
       << "| target | style acc | style acc, noise + blur | content acc | content acc, noise + "
          "blur |"
       << (motion ? " motion style | motion style, noise + blur | motion content | motion "
                    "content, noise + blur |"
                  : "")
       << "\n|---|---:|---:|---:|---:|" << (motion ? "---:|---:|---:|---:|" : "") << "\n";
    double robust_sums[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (const StyleResult& r : report.styles) {
      const AlphaResult& ar = r.alphas.front();
      const double values[8] = {ar.style_accuracy,          r.perturbed_style_accuracy,
                                ar.content_accuracy,        r.perturbed_content_accuracy,
                                ar.motion_style_accuracy,   r.motion_perturbed_style_accuracy,
                                ar.motion_content_accuracy, r.motion_perturbed_content_accuracy};
      md << "| " << r.style << " |";
      for (int k = 0; k < (motion ? 8 : 4); ++k) {
        md << " " << percent(values[k]) << " |";
        robust_sums[k] += values[k];
      }
      md << "\n";
    }
    md << "| **mean** |";
    for (int k = 0; k < (motion ? 8 : 4); ++k) md << " " << percent(robust_sums[k] / n) << " |";
    md << "\n";
  }
  if (!report.cells.empty()) {
    // Target style x input content: where a transfer fails, all or nothing (issue 14).
    const std::string al = fixed(report.styles.front().alphas.front().alpha, 1);
    md << "\n### Target style x input content (alpha " << al << ")\n\n"
       << "Share of each cell's transferred windows judged the target style, and the input's "
          "content, by the conv judges"
       << (motion ? " and the motion judges; lowest: the lower style figure" : "") << ".\n\n"
       << "| target | content | windows | style | content |"
       << (motion ? " motion windows | motion style | motion content | lowest style |" : "")
       << "\n|---|---|---:|---:|---:|" << (motion ? "---:|---:|---:|---:|" : "") << "\n";
    for (const CellResult& c : report.cells) {
      md << "| " << c.target << " | " << c.content << " | " << c.windows << " | "
         << percent(c.style_accuracy) << " | " << percent(c.content_accuracy) << " |";
      if (motion) {
        md << " " << c.motion_windows << " | " << percent(c.motion_style_accuracy) << " | "
           << percent(c.motion_content_accuracy) << " | "
           << percent(std::min(c.style_accuracy, c.motion_style_accuracy)) << " |";
      }
      md << "\n";
    }
  }
  if (!report.contents.empty()) {
    const std::string al = fixed(report.styles.front().alphas.front().alpha, 1);
    md << "\n### Content kept, per input content (all targets, alpha " << al << ")\n\n"
       << "| content | real windows | judge on real | transferred windows | content acc | "
          "same family | most often judged instead |"
       << (motion ? " motion judge on real | motion content acc |" : "")
       << "\n|---|---:|---:|---:|---:|---:|---|" << (motion ? "---:|---:|" : "") << "\n";
    for (const ContentResult& c : report.contents) {
      md << "| " << c.content << " | " << c.real_windows << " | " << percent(c.real_accuracy)
         << " | " << c.transferred_windows << " | " << percent(c.transferred_accuracy) << " | "
         << percent(c.family_accuracy) << " | "
         << (c.most_confused.empty()
                 ? std::string("-")
                 : c.most_confused + " (" + percent(c.most_confused_share) + ")")
         << " |";
      if (motion) {
        md << " " << percent(c.motion_real_accuracy) << " | "
           << percent(c.motion_transferred_accuracy) << " |";
      }
      md << "\n";
    }
  }
  return md.str();
}

}  // namespace styleerd
