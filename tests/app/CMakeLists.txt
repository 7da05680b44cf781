# app_cli_tests: tests that run the real styleerd binary, whose path they get at build time.
styleerd_add_test(app_cli_tests
  SOURCES
    cli/main_tests.cpp
    cli/cmd_info_tests.cpp
    cli/cmd_convert_tests.cpp
    cli/cmd_stylize_tests.cpp
    cli/cmd_stylize_batch_tests.cpp
    cli/cmd_map_tests.cpp
    cli/cmd_train_tests.cpp
    cli/cmd_teach_tests.cpp
    cli/cmd_eval_tests.cpp
  LIBS styleerd_core styleerd_model)
target_compile_definitions(app_cli_tests PRIVATE STYLEERD_CLI_PATH="$<TARGET_FILE:styleerd>")
add_dependencies(app_cli_tests styleerd styleerd-train)

# The runtime binaries hold no LibTorch (docs/ARCHITECTURE.md): ldd and nm on each.
if(STYLEERD_BUILD_STUDIO)
  set(runtime_binaries $<TARGET_FILE:styleerd> $<TARGET_FILE:styleerd-studio>)
else()
  set(runtime_binaries $<TARGET_FILE:styleerd>)
endif()
add_test(NAME runtime_binaries_have_no_libtorch
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_no_libtorch ${runtime_binaries})

# app_studio_tests and the editor's GUI smoke test.
if(STYLEERD_BUILD_STUDIO)
  add_subdirectory(studio)
endif()

# app_flags_tests: the CLI11 checks and help layout shared by the CLI and the editor.
styleerd_add_test(app_flags_tests SOURCES flags/flags_tests.cpp LIBS styleerd_flags)
