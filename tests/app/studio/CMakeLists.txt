# app_studio_tests: the editor's logic without a window (playback, alpha keys, demo walk,
# settings, scripts, characters, jobs, undo history, the clip bin, Export all and the joint
# mapping, Teach new style).
styleerd_add_test(app_studio_tests
  SOURCES
    playback_tests.cpp
    alpha_curve_tests.cpp
    demo_walk_tests.cpp
    settings_tests.cpp
    script_tests.cpp
    character_tests.cpp
    job_queue_tests.cpp
    stylize_settings_tests.cpp
    undo_history_tests.cpp
    clip_bin_tests.cpp
    batch_export_tests.cpp
    joint_mapping_tests.cpp
    teach_job_tests.cpp
  LIBS styleerd_studio_core)
# The export-equality test runs the real `styleerd stylize` beside the editor's export path.
target_compile_definitions(app_studio_tests PRIVATE STYLEERD_CLI_PATH="$<TARGET_FILE:styleerd>")
add_dependencies(app_studio_tests styleerd styleerd-train)

# The GUI smoke test: the real editor under Xvfb runs a script (open, style, alpha, play,
# screenshot, export), then studio_smoke_check looks at the screenshot (a character in each
# of the three viewports, by pixel statistics) and loads the exported files again.
add_executable(studio_smoke_check studio_smoke_check.cpp)
target_link_libraries(studio_smoke_check PRIVATE styleerd_core stb nlohmann_json::nlohmann_json
  styleerd_warnings)
add_dependencies(studio_smoke_check styleerd-studio styleerd-train)
add_test(NAME app_studio_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/studio_smoke_test.sh
    $<TARGET_FILE:styleerd-studio> $<TARGET_FILE:studio_smoke_check>
    ${CMAKE_CURRENT_BINARY_DIR}/smoke)
set_tests_properties(app_studio_smoke PROPERTIES TIMEOUT 1500 SKIP_RETURN_CODE 77)
