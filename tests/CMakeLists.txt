find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 main for every test program, compiled once, and the one file that knows the
# checkout's paths (test_paths.cpp): no other test file has a path in its compile line, so
# ccache entries are shared between checkouts (a clean CI clone, other worktrees).
add_library(styleerd_catch_main OBJECT catch_main.cpp test_paths.cpp)
target_link_libraries(styleerd_catch_main PUBLIC Catch2::Catch2)
target_include_directories(styleerd_catch_main PRIVATE ${CMAKE_SOURCE_DIR})
set_source_files_properties(test_paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "STYLEERD_TEST_DATA_DIR=\"${CMAKE_SOURCE_DIR}/tests/data\";STYLEERD_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\";STYLEERD_DEFAULT_SHARED_DIR=\"${STYLEERD_SHARED_DIR}\"")

# styleerd_add_test(NAME SOURCES a.cpp b.cpp LIBS lib...)
# One test program per area (tests/core/io -> core_io_tests); each TEST_CASE becomes a CTest
# test. Tests find fixtures, shared data and the checkout through tests/test_paths.h.
function(styleerd_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:styleerd_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 styleerd_warnings ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  # A test spec that matches no case makes Catch print "No tests ran" and exit 0: a failure
  # here, and scripts/check_test_list checks that each case has exactly one entry.
  catch_discover_tests(${name} TEST_PREFIX "${name}:" DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT 900 FAIL_REGULAR_EXPRESSION "No tests ran")
endfunction()

add_subdirectory(core)
if(STYLEERD_BUILD_STUDIO)
  add_subdirectory(render)
endif()
add_subdirectory(app)

# Measuring tools for docs/RESULTS.md (not tests; they read files from the shared data):
# rig_walks, a real walk on every rig convention of the test fixtures; feature_distance, how far
# a clip as the model sees it is from the training data; motion_read, the motion judges'
# reading of motion files; bone_twist, how far a stylized file's bones turned about themselves;
# conv_read (below), the other judge family's reading.
foreach(tool rig_walks feature_distance motion_read bone_twist)
  add_executable(${tool} tools/${tool}.cpp)
  target_include_directories(${tool} PRIVATE ${CMAKE_SOURCE_DIR})
endforeach()
target_link_libraries(rig_walks PRIVATE styleerd_warnings styleerd_pipeline styleerd_model)
target_link_libraries(feature_distance PRIVATE styleerd_warnings styleerd_pipeline styleerd_model)
target_link_libraries(motion_read PRIVATE styleerd_warnings styleerd_judge styleerd_pipeline
                      styleerd_model)
target_link_libraries(bone_twist PRIVATE styleerd_warnings styleerd_core)
# conv_read, the conv judges' reading of motion files: an offline tool (LibTorch).
add_executable(conv_read tools/conv_read.cpp)
target_include_directories(conv_read PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(conv_read PRIVATE styleerd_warnings styleerd_train styleerd_pipeline)
