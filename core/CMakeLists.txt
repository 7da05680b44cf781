# core/motion + core/io: skeletons, clips, readers and writers. No GL, GLFW, ImGui or LibTorch.
add_library(styleerd_core STATIC)
target_include_directories(styleerd_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(styleerd_core
  PUBLIC glm::glm
  PRIVATE styleerd_warnings TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json OpenEXR::OpenEXR stb)
target_compile_definitions(styleerd_core PUBLIC GLM_ENABLE_EXPERIMENTAL)
add_subdirectory(motion)
add_subdirectory(io)

# core/model (styleerd_model: what the editor runs, LibTorch inside), core/judge
# (styleerd_judge: the motion judges and label detector, plain C++) and core/train
# (styleerd_train: offline tooling) define their own libraries.
add_subdirectory(model)
add_subdirectory(judge)
add_subdirectory(pipeline)
add_subdirectory(train)
