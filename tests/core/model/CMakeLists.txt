styleerd_add_test(core_model_tests
  SOURCES
    clip_labels_tests.cpp
    features_tests.cpp
    model_file_tests.cpp
    networks_tests.cpp
    stylizer_tests.cpp
  LIBS styleerd_model)
target_include_directories(core_model_tests SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_precompile_headers(core_model_tests REUSE_FROM styleerd_model)
