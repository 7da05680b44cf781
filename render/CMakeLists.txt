# styleerd_render: OpenGL 3.3 draws of core data (characters as capsules or skinned meshes,
# ground, offscreen targets) and
# image writers (PNG, OpenEXR). Never calls ImGui. Shaders are read at run time from shaders/.
find_package(OpenGL REQUIRED)
add_library(styleerd_render STATIC
  shader_program.cpp
  orbit_camera.cpp
  scene_renderer.cpp
  skinned_mesh_renderer.cpp
  contact_shadows.cpp
  offscreen_target.cpp
  png_writer.cpp
  exr_writer.cpp
)
target_include_directories(styleerd_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(styleerd_render
  PUBLIC styleerd_core OpenGL::GL
  PRIVATE styleerd_warnings OpenEXR::OpenEXR stb)
# Only the file that uses it sees the checkout's path, so the other files' ccache entries are
# shared between checkouts (a clean CI clone, other worktrees).
set_source_files_properties(shader_program.cpp PROPERTIES
  COMPILE_DEFINITIONS STYLEERD_SOURCE_SHADER_DIR="${CMAKE_SOURCE_DIR}/shaders")
