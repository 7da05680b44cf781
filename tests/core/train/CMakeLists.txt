styleerd_add_test(core_train_tests
  SOURCES
    labels_tests.cpp
  LIBS styleerd_train)
