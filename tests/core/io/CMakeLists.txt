# core_io_tests: the BVH and glTF work define it here.
