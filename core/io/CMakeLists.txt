target_sources(styleerd_core PRIVATE
  atomic_file.cpp
  motion_file.cpp
  bvh_reader.cpp
  bvh_writer.cpp
  euler_angles.cpp
  length_unit.cpp
  # gltf_reader.cpp gltf_writer.cpp: the glTF work adds them here.
)
