#styleerd_pipeline : the one stylize pipeline of the CLI and the editor(labels, prepare,
#stylize, foot lock, rate, retarget back).Torch - free sources; never links core / train.
add_library(styleerd_pipeline STATIC stylize_pipeline.cpp)
    target_include_directories(styleerd_pipeline PUBLIC ${CMAKE_SOURCE_DIR})
        target_link_libraries(styleerd_pipeline PUBLIC styleerd_model PRIVATE styleerd_warnings)
