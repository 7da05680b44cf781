styleerd_add_test(core_motion_tests
  SOURCES
    motion/printable_text_tests.cpp
    motion/lower_case_tests.cpp
    motion/skeleton_tests.cpp
    motion/clip_tests.cpp
    motion/forward_kinematics_tests.cpp
    motion/resample_tests.cpp
    motion/joint_names_tests.cpp
    motion/humanoid_match_tests.cpp
    motion/retarget_tests.cpp
    motion/foot_lock_tests.cpp
    motion/stride_speed_tests.cpp
    motion/one_euro_tests.cpp
    motion/skinned_mesh_tests.cpp
    motion/job_progress_tests.cpp
    motion/mirror_tests.cpp
  LIBS styleerd_core)

add_subdirectory(io)
add_subdirectory(judge)
add_subdirectory(model)
add_subdirectory(pipeline)
add_subdirectory(train)
