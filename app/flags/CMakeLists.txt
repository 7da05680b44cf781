# styleerd_flags: what the `styleerd` commands and the editor share on top of CLI11 (Debian's
# libcli11-dev, header-only): number checks, the help layout, parse errors as exit codes.
find_package(CLI11 CONFIG REQUIRED)
add_library(styleerd_flags STATIC flags.cpp)
target_include_directories(styleerd_flags PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(styleerd_flags PUBLIC CLI11::CLI11 PRIVATE styleerd_warnings)
