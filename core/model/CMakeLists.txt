# styleerd_model: the runtime model (features, model file, weights, the fast generator, the
# stylizer). No LibTorch: its include path and libraries are not visible here, so a runtime
# file that includes <torch/torch.h> does not compile (docs/ARCHITECTURE.md).
add_library(styleerd_model STATIC
  clip_labels.cpp
  default_model_path.cpp
  fast_generator.cpp
  features.cpp
  model_file.cpp
  model_weights.cpp
  stylizer.cpp
  stylizer_model.cpp
)
target_include_directories(styleerd_model PUBLIC ${CMAKE_SOURCE_DIR})
# The model the CLI and the editor load when given none (stylizer.h default_model_path). Only
# this file sees the checkout's path (ccache hits across checkouts for the rest).
set_source_files_properties(default_model_path.cpp PROPERTIES
  COMPILE_DEFINITIONS STYLEERD_DEFAULT_MODEL_PATH="${CMAKE_SOURCE_DIR}/assets/models/styleerd_default.model")
target_link_libraries(styleerd_model PUBLIC styleerd_core PRIVATE styleerd_warnings
  nlohmann_json::nlohmann_json)

# styleerd_model_torch: the Style-ERD generator in LibTorch (networks.h: the training graph),
# the LibTorch GeneratorBackend (torch_generator.h: the fast path's oracle and --torch) and
# the torch helpers. Offline: linked by core/train, styleerd-train and the LibTorch tests.
# STYLEERD_OFFLINE_TOOLS marks every target that may include offline headers; those headers
# refuse to compile without it.
add_library(styleerd_model_torch STATIC
  networks.cpp
  torch_generator.cpp
  torch_util.cpp
)
target_include_directories(styleerd_model_torch SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(styleerd_model_torch PUBLIC styleerd_model ${TORCH_LIBRARIES}
  PRIVATE styleerd_warnings)
target_compile_definitions(styleerd_model_torch PUBLIC STYLEERD_OFFLINE_TOOLS)
# <torch/torch.h> costs ~20 s per file; compile it once.
target_precompile_headers(styleerd_model_torch PRIVATE <torch/torch.h>)
