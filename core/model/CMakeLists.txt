# styleerd_model: what the editor and the CLI run (features, networks, model file, stylizer).
# LibTorch is included only by .cpp files here and in core/train; headers stay torch-free.
add_library(styleerd_model STATIC
  clip_labels.cpp
  default_model_path.cpp
  fast_generator.cpp
  features.cpp
  model_file.cpp
  networks.cpp
  stylizer.cpp
  torch_util.cpp
)
target_include_directories(styleerd_model PUBLIC ${CMAKE_SOURCE_DIR})
# The model the CLI and the editor load when given none (stylizer.h default_model_path). Only
# this torch-free file sees the definition, so the shared precompiled header stays valid.
set_source_files_properties(default_model_path.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
  COMPILE_DEFINITIONS STYLEERD_DEFAULT_MODEL_PATH="${CMAKE_SOURCE_DIR}/assets/models/styleerd_default.model")
target_include_directories(styleerd_model SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_link_libraries(styleerd_model PUBLIC styleerd_core ${TORCH_LIBRARIES} PRIVATE styleerd_warnings
  nlohmann_json::nlohmann_json)
# <torch/torch.h> costs ~20 s per file; compile it once.
target_precompile_headers(styleerd_model PRIVATE <torch/torch.h>)
