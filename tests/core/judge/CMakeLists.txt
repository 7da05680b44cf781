styleerd_add_test(core_judge_tests
  SOURCES
    logistic_regression_tests.cpp
    motion_features_tests.cpp
    motion_judges_tests.cpp
    perturbation_tests.cpp
  LIBS styleerd_judge)
