# app_cli_tests: tests that run the styleerd binary.

# app_studio_tests and the editor's GUI smoke test.
if(STYLEERD_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
