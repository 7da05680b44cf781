target_sources(styleerd_core PRIVATE
  atomic_file.cpp
  motion_file.cpp
  bvh_reader.cpp
  bvh_writer.cpp
  euler_angles.cpp
  length_unit.cpp
  gltf_file.cpp  # GltfReader and GltfWriter: the one file that includes tinygltf
  keyframe_track.cpp
)
