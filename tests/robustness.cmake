# Robustness (docs/robustness.md).
# Inputs that once crashed a loader (tests/fuzz/regressions/) now fail with
# a clean InputError.
hairvk_add_gtest(test_loader_regressions fuzz/test_loader_regressions.cpp)
target_compile_definitions(test_loader_regressions PRIVATE
  HAIRVK_FUZZ_REGRESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/regressions")

# Bad input to `hairvk render`, one test per row of docs/robustness.md's
# table: exit 2, a message naming the file and field, no output written.
hairvk_add_gtest(test_bad_input test_bad_input.cpp)

# Vulkan failures part way through a render (HAIRVK_INJECT_VK_ERROR): exit 3
# naming the error, the finished passes written, else nothing.
hairvk_add_gtest(test_device_faults test_device_faults.cpp)

# The device memory plan: the renderer's planned peak against the measured
# one for every scene, and buffers over the device's limits refused before
# anything is allocated.
hairvk_add_gtest(test_device_memory test_device_memory.cpp)
target_compile_definitions(test_device_memory PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# Scenes whose numbers together exhaust host memory or the float range
# (issue 16 classes 3 and 8), the film's non-finite guard, and the scene
# errors and warnings as the command line prints them.
hairvk_add_gtest(test_scene_limits test_scene_limits.cpp)
