#include "vk/memory_plan.h"

#include <algorithm>

#include "vk/buffer.h"
#include "vk/context.h"

namespace hairvk::vk {

namespace {

void checkLimit(const std::string& what, uint64_t bytes, const char* limitName, uint64_t limit,
                const char* why = "") {
  if (bytes <= limit) return;
  throw VulkanError(what + ": " + formatBytes(bytes) + " exceeds " + limitName + " " + formatBytes(limit) + " by " +
                    formatBytes(bytes - limit) + why);
}

}  // namespace

uint64_t MemoryPhase::bytes() const {
  uint64_t total = 0;
  for (const PlannedBuffer& buffer : buffers) {
    total += std::max(buffer.bytes, kSmallestBufferBytes);
    if (buffer.byAddress) total += kAddressRecordBytes;
  }
  return total;
}

uint64_t peakBytes(const std::vector<MemoryPhase>& phases) {
  uint64_t peak = 0;
  for (const MemoryPhase& phase : phases) peak = std::max(peak, phase.bytes());
  return peak;
}

MemoryLimits memoryLimitsOf(const Context& ctx) {
  VkPhysicalDeviceMaintenance3Properties maintenance3{};
  maintenance3.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES;
  VkPhysicalDeviceProperties2 properties{};
  properties.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  properties.pNext = &maintenance3;
  vkGetPhysicalDeviceProperties2(ctx.physicalDevice(), &properties);
  MemoryLimits limits;
  limits.maxStorageBufferRange = ctx.limits().maxStorageBufferRange;
  limits.maxMemoryAllocationSize = maintenance3.maxMemoryAllocationSize;
  limits.bufferDeviceAddress = ctx.hasBufferDeviceAddress();
  const VkPhysicalDeviceMemoryProperties& memory = ctx.memoryProperties();
  for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    if (memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) {
      limits.deviceLocalHeapBytes = memory.memoryHeaps[memory.memoryTypes[i].heapIndex].size;
      break;
    }
  }
  return limits;
}

void checkMemoryPlan(const std::vector<MemoryPhase>& phases, const MemoryLimits& limits) {
  for (const MemoryPhase& phase : phases) {
    for (const PlannedBuffer& buffer : phase.buffers) {
      if (!buffer.byAddress) {
        checkLimit(buffer.name, buffer.bytes, "maxStorageBufferRange", limits.maxStorageBufferRange);
      } else if (!limits.bufferDeviceAddress) {
        checkLimit(buffer.name, buffer.bytes, "maxStorageBufferRange", limits.maxStorageBufferRange,
                   ", and the device lacks the Vulkan 1.2 feature bufferDeviceAddress through which larger "
                   "arrays are read");
      }
      checkLimit(buffer.name, buffer.bytes, "maxMemoryAllocationSize", limits.maxMemoryAllocationSize);
    }
  }
  for (const MemoryPhase& phase : phases)
    checkLimit(phase.name, phase.bytes(), "the device-local heap", limits.deviceLocalHeapBytes);
}

}  // namespace hairvk::vk
