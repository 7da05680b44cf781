# styleerd_pipeline: the one stylize pipeline of the CLI and the editor (labels, prepare,
# stylize, foot lock, rate, retarget back) and its label detector (the motion judges of
# core/judge), and batches of files (batch_plan: inputs and outputs; batch_runner: a thread pool).
# Runtime: no LibTorch, never core/train.
add_library(styleerd_pipeline STATIC
  label_detector.cpp stylize_pipeline.cpp batch_plan.cpp batch_runner.cpp mirror_take.cpp)
target_include_directories(styleerd_pipeline PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(styleerd_pipeline PUBLIC styleerd_model styleerd_judge Threads::Threads PRIVATE styleerd_warnings)
