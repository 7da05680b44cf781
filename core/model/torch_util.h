// Small helpers at the LibTorch boundary, for .cpp files in core/model and core/train only.
// This header itself includes no torch header; torch_util_impl.h (below) does.
#pragma once

#include "core/model/offline_only.h"

#include <functional>
#include <string>

#include "core/motion/result.h"

namespace styleerd {

// Runs fn and turns a c10::Error or std::exception thrown inside into an Error whose message
// starts with `context` ("model.pt: ..."), so callers outside core/model never see a throw.
Status guard_torch(const std::string& context, const std::function<void()>& fn);

// Sets LibTorch's intra-op thread count (1 for online inference; the core count for
// training). 0 leaves LibTorch's default.
void set_torch_threads(int num_threads);

}  // namespace styleerd
