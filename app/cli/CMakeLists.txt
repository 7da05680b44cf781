# The `styleerd` command. Each subcommand lives in its own cmd_<name>.cpp, declares its flags
# with CLI11 (app/flags) and is listed once in main.cpp's kCommands. Two binaries (commands.h, docs/ARCHITECTURE.md):
# - styleerd: the runtime commands, no LibTorch;
# - styleerd-train: every command plus train, teach, eval and --torch, with LibTorch; `styleerd`
#   runs it (from its own folder) for those.
add_library(styleerd_cli STATIC
  cmd_info.cpp
  cmd_convert.cpp
  cmd_stylize.cpp
  cmd_stylize_batch.cpp
  cmd_map.cpp
  cmd_bench.cpp
)
target_include_directories(styleerd_cli PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(styleerd_cli PUBLIC styleerd_core styleerd_model styleerd_pipeline
  styleerd_flags PRIVATE styleerd_warnings)

add_executable(styleerd main.cpp)
target_link_libraries(styleerd PRIVATE styleerd_cli styleerd_warnings)

add_executable(styleerd-train main.cpp cmd_eval.cpp cmd_teach.cpp cmd_train.cpp
  train_config.cpp)
target_link_libraries(styleerd-train PRIVATE styleerd_cli styleerd_train styleerd_warnings)
target_compile_definitions(styleerd-train PRIVATE STYLEERD_TRAIN_BINARY)
