# styleerd_model is defined here once core/model has sources (see core/CMakeLists.txt).
