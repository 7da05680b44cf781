# styleerd_judge: the motion judges (hand-made motion features, logistic regression, calibration,
# out-of-distribution score), their file and their training; the runtime label detector reads
# them (core/pipeline/label_detector.h). Plain C++: it includes neither LibTorch nor core/train
# (issue 12, issue 14 item 2).
add_library(styleerd_judge STATIC
  logistic_regression.cpp
  motion_features.cpp
  motion_judges.cpp
  motion_judges_file.cpp
  perturbation.cpp
)
target_include_directories(styleerd_judge PUBLIC ${CMAKE_SOURCE_DIR})
# styleerd_model for core/model/features.h (extract_features, Normalizer): torch-free.
target_link_libraries(styleerd_judge PUBLIC styleerd_model PRIVATE styleerd_warnings)
