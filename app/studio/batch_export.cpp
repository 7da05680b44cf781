#include "app/studio/batch_export.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "core/io/motion_file.h"
#include "core/pipeline/batch_runner.h"

namespace styleerd::studio {

namespace fs = std::filesystem;

namespace {

// "a, b and c" (at most `most` names, then "and N more").
std::string name_list(const std::vector<std::string>& names, size_t most = 6) {
  std::string text;
  const size_t shown = std::min(names.size(), most);
  for (size_t i = 0; i < shown; ++i) {
    if (i > 0) text += i + 1 == shown && shown == names.size() ? " and " : ", ";
    text += names[i];
  }
  if (shown < names.size()) text += " and " + std::to_string(names.size() - shown) + " more";
  return text;
}

}  // namespace

BatchExport::~BatchExport() {
  cancel();
  join();
}

void BatchExport::join() {
  if (thread_.joinable()) thread_.join();
}

BatchExport::Progress BatchExport::progress() const {
  Progress p;
  p.total = items_.size();
  p.done = done_.load();
  p.written = written_.load();
  p.failed = failed_.load();
  p.fraction = job_->fraction();
  p.running = running_.load();
  p.cancelled = job_->cancelled();
  return p;
}

std::vector<std::string> BatchExport::messages() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(messages_, {});
}

Status BatchExport::start(std::shared_ptr<const StylizerModel> model, LabelDetector detector,
                          std::vector<ExportTake> takes, const std::string& folder,
                          const std::string& extension, int threads) {
  if (running_) return Error{"an export is already running"};
  if (!model) return Error{"no model is loaded"};
  if (takes.empty()) return Error{"no take to export"};
  join();
  std::vector<BatchSource> sources;
  for (const ExportTake& t : takes) sources.push_back({t.path, t.name, t.extension});
  Result<std::vector<BatchItem>> items = plan_batch_outputs(sources, folder, extension);
  if (!items) return Error{items.error()};
  std::error_code ec;
  if (!fs::is_directory(folder, ec) && !fs::create_directories(folder, ec)) {
    return Error{folder + ": cannot create the folder: " + ec.message()};
  }
  model_ = std::move(model);
  detector_ = std::move(detector);
  takes_ = std::move(takes);
  items_ = std::move(items).value();
  job_ = std::make_unique<JobProgress>();
  for (const ExportTake& t : takes_)
    job_->add_total(StylizePipeline::export_units(t.clip.num_frames()));
  outcomes_.assign(takes_.size(), Outcome::kNotStarted);
  done_ = 0;
  written_ = 0;
  failed_ = 0;
  messages_.clear();
  running_ = true;
  thread_ = std::thread([this, threads] {
    const auto t0 = std::chrono::steady_clock::now();
    auto make_work = [this]() -> BatchWork {
      auto stylizer = std::make_shared<Stylizer>(model_);
      auto pipeline = std::make_shared<StylizePipeline>(*stylizer, detector_);
      return [this, stylizer, pipeline](size_t i) { return export_one(i, *pipeline); };
    };
    auto done = [this](size_t i, const Status& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (s) {
        ++written_;
        outcomes_[i] = Outcome::kWritten;
        messages_.push_back("Exported " + takes_[i].name + " -> " + items_[i].output);
      } else if (is_cancelled(s)) {
        outcomes_[i] = Outcome::kCancelled;
        messages_.push_back("Export all: " + takes_[i].name + " cancelled: " + items_[i].output +
                            " not written");
      } else {
        ++failed_;
        outcomes_[i] = Outcome::kFailed;
        messages_.push_back("Export all: " + takes_[i].name + " failed: " + s.error());
      }
      ++done_;
    };
    run_batch(items_.size(), threads, make_work, done, job_->cancel_flag());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      messages_.push_back(summary(seconds));
    }
    running_ = false;
  });
  return Status::Ok();
}

std::string BatchExport::summary(double seconds) const {
  std::vector<std::string> written, stopped, not_started;
  for (size_t i = 0; i < outcomes_.size(); ++i) {
    if (outcomes_[i] == Outcome::kWritten) written.push_back(takes_[i].name);
    if (outcomes_[i] == Outcome::kCancelled) stopped.push_back(takes_[i].name);
    if (outcomes_[i] == Outcome::kNotStarted) not_started.push_back(takes_[i].name);
  }
  char line[120];
  std::snprintf(line, sizeof line, "%zu written, %zu failed", written.size(),
                static_cast<size_t>(failed_.load()));
  std::string text = "Export all: " + std::string(line);
  if (job_->cancelled()) {
    text = "Export all cancelled: " + std::string(line);
    if (!written.empty()) text += "; written: " + name_list(written);
    if (!stopped.empty()) text += "; stopped mid-take, not written: " + name_list(stopped);
    if (!not_started.empty()) text += "; not started: " + name_list(not_started);
    text += "; no file left half written";
  }
  std::snprintf(line, sizeof line, ", %.1f s", seconds);
  return text + line;
}

Status BatchExport::export_one(size_t index, StylizePipeline& pipeline) {
  const ExportTake& take = takes_[index];
  const JointMap* map = take.joint_map.model_to_source.empty() ? nullptr : &take.joint_map;
  // This take's frames, counted in the whole export's; a take that fails reports the rest of
  // its share at once, so the bar still reaches its end.
  JobProgress job(job_.get());
  const int64_t share = StylizePipeline::export_units(take.clip.num_frames());
  auto finish = [&](Status s) {
    if (!s && !is_cancelled(s)) job.report(share - job.done());
    return s;
  };
  if (Status s = pipeline.prepare(take.clip, take.labels, map, &job); !s) return finish(s);
  Result<Clip> out = pipeline.run(take.settings, &job);
  pipeline.release();
  if (!out) return finish(Error{out.error()});
  // Written atomically: a cancel during the write leaves no file and an existing one as it was.
  return finish(write_motion(*out, items_[index].output, &job));
}

}  // namespace styleerd::studio
