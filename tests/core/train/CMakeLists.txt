# core_train_tests: the training work defines it here.
