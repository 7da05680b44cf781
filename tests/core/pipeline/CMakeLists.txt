styleerd_add_test(core_pipeline_tests
  SOURCES
    stylize_pipeline_tests.cpp
  LIBS styleerd_pipeline)
