#include "core/model/torch_util.h"

#include <torch/torch.h>

namespace styleerd {

namespace {

// c10::Error messages carry a C++ backtrace after the first line; users need the first line.
std::string first_line(const std::string& text) {
  const size_t end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end);
}

}  // namespace

Status guard_torch(const std::string& context, const std::function<void()>& fn) {
  try {
    fn();
  } catch (const c10::Error& e) {
    return Error{context + ": " + first_line(e.what_without_backtrace())};
  } catch (const std::exception& e) {
    return Error{context + ": " + first_line(e.what())};
  }
  return Status::Ok();
}

void set_torch_threads(int num_threads) {
  if (num_threads > 0) torch::set_num_threads(num_threads);
}

}  // namespace styleerd
