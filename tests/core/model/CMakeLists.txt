# core_model_tests: the runtime model, torch-free (features, model file, weights, stylizer).
styleerd_add_test(core_model_tests
  SOURCES
    clip_labels_tests.cpp
    features_tests.cpp
    model_file_tests.cpp
    model_weights_tests.cpp
    stylizer_tests.cpp
    stylizer_allocation_tests.cpp
  LIBS styleerd_model)

# core_model_torch_tests: the LibTorch networks and the oracle that checks the fast path.
styleerd_add_test(core_model_torch_tests
  SOURCES
    networks_tests.cpp
    stylizer_torch_tests.cpp
  LIBS styleerd_model_torch)
target_precompile_headers(core_model_torch_tests REUSE_FROM styleerd_model_torch)
