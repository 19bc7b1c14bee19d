hairvk_add_gtest(test_vulkan_core test_vulkan_core.cpp)
# The command line without the Vulkan loader (HAIRVK_VULKAN_LOADER points nowhere).
hairvk_add_gtest(test_cli_no_vulkan test_cli_no_vulkan.cpp)
