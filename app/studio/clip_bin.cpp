#include "app/studio/clip_bin.h"

#include <algorithm>

#include "core/io/motion_file.h"

namespace styleerd::studio {

int ClipBin::find(const std::string& path, const std::string& name) const {
  for (size_t i = 0; i < takes_.size(); ++i) {
    if (takes_[i].path == path && takes_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int ClipBin::add(Take take) {
  takes_.push_back(std::move(take));
  current_ = static_cast<int>(takes_.size()) - 1;
  return current_;
}

void ClipBin::select(int index) {
  if (index >= 0 && index < static_cast<int>(takes_.size())) current_ = index;
}

int ClipBin::remove(int index) {
  if (index < 0 || index >= static_cast<int>(takes_.size())) return current_;
  takes_.erase(takes_.begin() + index);
  if (takes_.empty()) {
    current_ = -1;
  } else if (index < current_) {
    --current_;
  } else if (index == current_) {
    current_ = std::min(index, static_cast<int>(takes_.size()) - 1);
  }
  return current_;
}

std::vector<BatchSource> ClipBin::batch_sources() const {
  std::vector<BatchSource> sources;
  for (const Take& t : takes_) {
    const std::string ext = t.path.empty() ? ".bvh" : file_extension(t.path);
    sources.push_back({t.path, t.name, ext});
  }
  return sources;
}

}  // namespace styleerd::studio
