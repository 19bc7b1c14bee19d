# The Vulkan host core (paths relative to the project root) and the kernels
# only its tests use.
set(HAIRVK_VULKAN_SOURCES
  host/vk/loader.cpp
  host/vk/context.cpp
  host/vk/buffer.cpp
  host/vk/kernel.cpp
  host/vk/commands.cpp
  host/vk/memory_plan.cpp
)
set(HAIRVK_TEST_KERNELS
  shaders/kernels/selftest_saxpy.comp
  shaders/kernels/selftest_dispatch_args.comp
  shaders/kernels/selftest_spin.comp
)
