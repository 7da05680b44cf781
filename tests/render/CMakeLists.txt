# render_tests: the parts of render/ that need no GL context (cameras, image writers, floor
# sizing). Drawing
# itself is covered by the editor's smoke test under Xvfb (tests/app/studio).
styleerd_add_test(render_tests
  SOURCES
    orbit_camera_tests.cpp
    contact_shadows_tests.cpp
    scene_renderer_tests.cpp
    png_writer_tests.cpp
    exr_writer_tests.cpp
  LIBS styleerd_render stb)
