#include "core/train/taught_eval.h"

#include <algorithm>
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

// Windows of `features` the style judge reads as class `target`: (hits, windows).
Result<std::pair<int, int>> style_hits(const MotionJudges& judge, const ClipFeatures& features,
                                       int target) {
  const Windows w = windows_of(features.num_frames, judge.window_frames(), judge.stride_frames());
  if (w.starts.empty() || w.length < kMinMotionWindowFrames) return std::make_pair(0, 0);
  Result<std::vector<int>> read = judge.classify(MotionLabel::kStyle, features, w.starts, w.length);
  if (!read) return Error{read.error()};
  const int hits = static_cast<int>(std::count(read->begin(), read->end(), target));
  return std::make_pair(hits, static_cast<int>(read->size()));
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
      Result<std::pair<int, int>> h = style_hits(*partial, *f, cls);
      if (!h) return Error{h.error()};
      held_hits += h->first;
      held_windows += h->second;
    }
  }
  report.judge_held_out_windows = held_windows;
  report.judge_held_out_accuracy = share(held_hits, held_windows);
  say("taught eval: the judge reads " + std::to_string(100 * report.judge_held_out_accuracy) +
      "% of " + std::to_string(held_windows) + " windows of held-out contents right");

  // Real takes of the teaching contents (the judge never saw any): how it reads a real walk
  // or run of the style, and of the neutral style.
  {
    int hits[2] = {0, 0}, windows[2] = {0, 0};
    for (const LabeledClip* t : teaching_takes) {
      const int k = t->style == o.style ? 0 : 1;
      Result<std::pair<int, int>> h = style_hits(*judge, t->features, target);
      if (!h) return Error{t->path + ": " + h.error()};
      hits[k] += h->first;
      windows[k] += h->second;
    }
    report.teaching_style_windows = windows[0];
    report.teaching_style_share = share(hits[0], windows[0]);
    report.teaching_neutral_windows = windows[1];
    report.teaching_neutral_share = share(hits[1], windows[1]);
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

  std::vector<int> alpha_hits(o.alphas.size()), alpha_windows(o.alphas.size()),
      alpha_content_hits(o.alphas.size()), alpha_content_windows(o.alphas.size());
  std::vector<FeatureRows> alpha_rows(o.alphas.size());
  int input_hits = 0, input_windows = 0, input_content_hits = 0, input_content_windows = 0;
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
    Result<std::pair<int, int>> in = style_hits(*judge, input.features, target);
    if (!in) return Error{input.path + ": " + in.error()};
    Result<std::pair<int, int>> in_content = content_hits(judges, input.features, input.content);
    if (!in_content) return Error{input.path + ": " + in_content.error()};
    input_hits += in->first;
    input_windows += in->second;
    input_content_hits += in_content->first;
    input_content_windows += in_content->second;
    row[1] += in->first;
    row[2] += in->second;
    if (Status s = add_fmd_rows(judges, input.features, input_rows); !s) return Error{s.error()};
    for (size_t a = 0; a < o.alphas.size(); ++a) {
      Result<Clip> out = transfer(input, o.style, o.alphas[a]);
      if (!out) return Error{input.path + ": " + out.error()};
      Result<ClipFeatures> f = extract_features(*out);
      if (!f) return Error{input.path + ": " + f.error()};
      Result<std::pair<int, int>> h = style_hits(*judge, *f, target);
      if (!h) return Error{input.path + ": " + h.error()};
      Result<std::pair<int, int>> c = content_hits(judges, *f, input.content);
      if (!c) return Error{input.path + ": " + c.error()};
      alpha_hits[a] += h->first;
      alpha_windows[a] += h->second;
      alpha_content_hits[a] += c->first;
      alpha_content_windows[a] += c->second;
      if (Status s = add_fmd_rows(judges, *f, alpha_rows[a]); !s) return Error{s.error()};
      if (a == 0) {
        row[3] += h->first;
        row[4] += h->second;
        row[5] += c->first;
        row[6] += c->second;
      }
    }
    say("taught eval: " + input.path + " done");
  }
  if (report.inputs == 0) return Error{"taught eval: no neutral input of the chosen contents"};
  report.input_style_share = share(input_hits, input_windows);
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
    r.windows = alpha_windows[a];
    r.style_share = share(alpha_hits[a], alpha_windows[a]);
    r.content_windows = alpha_content_windows[a];
    r.content_kept = share(alpha_content_hits[a], alpha_content_windows[a]);
    r.fmd = fmd(alpha_rows[a]);
    report.alphas.push_back(r);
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
     << " | content kept (conv judge) | FMD vs real " << r.style << " |\n|---|---:|---:|---:|\n";
  std::snprintf(buf, sizeof(buf), "| untouched inputs | %.1f%% | %.1f%% | %.2f |\n",
                100 * r.input_style_share, 100 * r.input_content_kept, r.fmd_inputs);
  md << buf;
  for (const TaughtAlpha& a : r.alphas) {
    std::snprintf(buf, sizeof(buf), "| alpha %.2g | %.1f%% (%d windows) | %.1f%% | %.2f |\n",
                  a.alpha, 100 * a.style_share, a.windows, 100 * a.content_kept, a.fmd);
    md << buf;
  }
  std::snprintf(buf, sizeof(buf), "| (real neutral takes) | | | %.2f |\n", r.fmd_neutral);
  md << buf;
  std::snprintf(buf, sizeof(buf),
                "| (real %s takes of the teaching contents) | %.1f%% (%d windows) | | |\n",
                r.style.c_str(), 100 * r.teaching_style_share, r.teaching_style_windows);
  md << buf;
  std::snprintf(buf, sizeof(buf),
                "| (real neutral takes of the teaching contents) | %.1f%% (%d windows) | | |\n\n",
                100 * r.teaching_neutral_share, r.teaching_neutral_windows);
  md << buf;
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
