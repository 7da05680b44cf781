# styleerd_train is defined here once core/train has sources (see core/CMakeLists.txt).
