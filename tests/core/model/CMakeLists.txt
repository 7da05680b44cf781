# core_model_tests: the model work defines it here.
