# core_io_tests: readers and writers.
styleerd_add_test(core_io_tests
  SOURCES
    atomic_file_tests.cpp
    bvh_reader_tests.cpp
    bvh_writer_tests.cpp
    euler_angles_tests.cpp
    length_unit_tests.cpp
    gltf/gltf_reader_tests.cpp
    gltf/gltf_writer_tests.cpp
    gltf/gltf_serialize_tests.cpp
    gltf/gltf_mesh_reader_tests.cpp
    keyframe_track_tests.cpp
    joint_map_file_tests.cpp
    motion_file_tests.cpp
    round_trip_tests.cpp
  LIBS styleerd_core)
