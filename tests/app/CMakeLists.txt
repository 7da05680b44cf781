# app_cli_tests: tests that run the real styleerd binary, whose path they get at build time.
styleerd_add_test(app_cli_tests
  SOURCES
    cli/main_tests.cpp
    cli/cmd_info_tests.cpp
    cli/cmd_convert_tests.cpp
    cli/cmd_stylize_tests.cpp
    cli/cmd_map_tests.cpp
    cli/cmd_train_tests.cpp
  LIBS styleerd_core)
target_compile_definitions(app_cli_tests PRIVATE STYLEERD_CLI_PATH="$<TARGET_FILE:styleerd>")
add_dependencies(app_cli_tests styleerd)

# app_studio_tests and the editor's GUI smoke test.
if(STYLEERD_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
