// The Style-ERD generator on LibTorch behind the stylizer's GeneratorBackend interface: the
// oracle the tests compare the fast path with, and the `--torch` backend of the LibTorch
// tools (styleerd-train). Offline library (styleerd_model_torch); the header is torch-free.
#pragma once

#include "core/model/offline_only.h"

#include <memory>

#include "core/model/generator_backend.h"
#include "core/model/stylizer_model.h"
#include "core/motion/result.h"

namespace styleerd {

// Builds the torch generator of `model`'s file (networks.h) and loads its weights.
Result<std::unique_ptr<GeneratorBackend>> make_torch_generator(const StylizerModel& model);

}  // namespace styleerd
