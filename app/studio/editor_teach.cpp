// The Editor's Style > Teach new style (issue 17 item 4): the dialog's clips from the clip bin,
// the checks before anything runs, `styleerd-train teach` as a child process (TeachJob), and at
// the end the taught model loaded in place of the old one (remembered in the settings, with the
// teaching clips as the new style's references). A cancelled or failed run leaves every model
// file and the loaded model as they were.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/studio/editor.h"

namespace styleerd::studio {

namespace fs = std::filesystem;

std::string Editor::teach_output_path() const {
  const TeachDialog& t = state_.teach;
  if (t.out_path[0] != '\0') return t.out_path;
  return state_.model.path.empty() ? "" : taught_model_path(state_.model.path, t.name);
}

void Editor::open_teach_dialog() {
  TeachDialog& t = state_.teach;
  t.show = true;
  if (t.running) return;
  // The bin's takes that come from files (the demo walk has none), all ticked; a clip already
  // listed keeps its tick.
  std::vector<std::string> clips;
  std::vector<char> use;
  for (const Take& take : state_.bin.takes()) {
    if (take.path.empty()) continue;
    const auto it = std::find(t.clips.begin(), t.clips.end(), take.path);
    clips.push_back(take.path);
    use.push_back(it == t.clips.end() ? 1 : t.use[static_cast<size_t>(it - t.clips.begin())]);
  }
  t.clips = std::move(clips);
  t.use = std::move(use);
  t.problem.clear();
}

bool Editor::refuse_teach(const std::string& message) {
  state_.teach.problem = message;
  state_.warn("Teach new style: " + message);
  ++script_failures_;  // counts only when a script runs
  return false;
}

bool Editor::start_teach() {
  TeachDialog& t = state_.teach;
  if (t.running) return refuse_teach("a style is being taught already");
  if (!state_.model.loaded) {
    return refuse_teach("teaching starts from a model, and none is loaded");
  }
  if (std::string problem = style_name_problem(t.name, state_.style.styles); !problem.empty())
    return refuse_teach(problem);
  TeachRequest r;
  for (size_t i = 0; i < t.clips.size(); ++i)
    if (t.use[i]) r.clips.push_back(t.clips[i]);
  if (r.clips.empty()) {
    return refuse_teach(
        "tick 1 to 20 clips of the new style (open them into the clip bin with File > Open)");
  }
  r.tools = find_offline_tools(options_.executable_path);
  r.name = t.name;
  r.model_path = state_.model.path;
  r.out_path = teach_output_path();
  r.neutral_dir = t.neutral_dir;
  r.steps = t.steps;
  r.neutral_takes = t.neutral_takes;
  if (Status s = teach_job_.start(r); !s) return refuse_teach(s.error());
  t.problem.clear();
  t.result.clear();
  t.running = true;
  t.stopping = false;
  t.step = 0;
  t.steps_total = r.steps;
  t.status = "Starting styleerd-train";
  t.out_running = r.out_path;
  std::string command;
  for (const std::string& a : teach_command(r)) command += (command.empty() ? "" : " ") + a;
  state_.info("Teaching style '" + r.name + "' from " + std::to_string(r.clips.size()) +
              " clips: " + command);
  return true;
}

void Editor::poll_teach() {
  TeachDialog& t = state_.teach;
  if (!t.running) return;
  for (const std::string& line : teach_job_.messages()) state_.info(line);
  const TeachJob::Progress p = teach_job_.progress();
  t.step = p.step;
  t.steps_total = p.steps;
  t.seconds = p.seconds;
  t.seconds_left = p.seconds_left();
  t.status = p.status;
  if (p.running) return;
  teach_job_.join();
  t.running = t.stopping = false;
  const TeachRequest& r = teach_job_.request();
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.0f s", p.seconds);
  t.result_error = false;
  if (p.ok) {
    t.result_ok = true;
    t.result = "Taught '" + r.name + "' from " + std::to_string(r.clips.size()) + " clips in " +
               seconds + (p.stopped ? " (stopped early: the best state so far)" : "") + "; saved " +
               r.out_path;
    state_.info(t.result);
    // The new model knows every old style too: it replaces the old one, and is the model the
    // next start opens. Its styles' teaching clips: the old model's taught styles and this one.
    std::map<std::string, std::vector<std::string>> clips;
    if (auto it = state_.settings.taught_clips.find(r.model_path);
        it != state_.settings.taught_clips.end())
      clips = it->second;
    clips[r.name] = r.clips;
    state_.settings.taught_clips[r.out_path] = clips;
    t.name[0] = '\0';
    t.out_path[0] = '\0';
    model_after_load_.remember = true;
    model_after_load_.select_style = r.name;
    model_after_load_.fallback = r.model_path;
    load_model(r.out_path);
  } else if (p.cancelled) {
    t.result_ok = false;
    t.result = "Cancelled after " + std::string(seconds) + ": nothing was written, " +
               fs::path(r.model_path).filename().string() + " stays the model";
    state_.info("Teach new style: " + t.result);
  } else {
    t.result_ok = false;
    t.result_error = true;
    t.result = "Teaching '" + r.name + "' failed: " + p.error;
    state_.error(t.result);
    ++script_failures_;
  }
}

}  // namespace styleerd::studio
