# styleerd_train: offline tooling (datasets, discriminator, classifiers, losses, trainer,
# evaluation, judges), on LibTorch. Offline: the runtime and the editor never link it.
add_library(styleerd_train STATIC
  content_classifier.cpp
  dataset.cpp
  discriminator.cpp
  eval_data.cpp
  eval_metrics.cpp
  evaluation.cpp
  judges.cpp
  taught_eval.cpp
  labels.cpp
  losses.cpp
  trainer.cpp
  teacher.cpp
  trainer_checkpoint.cpp
  trainer_parts.cpp
)
target_include_directories(styleerd_train PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(styleerd_train PUBLIC styleerd_model_torch styleerd_judge PRIVATE styleerd_warnings)
target_precompile_headers(styleerd_train REUSE_FROM styleerd_model_torch)
