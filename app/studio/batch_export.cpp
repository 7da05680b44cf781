#include "app/studio/batch_export.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "core/io/motion_file.h"
#include "core/pipeline/batch_runner.h"

namespace styleerd::studio {

namespace fs = std::filesystem;

namespace {

constexpr const char* kCancelled = "cancelled while it ran: not written";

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
  p.running = running_.load();
  p.cancelled = cancel_.load();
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
  cancel_ = false;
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
        messages_.push_back("Exported " + takes_[i].name + " -> " + items_[i].output);
      } else if (cancel_ && s.error() == kCancelled) {
        messages_.push_back("Export all: " + takes_[i].name + " " + kCancelled);
      } else {
        ++failed_;
        messages_.push_back("Export all: " + takes_[i].name + " failed: " + s.error());
      }
      ++done_;
    };
    run_batch(items_.size(), threads, make_work, done, &cancel_);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const size_t written = written_, failed = failed_;
    const std::string cancelled =
        cancel_
            ? ", cancelled: " + std::to_string(items_.size() - written - failed) + " not written"
            : "";
    char line[200];
    std::snprintf(line, sizeof line, "Export all: %zu written, %zu failed%s, %.1f s", written,
                  failed, cancelled.c_str(), seconds);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      messages_.push_back(line);
    }
    running_ = false;
  });
  return Status::Ok();
}

Status BatchExport::export_one(size_t index, StylizePipeline& pipeline) {
  const ExportTake& take = takes_[index];
  const JointMap* map = take.joint_map.model_to_source.empty() ? nullptr : &take.joint_map;
  if (Status s = pipeline.prepare(take.clip, take.labels, map); !s) return s;
  Result<Clip> out = pipeline.run(take.settings);
  pipeline.release();
  if (!out) return Error{out.error()};
  // Cancelled while this take ran: drop it rather than write a take the user stopped.
  if (cancel_) return Error{kCancelled};
  return write_motion(*out, items_[index].output);
}

}  // namespace styleerd::studio
