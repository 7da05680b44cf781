target_sources(styleerd_core PRIVATE
  atomic_file.cpp
  crc32.cpp
  input_limits.cpp
  motion_file.cpp
  bvh_reader.cpp
  bvh_writer.cpp
  euler_angles.cpp
  length_unit.cpp
  # glTF: core/io/gltf/ is the only folder that includes tinygltf
  gltf/gltf_document.cpp
  gltf/gltf_accessors.cpp
  gltf/gltf_reader.cpp
  gltf/gltf_mesh_reader.cpp
  gltf/gltf_writer.cpp
  gltf/gltf_serialize.cpp
  keyframe_track.cpp
  joint_map_file.cpp
)
