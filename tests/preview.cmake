# hairvk preview: the window under Xvfb against the batch render, the
# look-development path, no display. Without xvfb-run the window test skips,
# which ctest reports as skipped (gtest_discover_tests' SKIP_REGULAR_EXPRESSION).
hairvk_add_gtest(test_preview test_preview.cpp)
target_link_libraries(test_preview PRIVATE hairvk_preview)
target_compile_definitions(test_preview PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
