styleerd_add_test(core_train_tests
  SOURCES
    content_classifier_tests.cpp
    dataset_tests.cpp
    discriminator_tests.cpp
    eval_data_tests.cpp
    eval_metrics_tests.cpp
    evaluation_tests.cpp
    judges_tests.cpp
    labels_tests.cpp
    losses_tests.cpp
    taught_eval_tests.cpp
    teacher_tests.cpp
    trainer_parts_tests.cpp
    trainer_tests.cpp
  LIBS styleerd_train)
target_precompile_headers(core_train_tests REUSE_FROM styleerd_model_torch)
