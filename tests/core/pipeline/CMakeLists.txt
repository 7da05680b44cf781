styleerd_add_test(core_pipeline_tests
  SOURCES
    label_detector_tests.cpp
    stylize_pipeline_tests.cpp
  LIBS styleerd_pipeline)
