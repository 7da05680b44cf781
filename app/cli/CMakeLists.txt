# The `styleerd` command. Each subcommand lives in its own cmd_<name>.cpp and is listed once
# in commands.h / main.cpp.
add_executable(styleerd
  main.cpp
  cli_args.cpp
  cmd_info.cpp
  cmd_convert.cpp
  cmd_stylize.cpp
  cmd_map.cpp
  cmd_bench.cpp
  cmd_eval.cpp
  cmd_train.cpp
)
target_link_libraries(styleerd PRIVATE styleerd_core styleerd_model styleerd_pipeline styleerd_warnings)
if(TARGET styleerd_train)
  target_link_libraries(styleerd PRIVATE styleerd_train)
endif()
