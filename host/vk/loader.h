// The Vulkan loader (libvulkan.so.1), opened at run time so that hairvk
// starts, and its CPU paths run, on a machine without it.
//
// hairvk_core compiles with VK_NO_PROTOTYPES: every Vulkan function hairvk
// calls is a function pointer of the standard name in the global namespace,
// so calls read as usual (vkCreateBuffer(...)). Pointers are null until
// loaded; createInstance() in context.cpp loads them, so anything holding a
// Context or an instance may call them. A function hairvk starts to call is
// added to the list of its level below.
#pragma once

#ifndef VK_NO_PROTOTYPES
#error "hairvk_core and its users compile with VK_NO_PROTOTYPES (CMakeLists.txt sets it)"
#endif
#include <vulkan/vulkan.h>

// Queried with a null instance: what creating an instance needs.
#define HAIRVK_VK_GLOBAL_FUNCTIONS(X)     \
  X(vkCreateInstance)                     \
  X(vkEnumerateInstanceLayerProperties)   \
  X(vkEnumerateInstanceExtensionProperties)

// Take a VkInstance or VkPhysicalDevice.
#define HAIRVK_VK_INSTANCE_FUNCTIONS(X)       \
  X(vkDestroyInstance)                        \
  X(vkEnumeratePhysicalDevices)               \
  X(vkGetPhysicalDeviceFeatures)              \
  X(vkGetPhysicalDeviceFeatures2)             \
  X(vkGetPhysicalDeviceMemoryProperties)      \
  X(vkGetPhysicalDeviceProperties)            \
  X(vkGetPhysicalDeviceProperties2)           \
  X(vkGetPhysicalDeviceQueueFamilyProperties) \
  X(vkCreateDevice)

// Take a VkDevice, VkQueue or VkCommandBuffer.
#define HAIRVK_VK_DEVICE_FUNCTIONS(X)  \
  X(vkDestroyDevice)                   \
  X(vkDeviceWaitIdle)                  \
  X(vkGetDeviceQueue)                  \
  X(vkQueueSubmit)                     \
  X(vkCreateFence)                     \
  X(vkDestroyFence)                    \
  X(vkWaitForFences)                   \
  X(vkCreateBuffer)                    \
  X(vkDestroyBuffer)                   \
  X(vkCreateBufferView)                \
  X(vkDestroyBufferView)               \
  X(vkGetBufferMemoryRequirements)     \
  X(vkAllocateMemory)                  \
  X(vkFreeMemory)                      \
  X(vkBindBufferMemory)                \
  X(vkMapMemory)                       \
  X(vkCreateShaderModule)              \
  X(vkDestroyShaderModule)             \
  X(vkCreatePipelineCache)             \
  X(vkDestroyPipelineCache)            \
  X(vkCreateComputePipelines)          \
  X(vkDestroyPipeline)                 \
  X(vkCreatePipelineLayout)            \
  X(vkDestroyPipelineLayout)           \
  X(vkCreateDescriptorSetLayout)       \
  X(vkDestroyDescriptorSetLayout)      \
  X(vkCreateDescriptorPool)            \
  X(vkDestroyDescriptorPool)           \
  X(vkAllocateDescriptorSets)          \
  X(vkUpdateDescriptorSets)            \
  X(vkCreateQueryPool)                 \
  X(vkDestroyQueryPool)                \
  X(vkGetQueryPoolResults)             \
  X(vkCreateCommandPool)               \
  X(vkDestroyCommandPool)              \
  X(vkAllocateCommandBuffers)          \
  X(vkFreeCommandBuffers)              \
  X(vkBeginCommandBuffer)              \
  X(vkEndCommandBuffer)                \
  X(vkCmdBindPipeline)                 \
  X(vkCmdBindDescriptorSets)           \
  X(vkCmdPushConstants)                \
  X(vkCmdDispatch)                     \
  X(vkCmdDispatchIndirect)             \
  X(vkCmdPipelineBarrier)              \
  X(vkCmdFillBuffer)                   \
  X(vkCmdCopyBuffer)                   \
  X(vkCmdResetQueryPool)               \
  X(vkCmdWriteTimestamp)

#define HAIRVK_VK_DECLARE_FUNCTION(name) extern PFN_##name name;
extern PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr;  // from the library itself
// Null on a Vulkan 1.0 loader, which has no such function.
extern PFN_vkEnumerateInstanceVersion vkEnumerateInstanceVersion;
// Null on a loader older than Vulkan 1.2 (core since 1.2; buffers read
// through their device address need it, vk::Context::hasBufferDeviceAddress).
extern PFN_vkGetBufferDeviceAddress vkGetBufferDeviceAddress;
HAIRVK_VK_GLOBAL_FUNCTIONS(HAIRVK_VK_DECLARE_FUNCTION)
HAIRVK_VK_INSTANCE_FUNCTIONS(HAIRVK_VK_DECLARE_FUNCTION)
HAIRVK_VK_DEVICE_FUNCTIONS(HAIRVK_VK_DECLARE_FUNCTION)
#undef HAIRVK_VK_DECLARE_FUNCTION

namespace hairvk::vk {

// Opens the loader, on the first call of the process, and loads the global
// functions. The library is libvulkan.so.1 (else libvulkan.so), or the path
// or name in the environment variable HAIRVK_VULKAN_LOADER (for tests and
// unusual installs). Throws VulkanError naming the library and the Debian
// package when it cannot be opened.
void loadGlobalFunctions();

// Loads the instance- and device-level functions through `instance`, on the
// first call of the process (see loader.cpp for why that serves every
// instance and device). Throws VulkanError when the loader lacks one.
void loadInstanceFunctions(VkInstance instance);

}  // namespace hairvk::vk
