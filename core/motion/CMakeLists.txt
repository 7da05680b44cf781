target_sources(styleerd_core PRIVATE
  skeleton.cpp
  printable_text.cpp
  lower_case.cpp
  clip.cpp
  forward_kinematics.cpp
  resample.cpp
  joint_names.cpp
  humanoid_match.cpp
  retarget.cpp
  foot_lock.cpp
  stride_speed.cpp
  one_euro.cpp
  skinned_mesh.cpp
  mirror.cpp
)
