# libFuzzer targets for every reader of untrusted text (issue 16), built with clang, ASan and
# UBSan in a folder of their own (scripts/fuzz does all of this):
#   cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build-fuzz
# The readers are compiled here from the same sources as styleerd_core, instrumented. So is
# tinygltf's implementation (tinygltf_impl.cpp), which the main build takes from Debian's
# shared library: the fuzzer then sees and checks its code too.
cmake_minimum_required(VERSION 3.25)
project(StyleERDFuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)

get_filename_component(ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
file(GLOB READER_SOURCES CONFIGURE_DEPENDS
  ${ROOT}/core/motion/*.cpp
  ${ROOT}/core/io/*.cpp
  ${ROOT}/core/io/gltf/*.cpp
  ${ROOT}/core/judge/*.cpp)
add_library(fuzz_readers STATIC
  ${READER_SOURCES}
  ${ROOT}/core/model/model_file.cpp
  ${ROOT}/core/model/model_weights.cpp
  ${ROOT}/core/model/features.cpp
  # The alpha-curve parser (StyleCurve, stylizer.h) and what stylizer.cpp needs to link.
  ${ROOT}/core/model/stylizer.cpp
  ${ROOT}/core/model/stylizer_model.cpp
  ${ROOT}/core/model/fast_generator.cpp
  ${ROOT}/core/model/clip_labels.cpp
  ${ROOT}/app/studio/script.cpp
  tinygltf_impl.cpp)
target_include_directories(fuzz_readers PUBLIC ${ROOT})
# No stb in tinygltf (tinygltf_impl.cpp); defined everywhere so that the TinyGLTF class's
# default members agree between the files that use it.
target_compile_definitions(fuzz_readers PUBLIC GLM_ENABLE_EXPERIMENTAL TINYGLTF_NO_STB_IMAGE
  TINYGLTF_NO_STB_IMAGE_WRITE)
target_link_libraries(fuzz_readers PUBLIC glm::glm nlohmann_json::nlohmann_json)
set(SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
target_compile_options(fuzz_readers PUBLIC ${SANITIZERS} -fsanitize=fuzzer-no-link
  -fno-omit-frame-pointer -g -O1 -Wall -Wextra)
target_link_options(fuzz_readers PUBLIC ${SANITIZERS})

foreach(target bvh gltf model_file joint_map script motion_judges alpha_curve)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE fuzz_readers)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
