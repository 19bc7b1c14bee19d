# Numerical stability at the extremes (docs/stability.md): each case in
# float on the GPU against double on the CPU; HAIRVK_STABILITY_FULL=1 runs
# the benchmark's sizes (tools/stability_report.sh).
hairvk_add_gtest(test_stability test_stability.cpp)
target_compile_definitions(test_stability PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
