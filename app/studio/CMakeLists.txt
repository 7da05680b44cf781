# styleerd-studio: the editor. styleerd_studio_core holds what needs neither a window nor GL
# (playback, alpha curve editing, demo walk, settings, scripts, labels, jobs, undo) so unit tests
# link it alone; the executable adds the Editor, the panels and main.cpp.
add_library(styleerd_studio_core STATIC
  playback.cpp
  alpha_curve.cpp
  demo_walk.cpp
  settings.cpp
  script.cpp
  character.cpp
  job_queue.cpp
  stylize_settings.cpp
  undo_history.cpp
  clip_bin.cpp
  batch_export.cpp
  joint_mapping.cpp
  teach_job.cpp
)
target_include_directories(styleerd_studio_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(styleerd_studio_core
  PUBLIC styleerd_model styleerd_pipeline Threads::Threads
  PRIVATE styleerd_warnings nlohmann_json::nlohmann_json)

add_executable(styleerd-studio
  main.cpp
  editor.cpp
  editor_stylize.cpp
  editor_render.cpp
  editor_script.cpp
  editor_undo.cpp
  editor_bin.cpp
  editor_mapping.cpp
  editor_teach.cpp
  panels/panels.cpp
  panels/menu_bar.cpp
  panels/keyboard_shortcuts.cpp
  panels/viewport_overlay.cpp
  panels/timeline_panel.cpp
  panels/style_panel.cpp
  panels/reference_panel.cpp
  panels/file_browser_panel.cpp
  panels/export_panel.cpp
  panels/messages_panel.cpp
  panels/clip_bin_panel.cpp
  panels/mapping_panel.cpp
  panels/teach_panel.cpp
)
target_link_libraries(styleerd-studio PRIVATE
  styleerd_studio_core styleerd_render imgui_backends styleerd_flags styleerd_warnings
  nlohmann_json::nlohmann_json)
# Only editor.cpp sees the checkout's path (ccache hits across checkouts for the rest).
set_source_files_properties(editor.cpp PROPERTIES
  COMPILE_DEFINITIONS STYLEERD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
