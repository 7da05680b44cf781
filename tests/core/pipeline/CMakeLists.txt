styleerd_add_test(core_pipeline_tests
  SOURCES
    batch_plan_tests.cpp
    batch_runner_tests.cpp
    label_detector_tests.cpp
    stylize_pipeline_tests.cpp
    mirror_take_tests.cpp
  LIBS styleerd_pipeline)
