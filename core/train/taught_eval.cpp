#include "core/train/taught_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/train/eval_metrics.h"

namespace styleerd {

namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

struct Windows {
  std::vector<int> starts;
  int length = 0;
};

Windows windows_of(int num_frames, int length, int stride) {
  Windows w;
  w.length = window_length(num_frames, length);
  w.starts = window_starts(num_frames, length, stride);
  return w;
}

// How the style judge reads the windows of `features`: those read as class `target`, the
// windows, and the sum of the judge's probabilities of `target`.
// The log-odds sum is the judge's decision value, log P(target) - log P(any other class),
// clamped to +-kMaxLogOdds where a probability is 0 or 1 in float.
constexpr double kMaxLogOdds = 30.0;

struct StyleHits {
  int hits = 0, windows = 0;
  double probability = 0.0, log_odds = 0.0;
  StyleHits& operator+=(const StyleHits& o) {
    hits += o.hits;
    windows += o.windows;
    probability += o.probability;
    log_odds += o.log_odds;
    return *this;
  }
};

double log_odds_of(const std::vector<float>& p, int target) {
  double others = 0.0;
  for (size_t k = 0; k < p.size(); ++k) {
    if (static_cast<int>(k) != target) others += p[k];
  }
  const double mine = p[static_cast<size_t>(target)];
  if (mine <= 0.0) return -kMaxLogOdds;
  if (others <= 0.0) return kMaxLogOdds;
  return std::clamp(std::log(mine) - std::log(others), -kMaxLogOdds, kMaxLogOdds);
}

Result<StyleHits> style_hits(const MotionJudges& judge, const ClipFeatures& features, int target) {
  const Windows w = windows_of(features.num_frames, judge.window_frames(), judge.stride_frames());
  StyleHits h;
  if (w.starts.empty() || w.length < kMinMotionWindowFrames) return h;
  Result<std::vector<WindowReading>> read = judge.read_windows(features, w.starts, w.length);
  if (!read) return Error{read.error()};
  for (const WindowReading& r : *read) {
    const int cls =
        static_cast<int>(std::max_element(r.style.begin(), r.style.end()) - r.style.begin());
    h.hits += cls == target ? 1 : 0;
    h.probability += r.style[static_cast<size_t>(target)];
    h.log_odds += log_odds_of(r.style, target);
  }
  h.windows = static_cast<int>(read->size());
  return h;
}

Result<std::pair<int, int>> content_hits(const Judges& judges, const ClipFeatures& features,
                                         const std::string& content) {
  const int target = judges.find_content(content);
  const Windows w = windows_of(features.num_frames, judges.window_frames(), 12);
  if (w.starts.empty() || w.length < Judges::kMinWindowFrames) return std::make_pair(0, 0);
  Result<std::vector<int>> read =
      judges.classify(JudgeKind::kContent, features, w.starts, w.length);
  if (!read) return Error{read.error()};
  const int hits = static_cast<int>(std::count(read->begin(), read->end(), target));
  return std::make_pair(hits, static_cast<int>(read->size()));
}

Status add_fmd_rows(const Judges& judges, const ClipFeatures& features, FeatureRows& rows) {
  const Windows w = windows_of(features.num_frames, judges.window_frames(), 8);
  if (w.starts.empty() || w.length < Judges::kMinWindowFrames) return Status::Ok();
  Result<FeatureRows> f = judges.fmd_features(features, w.starts, w.length);
  if (!f) return Error{f.error()};
  if (rows.dim == 0) rows.dim = f->dim;
  rows.append(*f);
  return Status::Ok();
}

double share(int hits, int total) { return total > 0 ? static_cast<double>(hits) / total : 0.0; }
double mean_of(double sum, int n) { return n > 0 ? sum / n : 0.0; }

}  // namespace

Result<TaughtEvalReport> evaluate_taught_style(const std::vector<LabeledClip>& takes,
                                               const std::vector<LabeledClip>& inputs,
                                               const Judges& judges, const TransferFn& transfer,
                                               const TaughtEvalOptions& o) {
  auto say = [&](const std::string& line) {
    if (o.log) o.log(line);
  };
  TaughtEvalReport report;
  report.style = o.style;
  if (o.style.empty() || o.style == o.neutral_style) {
    return Error{"taught eval: the taught style must be named and not the neutral style"};
  }
  if (o.alphas.empty()) return Error{"taught eval: no alpha to judge"};
  if (!transfer) return Error{"taught eval: no model to transfer with"};
  std::vector<JudgeTake> judge_takes;
  std::vector<const LabeledClip*> style_takes;
  // Contents both classes have: a content of one class only would teach the judge the
  // content instead of the style.
  std::vector<std::string> style_contents, neutral_contents;
  for (const LabeledClip& t : takes) {
    if (t.style == o.style) style_contents.push_back(t.content);
    if (t.style == o.neutral_style) neutral_contents.push_back(t.content);
  }
  std::vector<const LabeledClip*> teaching_takes;
  for (const LabeledClip& t : takes) {
    if (t.style != o.style && t.style != o.neutral_style) continue;
    if (contains(o.teaching_contents, t.content)) {
      teaching_takes.push_back(&t);
      continue;
    }
    if (!contains(style_contents, t.content) || !contains(neutral_contents, t.content)) continue;
    judge_takes.push_back({&t.model_clip, t.style, t.content});
    if (t.style == o.style) {
      ++report.judge_style_takes;
      style_takes.push_back(&t);
    } else {
      ++report.judge_neutral_takes;
    }
    if (!contains(report.judge_contents, t.content)) report.judge_contents.push_back(t.content);
  }
  if (report.judge_style_takes == 0 || report.judge_neutral_takes == 0) {
    return Error{"taught eval: the judge needs takes of '" + o.style + "' and of '" +
                 o.neutral_style + "' with contents other than the teaching clips' (found " +
                 std::to_string(report.judge_style_takes) + " and " +
                 std::to_string(report.judge_neutral_takes) + ")"};
  }
  std::sort(report.judge_contents.begin(), report.judge_contents.end());
  say("taught eval: style judge on " + std::to_string(report.judge_style_takes) + " takes of " +
      o.style + " and " + std::to_string(report.judge_neutral_takes) + " of " + o.neutral_style);
  Result<MotionJudges> judge = MotionJudges::train(judge_takes, judge_takes, o.judge, {});
  if (!judge) return Error{judge.error()};
  const int target = judge->find_style(o.style);

  // Leave one content out.
  int held_hits = 0, held_windows = 0;
  for (const std::string& content : report.judge_contents) {
    std::vector<JudgeTake> rest, held;
    for (const JudgeTake& t : judge_takes) (t.content == content ? held : rest).push_back(t);
    const bool both = std::any_of(rest.begin(), rest.end(),
                                  [&](const JudgeTake& t) { return t.style == o.style; }) &&
                      std::any_of(rest.begin(), rest.end(),
                                  [&](const JudgeTake& t) { return t.style == o.neutral_style; });
    if (!both) continue;
    Result<MotionJudges> partial = MotionJudges::train(rest, rest, o.judge, {});
    if (!partial) return Error{partial.error()};
    for (const JudgeTake& t : held) {
      Result<ClipFeatures> f = extract_features(*t.model_clip);
      if (!f) return Error{f.error()};
      const int cls = partial->find_style(t.style);
      Result<StyleHits> h = style_hits(*partial, *f, cls);
      if (!h) return Error{h.error()};
      held_hits += h->hits;
      held_windows += h->windows;
    }
  }
  report.judge_held_out_windows = held_windows;
  report.judge_held_out_accuracy = share(held_hits, held_windows);
  say("taught eval: the judge reads " + std::to_string(100 * report.judge_held_out_accuracy) +
      "% of " + std::to_string(held_windows) + " windows of held-out contents right");

  // Real takes of the teaching contents (the judge never saw any): how it reads a real walk
  // or run of the style, and of the neutral style.
  {
    StyleHits hits[2];
    for (const LabeledClip* t : teaching_takes) {
      Result<StyleHits> h = style_hits(*judge, t->features, target);
      if (!h) return Error{t->path + ": " + h.error()};
      hits[t->style == o.style ? 0 : 1] += *h;
    }
    report.teaching_style_windows = hits[0].windows;
    report.teaching_style_share = share(hits[0].hits, hits[0].windows);
    report.teaching_style_probability = mean_of(hits[0].probability, hits[0].windows);
    report.teaching_style_log_odds = mean_of(hits[0].log_odds, hits[0].windows);
    report.teaching_neutral_windows = hits[1].windows;
    report.teaching_neutral_share = share(hits[1].hits, hits[1].windows);
    report.teaching_neutral_probability = mean_of(hits[1].probability, hits[1].windows);
    report.teaching_neutral_log_odds = mean_of(hits[1].log_odds, hits[1].windows);
  }

  // The same real takes of the style passed through the model as neutral inputs: at alpha 0
  // (the neutral branch alone, what the model makes of the clip before any style) and at
  // alpha 1 (to the taught style). How far the model itself carries the style.
  if (o.through_model) {
    StyleHits at[2];
    for (const LabeledClip* t : teaching_takes) {
      if (t->style != o.style) continue;
      LabeledClip as_neutral = *t;
      as_neutral.style = o.neutral_style;
      as_neutral.path = t->path + " (as a neutral input)";
      for (int k = 0; k < 2; ++k) {
        Result<Clip> out = transfer(as_neutral, o.style, k == 0 ? 0.0f : 1.0f);
        if (!out) return Error{as_neutral.path + ": " + out.error()};
        Result<ClipFeatures> f = extract_features(*out);
        if (!f) return Error{as_neutral.path + ": " + f.error()};
        Result<StyleHits> h = style_hits(*judge, *f, target);
        if (!h) return Error{as_neutral.path + ": " + h.error()};
        at[k] += *h;
      }
    }
    report.through_model_windows = at[0].windows;
    for (int k = 0; k < 2; ++k) {
      report.through_model_share[k] = share(at[k].hits, at[k].windows);
      report.through_model_log_odds[k] = mean_of(at[k].log_odds, at[k].windows);
    }
  }

  FeatureRows real_rows, neutral_rows, input_rows;
  for (const LabeledClip* t : style_takes) {
    if (Status s = add_fmd_rows(judges, t->features, real_rows); !s) return Error{s.error()};
  }
  for (const JudgeTake& t : judge_takes) {
    if (t.style != o.neutral_style) continue;
    Result<ClipFeatures> f = extract_features(*t.model_clip);
    if (!f) return Error{f.error()};
    if (Status s = add_fmd_rows(judges, *f, neutral_rows); !s) return Error{s.error()};
  }

  // Mixing: each built-in style the taught style is mixed with must be known to the built-in
  // judges (and to the model: the transfer says so).
  const bool mixing = !o.mix_with.empty();
  std::vector<int> builtin_targets;
  if (mixing) {
    if (!o.mix_transfer) return Error{"taught eval: mixing needs a model that mixes"};
    if (o.builtin_judges == nullptr) {
      return Error{"taught eval: mixing needs the built-in styles' motion judges"};
    }
    if (!(o.mix >= 0.0f && o.mix <= 1.0f)) {
      return Error{"taught eval: the mix must be in [0, 1]"};
    }
    for (const std::string& with : o.mix_with) {
      const int k = o.builtin_judges->find_style(with);
      if (k < 0 || with == o.style || with == o.neutral_style) {
        return Error{"taught eval: '" + with +
                     "' is not a built-in style the motion judges know (the taught style and "
                     "the neutral style are not mixed with)"};
      }
      builtin_targets.push_back(k);
    }
  }
  // Per mixed style: taught judge on pure B, on the mix; built-in judges on pure taught, pure
  // B, the mix; content on the mix.
  struct MixSums {
    StyleHits taught_on_taught, taught_on_b, taught_on_mix, builtin_on_taught, builtin_on_b,
        builtin_on_mix;
    int content_hits = 0, content_windows = 0;
  };
  std::vector<MixSums> mix_sums(o.mix_with.size());

  std::vector<StyleHits> alpha_hits(o.alphas.size());
  std::vector<int> alpha_content_hits(o.alphas.size()), alpha_content_windows(o.alphas.size());
  std::vector<FeatureRows> alpha_rows(o.alphas.size());
  StyleHits input_hits;
  int input_content_hits = 0, input_content_windows = 0;
  std::map<std::string, std::vector<int>> per_content;  // inputs, in hits/win, out hits/win, kept
  for (const LabeledClip& input : inputs) {
    if (input.style != o.neutral_style) continue;
    if (!o.input_contents.empty() && !contains(o.input_contents, input.content)) continue;
    if (judges.find_content(input.content) < 0) {
      return Error{input.path + ": the content judge does not know content '" + input.content +
                   "'"};
    }
    ++report.inputs;
    std::vector<int>& row = per_content[input.content];
    row.resize(7);
    ++row[0];
    Result<StyleHits> in = style_hits(*judge, input.features, target);
    if (!in) return Error{input.path + ": " + in.error()};
    Result<std::pair<int, int>> in_content = content_hits(judges, input.features, input.content);
    if (!in_content) return Error{input.path + ": " + in_content.error()};
    input_hits += *in;
    input_content_hits += in_content->first;
    input_content_windows += in_content->second;
    row[1] += in->hits;
    row[2] += in->windows;
    if (Status s = add_fmd_rows(judges, input.features, input_rows); !s) return Error{s.error()};
    for (size_t a = 0; a < o.alphas.size(); ++a) {
      Result<Clip> out = transfer(input, o.style, o.alphas[a]);
      if (!out) return Error{input.path + ": " + out.error()};
      Result<ClipFeatures> f = extract_features(*out);
      if (!f) return Error{input.path + ": " + f.error()};
      Result<StyleHits> h = style_hits(*judge, *f, target);
      if (!h) return Error{input.path + ": " + h.error()};
      Result<std::pair<int, int>> c = content_hits(judges, *f, input.content);
      if (!c) return Error{input.path + ": " + c.error()};
      alpha_hits[a] += *h;
      alpha_content_hits[a] += c->first;
      alpha_content_windows[a] += c->second;
      if (Status s = add_fmd_rows(judges, *f, alpha_rows[a]); !s) return Error{s.error()};
      if (a == 0) {
        row[3] += h->hits;
        row[4] += h->windows;
        row[5] += c->first;
        row[6] += c->second;
      }
    }
    if (mixing) {
      Result<Clip> pure = transfer(input, o.style, 1.0f);
      if (!pure) return Error{input.path + ": " + pure.error()};
      Result<ClipFeatures> pure_f = extract_features(*pure);
      if (!pure_f) return Error{input.path + ": " + pure_f.error()};
      for (size_t m = 0; m < o.mix_with.size(); ++m) {
        MixSums& sums = mix_sums[m];
        const int bt = builtin_targets[m];
        Result<StyleHits> on_taught = style_hits(*o.builtin_judges, *pure_f, bt);
        if (!on_taught) return Error{input.path + ": " + on_taught.error()};
        sums.builtin_on_taught += *on_taught;
        Result<Clip> to_b = transfer(input, o.mix_with[m], 1.0f);
        if (!to_b) return Error{input.path + ": " + to_b.error()};
        Result<ClipFeatures> b_f = extract_features(*to_b);
        if (!b_f) return Error{input.path + ": " + b_f.error()};
        Result<Clip> mixed = o.mix_transfer(input, o.style, o.mix_with[m], o.mix);
        if (!mixed) return Error{input.path + ": " + mixed.error()};
        Result<ClipFeatures> mix_f = extract_features(*mixed);
        if (!mix_f) return Error{input.path + ": " + mix_f.error()};
        auto judge_into = [&](const MotionJudges& j, const ClipFeatures& f, int cls,
                              StyleHits& sum) -> Status {
          Result<StyleHits> h = style_hits(j, f, cls);
          if (!h) return Error{input.path + ": " + h.error()};
          sum += *h;
          return Status::Ok();
        };
        for (Status s : {judge_into(*judge, *pure_f, target, sums.taught_on_taught),
                         judge_into(*judge, *b_f, target, sums.taught_on_b),
                         judge_into(*judge, *mix_f, target, sums.taught_on_mix),
                         judge_into(*o.builtin_judges, *b_f, bt, sums.builtin_on_b),
                         judge_into(*o.builtin_judges, *mix_f, bt, sums.builtin_on_mix)}) {
          if (!s) return Error{s.error()};
        }
        Result<std::pair<int, int>> c = content_hits(judges, *mix_f, input.content);
        if (!c) return Error{input.path + ": " + c.error()};
        sums.content_hits += c->first;
        sums.content_windows += c->second;
      }
    }
    say("taught eval: " + input.path + " done");
  }
  if (report.inputs == 0) return Error{"taught eval: no neutral input of the chosen contents"};
  report.input_style_share = share(input_hits.hits, input_hits.windows);
  report.input_style_probability = mean_of(input_hits.probability, input_hits.windows);
  report.input_style_log_odds = mean_of(input_hits.log_odds, input_hits.windows);
  report.input_content_kept = share(input_content_hits, input_content_windows);
  auto fmd = [&](const FeatureRows& a) -> double {
    Result<double> d = frechet_distance(a, real_rows);
    return d ? *d : -1.0;
  };
  report.fmd_inputs = fmd(input_rows);
  report.fmd_neutral = fmd(neutral_rows);
  for (size_t a = 0; a < o.alphas.size(); ++a) {
    TaughtAlpha r;
    r.alpha = o.alphas[a];
    r.windows = alpha_hits[a].windows;
    r.style_share = share(alpha_hits[a].hits, alpha_hits[a].windows);
    r.style_probability = mean_of(alpha_hits[a].probability, alpha_hits[a].windows);
    r.style_log_odds = mean_of(alpha_hits[a].log_odds, alpha_hits[a].windows);
    r.content_windows = alpha_content_windows[a];
    r.content_kept = share(alpha_content_hits[a], alpha_content_windows[a]);
    r.fmd = fmd(alpha_rows[a]);
    report.alphas.push_back(r);
  }
  for (size_t m = 0; m < o.mix_with.size(); ++m) {
    const MixSums& sums = mix_sums[m];
    TaughtMix r;
    r.with = o.mix_with[m];
    r.mix = o.mix;
    r.windows = sums.taught_on_mix.windows;
    r.taught_share_pure_taught = share(sums.taught_on_taught.hits, sums.taught_on_taught.windows);
    r.taught_share_pure_b = share(sums.taught_on_b.hits, sums.taught_on_b.windows);
    r.taught_share = share(sums.taught_on_mix.hits, sums.taught_on_mix.windows);
    r.taught_probability = mean_of(sums.taught_on_mix.probability, sums.taught_on_mix.windows);
    r.builtin_windows = sums.builtin_on_mix.windows;
    r.builtin_share_pure_taught =
        share(sums.builtin_on_taught.hits, sums.builtin_on_taught.windows);
    r.builtin_share_pure_b = share(sums.builtin_on_b.hits, sums.builtin_on_b.windows);
    r.builtin_share = share(sums.builtin_on_mix.hits, sums.builtin_on_mix.windows);
    r.content_kept = share(sums.content_hits, sums.content_windows);
    report.mixes.push_back(r);
  }
  for (const auto& [content, row] : per_content) {
    TaughtContentRow r;
    r.content = content;
    r.inputs = row[0];
    r.input_style_share = share(row[1], row[2]);
    r.style_share = share(row[3], row[4]);
    r.content_kept = share(row[5], row[6]);
    report.contents.push_back(r);
  }
  return report;
}

std::string format_taught_markdown(const TaughtEvalReport& r) {
  std::ostringstream md;
  char buf[512];
  std::string contents;
  for (const std::string& c : r.judge_contents) contents += (contents.empty() ? "" : ", ") + c;
  std::snprintf(buf, sizeof(buf),
                "Style judge for **%s** (motion features, logistic regression): %d takes of %s "
                "and %d neutral takes of the same actors, contents %s; leave one content out it "
                "reads %.1f%% of %d held-out windows right.\n\n",
                r.style.c_str(), r.judge_style_takes, r.style.c_str(), r.judge_neutral_takes,
                contents.c_str(), 100 * r.judge_held_out_accuracy, r.judge_held_out_windows);
  md << buf;
  md << "| transfer of " << r.inputs << " neutral inputs | read as " << r.style
     << " | judge's mean P(" << r.style
     << "), mean log-odds | content kept (conv judge) | FMD vs real " << r.style
     << " |\n|---|---:|---:|---:|---:|\n";
  std::snprintf(buf, sizeof(buf), "| untouched inputs | %.1f%% | %.3f, %+.1f | %.1f%% | %.2f |\n",
                100 * r.input_style_share, r.input_style_probability, r.input_style_log_odds,
                100 * r.input_content_kept, r.fmd_inputs);
  md << buf;
  for (const TaughtAlpha& a : r.alphas) {
    std::snprintf(buf, sizeof(buf),
                  "| alpha %.2g | %.1f%% (%d windows) | %.3f, %+.1f | %.1f%% | %.2f |\n", a.alpha,
                  100 * a.style_share, a.windows, a.style_probability, a.style_log_odds,
                  100 * a.content_kept, a.fmd);
    md << buf;
  }
  std::snprintf(buf, sizeof(buf), "| (real neutral takes) | | | | %.2f |\n", r.fmd_neutral);
  md << buf;
  std::snprintf(
      buf, sizeof(buf),
      "| (real %s takes of the teaching contents) | %.1f%% (%d windows) | %.3f, %+.1f | | "
      "|\n",
      r.style.c_str(), 100 * r.teaching_style_share, r.teaching_style_windows,
      r.teaching_style_probability, r.teaching_style_log_odds);
  md << buf;
  std::snprintf(buf, sizeof(buf),
                "| (real neutral takes of the teaching contents) | %.1f%% (%d windows) | %.3f, "
                "%+.1f | | |\n\n",
                100 * r.teaching_neutral_share, r.teaching_neutral_windows,
                r.teaching_neutral_probability, r.teaching_neutral_log_odds);
  md << buf;
  if (r.through_model_windows > 0) {
    std::snprintf(buf, sizeof(buf),
                  "The real %s takes of the teaching contents passed through the model as neutral "
                  "inputs are read as %s in %.1f%% of %d windows at alpha 0 (mean log-odds %+.1f) "
                  "and %.1f%% at alpha 1 (%+.1f).\n\n",
                  r.style.c_str(), r.style.c_str(), 100 * r.through_model_share[0],
                  r.through_model_windows, r.through_model_log_odds[0],
                  100 * r.through_model_share[1], r.through_model_log_odds[1]);
    md << buf;
  }
  if (!r.mixes.empty()) {
    md << "Mixing " << r.style << " with built-in styles (alpha 1; the taught judge reads "
       << r.style << ", the built-in motion judges read the other style):\n\n"
       << "| mixed with | share of it | read as " << r.style << ": " << r.style
       << " alone / mix / other alone | P(" << r.style
       << ") of the mix | read as the other: " << r.style
       << " alone / mix / other alone | content kept (mix) |\n|---|---:|---:|---:|---:|---:|\n";
    for (const TaughtMix& m : r.mixes) {
      std::snprintf(buf, sizeof(buf),
                    "| %s | %.2g | %.1f%% / %.1f%% / %.1f%% | %.3f | %.1f%% / %.1f%% / %.1f%% | "
                    "%.1f%% |\n",
                    m.with.c_str(), m.mix, 100 * m.taught_share_pure_taught, 100 * m.taught_share,
                    100 * m.taught_share_pure_b, m.taught_probability,
                    100 * m.builtin_share_pure_taught, 100 * m.builtin_share,
                    100 * m.builtin_share_pure_b, 100 * m.content_kept);
      md << buf;
    }
    md << "\n";
  }
  md << "| input content | inputs | untouched read as " << r.style << " | alpha "
     << (r.alphas.empty() ? 1.0f : r.alphas[0].alpha) << " read as " << r.style
     << " | content kept |\n|---|---:|---:|---:|---:|\n";
  for (const TaughtContentRow& c : r.contents) {
    std::snprintf(buf, sizeof(buf), "| %s | %d | %.1f%% | %.1f%% | %.1f%% |\n", c.content.c_str(),
                  c.inputs, 100 * c.input_style_share, 100 * c.style_share, 100 * c.content_kept);
    md << buf;
  }
  return md.str();
}

}  // namespace styleerd
