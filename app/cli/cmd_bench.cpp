// styleerd bench: speed of the stylizer on this machine (docs/PERFORMANCE.md).
#include <sys/resource.h>

#include <time.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/cli/commands.h"
#include "app/cli/motion_options.h"
#include "app/flags/flags.h"
#include "core/io/motion_file.h"
#include "core/model/stylizer.h"
#include "core/motion/resample.h"
#include "core/pipeline/stylize_pipeline.h"

namespace styleerd::cli {

namespace {

struct BenchFlags {
  std::string model_path = default_model_path(), clip_path;
  int repeats = 9;
  bool torch = false;
};

void declare_flags(CLI::App& app, BenchFlags& flags) {
  app.footer(
      "Measures the stylizer on one thread: microseconds per frame online (all branches, active\n"
      "branches only, and all at alpha 0.5 where the input residual decodes twice; the fast path, "
      "and\n"
      "LibTorch with --torch), whole-clip time for 60, 90, 120 and 300 frames (prepare =\n"
      "retarget, features, encoder and neutral branch; stylize = the target's branch the first\n"
      "time, weighted sum, decoder, clip rebuild, foot lock, retarget back), the time to\n"
      "re-stylize a cached 300-frame clip after a slider change, with --torch the largest\n"
      "difference between the two backends, style to style through the neutral style (online,\n"
      "and a slider change), and peak memory.\n"
      "Times are wall-clock medians over the repeats (the minimum in brackets), and the\n"
      "thread's CPU time (what one free core would take on a loaded machine).");
  add_model_flag(app, flags.model_path);
  app.add_option("--clip", flags.clip_path,
                 "motion file to stylize, tiled to 300 frames (default: a synthetic\n"
                 "swinging motion on the model skeleton)")
      ->type_name("F");
  app.add_option("--repeats", flags.repeats, "repetitions per measurement")
      ->type_name("N")
      ->check(flags::whole_number_in({1, 1000}))
      ->capture_default_str();
  app.add_flag("--torch", flags.torch,
               "also time LibTorch (runs the LibTorch tools, styleerd-train)");
}

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of this thread: on a loaded machine it shows what one free core would take.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Stat {
  double median = 0, min = 0;
};

Stat stat_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front()};
}

// Joints of the model skeleton swinging about `pose` (the data's mean pose: the model's own
// rest pose may not stand, bandai2's lies on its side and is refused as a biped), the root
// walking forward: timing does not depend on what the motion looks like.
Clip synthetic_clip(const Skeleton& skeleton, int frames, double fps,
                    const std::vector<glm::quat>& pose) {
  Clip clip;
  clip.name = "synthetic";
  clip.skeleton = skeleton;
  clip.fps = fps;
  clip.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const float t = static_cast<float>(f / fps);
    std::span<glm::quat> q = clip.rotations(f);
    for (int j = 0; j < skeleton.num_joints(); ++j) {
      const glm::quat base = j < static_cast<int>(pose.size()) ? pose[j] : glm::quat(1, 0, 0, 0);
      q[j] = glm::normalize(base * glm::quat(glm::vec3(0.3f * std::sin(6.0f * t + j),
                                                       0.2f * std::cos(4.0f * t + 0.5f * j),
                                                       0.1f * std::sin(3.0f * t + 2.0f * j))));
    }
    clip.root_translations[f] = skeleton.rest_offsets[0] + glm::vec3(0, 0, 1.2f * t);
  }
  return clip;
}

// The first `frames` frames of `clip`, repeating it (root path continued) when shorter.
Clip tiled(const Clip& clip, int frames) {
  Clip out = clip;
  out.local_translations.clear();
  out.local_scales.clear();
  out.resize(frames);
  const int n = clip.num_frames(), J = clip.num_joints();
  const glm::vec3 step = clip.root_translations[n - 1] - clip.root_translations[0];
  for (int f = 0; f < frames; ++f) {
    const int src = f % n;
    std::copy_n(clip.rotations(src).begin(), J, out.rotations(f).begin());
    const glm::vec3 shift = static_cast<float>(f / n) * glm::vec3(step.x, 0, step.z);
    out.root_translations[f] = clip.root_translations[src] + shift;
  }
  if (clip.has_local_translations()) {
    out.local_translations.resize(static_cast<size_t>(frames) * J);
    for (int f = 0; f < frames; ++f) {
      for (int j = 0; j < J; ++j) {
        out.local_translations[static_cast<size_t>(f) * J + j] =
            j == 0 ? out.root_translations[f] : clip.translation(f % n, j);
      }
    }
  }
  return out;
}

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  }
  return "unknown CPU";
}

int run_bench(const BenchFlags& flags, const CliContext& context) {
  const int repeats = flags.repeats;
  const std::string& model_path = flags.model_path;
  Result<std::unique_ptr<Stylizer>> loaded = Stylizer::load(model_path);
  if (!loaded) {
    std::fprintf(stderr, "styleerd bench: %s\n", loaded.error().c_str());
    return 1;
  }
  Stylizer& s = **loaded;
  // The backends to time: LibTorch first when asked (and this binary has it), then the fast
  // path, which stays selected at the end of each loop.
  std::vector<bool> fast_flags = {true};
  if (flags.torch) {
    if (context.torch_generator == nullptr) {
      std::fprintf(stderr, "styleerd bench: --torch needs the LibTorch tools (styleerd-train)\n");
      return 1;
    }
    fast_flags = {false, true};
  }
  auto use_backend = [&](bool fast) -> bool {
    if (fast) {
      s.set_generator(nullptr);
      return true;
    }
    Result<std::unique_ptr<GeneratorBackend>> torch = context.torch_generator(s.model());
    if (!torch) {
      std::fprintf(stderr, "styleerd bench: %s\n", torch.error().c_str());
      return false;
    }
    s.set_generator(std::move(torch).value());
    return true;
  };
  auto backend_name = [](bool fast) { return fast ? "fast path" : "LibTorch"; };

  Clip base;
  if (!flags.clip_path.empty()) {
    Result<Clip> read = read_motion(flags.clip_path);
    if (!read) {
      std::fprintf(stderr, "styleerd bench: %s\n", read.error().c_str());
      return 1;
    }
    base = std::abs(read->fps - s.fps()) > 1e-6 ? resample(*read, s.fps()) : *read;
    base = tiled(base, 300);
  } else {
    base = synthetic_clip(s.model_skeleton(), 300, s.fps(), canonical_pose(model_path));
  }
  const int input_style = s.neutral_style();
  const int content = std::max(0, s.find_content("walk"));
  StyleControl control;
  control.style_a = input_style == 0 ? 1 : 0;
  control.alpha = 1.0f;

  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  std::printf(
      "styleerd bench, %s\nCPU: %s, 1 thread\nmodel: %s\nclip: %s (%d joints), %d "
      "repeats\n\n",
      date, cpu_name().c_str(), model_path.c_str(),
      flags.clip_path.empty() ? "synthetic" : flags.clip_path.c_str(), base.num_joints(), repeats);

  // Online: one frame in, one out.
  if (Status st = s.prepare(base, input_style, content); !st) {
    std::fprintf(stderr, "styleerd bench: %s\n", st.error().c_str());
    return 1;
  }
  const int F = s.layout().frame_dim();
  const std::vector<float> frames(s.prepared_features().begin(), s.prepared_features().end());
  const int T = s.prepared_num_frames();
  std::vector<float> out(F);
  std::vector<float> online_out[2];
  std::printf("online, per frame (%d-frame stream):\n", T);
  std::vector<float> scratch(frames.size());
  // Microseconds per frame (wall, thread CPU) of the whole stream of `frames` labelled
  // `style`, through reset() and step() at `control`, into `keep`; the first run warms up.
  auto time_stream = [&](int style, const StyleControl& control,
                         std::vector<float>& keep) -> std::optional<std::pair<Stat, Stat>> {
    std::vector<double> per_frame_us, per_frame_cpu_us;
    for (int r = 0; r < repeats + 1; ++r) {
      if (Status st = s.reset(style, content); !st) return std::nullopt;
      const auto t0 = Clock::now();
      const double c0 = thread_cpu_seconds();
      for (int f = 0; f < T; ++f) {
        Status st = s.step(std::span(frames).subspan(static_cast<size_t>(f) * F, F), control,
                           std::span(keep).subspan(static_cast<size_t>(f) * F, F));
        if (!st) {
          std::fprintf(stderr, "styleerd bench: %s\n", st.error().c_str());
          return std::nullopt;
        }
      }
      if (r > 0) {
        per_frame_us.push_back(seconds_since(t0) * 1e6 / T);
        per_frame_cpu_us.push_back((thread_cpu_seconds() - c0) * 1e6 / T);
      }
    }
    return std::pair(stat_of(per_frame_us), stat_of(per_frame_cpu_us));
  };
  // All branches advancing (exact style switching), the active ones only, then all at alpha
  // 0.5, where the input residual (stylizer.h, fade by default) decodes the reconstruction too.
  const int backends = static_cast<int>(fast_flags.size());
  for (int config = 0; config < 3 * backends; ++config) {
    const bool fast = fast_flags[config % backends];
    const bool active_only = config / backends == 1;
    const bool half = config / backends == 2;
    if (!use_backend(fast)) return 1;
    s.set_options({.foot_lock = true, .online_active_branches_only = active_only});
    StyleControl at = control;
    if (half) at.alpha = 0.5f;
    std::vector<float>& keep = config < backends ? online_out[fast] : scratch;
    keep.assign(frames.size(), 0.0f);
    const std::optional<std::pair<Stat, Stat>> timed = time_stream(input_style, at, keep);
    if (!timed) return 1;
    const auto& [st, cpu] = *timed;
    const char* what = half          ? "all, alpha 0.5"
                       : active_only ? "active branches only"
                                     : "all branches";
    std::printf("  %-9s %-22s %9.1f us/frame [%.1f]   cpu %9.1f us/frame [%.1f]\n",
                backend_name(fast), what, st.median, st.min, cpu.median, cpu.min);
  }
  s.set_options({});
  if (fast_flags.size() == 2) {
    float max_diff = 0;
    for (int f = 0; f < T; ++f) {
      for (int k = 0; k < s.layout().contact_offset(); ++k) {
        const size_t i = static_cast<size_t>(f) * F + k;
        max_diff = std::max(max_diff, std::abs(online_out[0][i] - online_out[1][i]));
      }
    }
    std::printf("  largest |fast - LibTorch| over the stream's frame vectors: %.2e\n", max_diff);
  }
  std::printf("\n");

  std::printf("whole clip, ms (prepare + stylize = total):\n");
  for (const bool fast : fast_flags) {
    if (!use_backend(fast)) return 1;
    for (int n : {60, 90, 120, 300}) {
      const Clip clip = tiled(base, n);
      std::vector<double> prep, styl, total, cpu;
      for (int r = 0; r < repeats; ++r) {
        const double c0 = thread_cpu_seconds();
        const auto t0 = Clock::now();
        if (Status st = s.prepare(clip, input_style, content); !st) return 1;
        const double p = seconds_since(t0);
        const auto t1 = Clock::now();
        Result<Clip> res = s.stylize(control);
        if (!res) return 1;
        const double q = seconds_since(t1);
        prep.push_back(p * 1e3);
        styl.push_back(q * 1e3);
        total.push_back((p + q) * 1e3);
        cpu.push_back((thread_cpu_seconds() - c0) * 1e3);
      }
      const Stat a = stat_of(prep), b = stat_of(styl), c = stat_of(total), d = stat_of(cpu);
      std::printf("  %-9s %3d frames: %7.2f + %7.2f = %7.2f [%.2f]   cpu %7.2f [%.2f]\n",
                  backend_name(fast), n, a.median, b.median, c.median, c.min, d.median, d.min);
    }
  }

  std::printf("\nslider change on the cached 300-frame clip, ms:\n");
  for (const bool fast : fast_flags) {
    if (!use_backend(fast)) return 1;
    if (Status st = s.prepare(base, input_style, content); !st) return 1;
    std::vector<float> buffer(static_cast<size_t>(s.prepared_num_frames()) * F);
    std::vector<double> network, full, network_cpu, full_cpu;
    for (int r = 0; r < repeats; ++r) {
      // a new slider value each time
      const StyleCurve curve = StyleCurve::constant({control.style_a, 0.5f + 0.05f * r, -1, 0.0f});
      auto t0 = Clock::now();
      double c0 = thread_cpu_seconds();
      if (Status st = s.stylize_features(curve, buffer); !st) return 1;
      network.push_back(seconds_since(t0) * 1e3);
      network_cpu.push_back((thread_cpu_seconds() - c0) * 1e3);
      t0 = Clock::now();
      c0 = thread_cpu_seconds();
      Result<Clip> res = s.stylize(curve);
      if (!res) return 1;
      full.push_back(seconds_since(t0) * 1e3);
      full_cpu.push_back((thread_cpu_seconds() - c0) * 1e3);
    }
    const Stat a = stat_of(network), b = stat_of(full);
    const Stat ac = stat_of(network_cpu), bc = stat_of(full_cpu);
    const char* name = backend_name(fast);
    std::printf("  %-9s weighted sum + decoder: %6.2f [%.2f]   cpu %6.2f [%.2f]\n", name, a.median,
                a.min, ac.median, ac.min);
    std::printf(
        "  %-9s stylize() with clip rebuild, foot lock, retarget back: %6.2f [%.2f]   "
        "cpu %6.2f [%.2f]\n",
        name, b.median, b.min, bc.median, bc.min);
  }
  {
    // What `stylize` and the editor run on a slider change (StylizePipeline::run: the decode,
    // the pace, the foot lock on the input's skeleton, back at the input's rate). Fast path.
    if (!use_backend(true)) return 1;
    StylizePipeline pipeline(s);
    LabelRequest labels;
    labels.style = input_style;
    labels.content = content;
    if (Status st = pipeline.prepare(base, labels); !st) {
      std::fprintf(stderr, "styleerd bench: %s\n", st.error().c_str());
      return 1;
    }
    std::vector<double> wall, cpu;
    PipelineSettings settings;
    for (int r = 0; r < repeats; ++r) {
      settings.curve = StyleCurve::constant({control.style_a, 0.5f + 0.05f * r, -1, 0.0f});
      const auto t0 = Clock::now();
      const double c0 = thread_cpu_seconds();
      Result<Clip> res = pipeline.run(settings);
      if (!res) {
        std::fprintf(stderr, "styleerd bench: %s\n", res.error().c_str());
        return 1;
      }
      wall.push_back(seconds_since(t0) * 1e3);
      cpu.push_back((thread_cpu_seconds() - c0) * 1e3);
    }
    const Stat a = stat_of(wall), c = stat_of(cpu);
    std::printf(
        "  %-9s the editor's and stylize's run (pace, foot lock on the input's skeleton, "
        "its rate): %6.2f [%.2f]   cpu %6.2f [%.2f]\n",
        backend_name(true), a.median, a.min, c.median, c.min);
  }

  // Style to style (StylizeOptions::via_neutral): a styled input to another style goes through
  // the neutral style, two passes of the model. Fast path.
  const int num_styles = static_cast<int>(s.styles().size());
  int styled = -1, other = -1;
  for (int k = 0; k < num_styles; ++k) {
    if (k == input_style) continue;
    if (styled < 0) {
      styled = k;
    } else if (other < 0) {
      other = k;
    }
  }
  if (other >= 0) {
    if (!use_backend(true)) return 1;
    std::printf("\nstyle to style through neutral (%s input to %s, fast path):\n",
                s.styles()[styled].c_str(), s.styles()[other].c_str());
    const StyleControl to_other{other, 1.0f, -1, 0.0f};
    if (Status st = s.prepare(base, styled, content); !st) return 1;
    for (const bool active_only : {false, true}) {
      s.set_options({.foot_lock = true, .online_active_branches_only = active_only});
      const std::optional<std::pair<Stat, Stat>> timed = time_stream(styled, to_other, scratch);
      if (!timed) return 1;
      const auto& [st, cpu] = *timed;
      std::printf("  online, %-20s %9.1f us/frame [%.1f]   cpu %9.1f us/frame [%.1f]\n",
                  active_only ? "active branches only" : "all branches", st.median, st.min,
                  cpu.median, cpu.min);
    }
    s.set_options({});
    // On the cached 300-frame clip: a new alpha makes the first stage again (its decoder, the
    // second pass's encoder, neutral branch and the target's branch); a new style at the same
    // alpha runs that style's branch the first time and decodes the second pass.
    std::vector<float> buffer(static_cast<size_t>(s.prepared_num_frames()) * F);
    std::vector<double> new_alpha, new_style;
    for (int r = 0; r < repeats; ++r) {
      const float alpha = 0.5f + 0.05f * r;
      auto t0 = Clock::now();
      if (Status e = s.stylize_features(StyleCurve::constant({other, alpha, -1, 0.0f}), buffer); !e)
        return 1;
      new_alpha.push_back(seconds_since(t0) * 1e3);
      int third = -1;
      for (int k = 0; k < num_styles && third < 0; ++k) {
        if (k != input_style && k != styled && k != other) third = k;
      }
      if (third < 0) continue;
      t0 = Clock::now();
      if (Status e = s.stylize_features(StyleCurve::constant({third, alpha, -1, 0.0f}), buffer); !e)
        return 1;
      new_style.push_back(seconds_since(t0) * 1e3);
    }
    const Stat a = stat_of(new_alpha);
    std::printf("  slider change on the cached 300-frame clip, new alpha: %6.2f ms [%.2f]\n",
                a.median, a.min);
    if (!new_style.empty()) {
      const Stat b = stat_of(new_style);
      std::printf("  the same, new style at that alpha: %6.2f ms [%.2f]\n", b.median, b.min);
    }
  }

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("\npeak memory (max resident set): %.1f MiB\n", usage.ru_maxrss / 1024.0);
  return 0;
}

}  // namespace

CommandRun bench_command(CLI::App& app) {
  auto flags = std::make_shared<BenchFlags>();
  declare_flags(app, *flags);
  return [flags](const std::vector<std::string>&, const CliContext& context) {
    return run_bench(*flags, context);
  };
}

}  // namespace styleerd::cli
