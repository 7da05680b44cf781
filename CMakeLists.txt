cmake_minimum_required(VERSION 3.25)
project(StyleERDStudio VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(STYLEERD_BUILD_STUDIO "Build the editor (needs GLFW, OpenGL, Dear ImGui)" ON)
option(STYLEERD_BUILD_TESTS "Build the tests" ON)
# ASan + UBSan for every target (scripts/test builds the torch-free tests so in build-asan/).
option(STYLEERD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(STYLEERD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only (system headers are included with -isystem).
add_library(styleerd_warnings INTERFACE)
target_compile_options(styleerd_warnings INTERFACE -Wall -Wextra)

find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(Torch REQUIRED)
find_package(Threads REQUIRED)

# Where the shared data lives by default (tests and the editor read it from here).
set(STYLEERD_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder beside the checkout")

add_subdirectory(core)
if(STYLEERD_BUILD_STUDIO)
  add_subdirectory(third_party)
  add_subdirectory(render)
endif()
add_subdirectory(app)

if(STYLEERD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
