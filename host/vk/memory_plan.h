// The device memory a piece of work will allocate, listed before it does and
// checked against the device's limits, so a scene too large for the device
// fails with the limit it exceeds instead of part way through allocating.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vk/loader.h"

namespace hairvk::vk {

class Context;

// A device buffer still to be made: its name, as the vk::Buffer will be
// called, its size, and whether kernels read it through its device address
// (a model array of a model too large to bind, vk::BufferUsage::Addressed:
// bounded by maxMemoryAllocationSize, not by maxStorageBufferRange, and made
// with a 16-byte address record beside it).
struct PlannedBuffer {
  std::string name;
  VkDeviceSize bytes = 0;
  bool byAddress = false;
};

// Buffers alive at the same time.
struct MemoryPhase {
  std::string name;
  std::vector<PlannedBuffer> buffers;
  // The device memory they take, each as vk::Buffer makes it (a zero-size
  // buffer takes the smallest one; one read by address, its address record
  // too). A driver may round each up to its alignment; lavapipe does not.
  uint64_t bytes() const;
};

// Phases follow one another: the peak is the largest.
uint64_t peakBytes(const std::vector<MemoryPhase>& phases);

struct MemoryLimits {
  VkDeviceSize maxStorageBufferRange = 0;
  VkDeviceSize maxMemoryAllocationSize = 0;  // VkPhysicalDeviceMaintenance3Properties
  // The heap of the first device-local memory type, the one vk::Buffer
  // takes for MemoryKind::DeviceLocal.
  VkDeviceSize deviceLocalHeapBytes = 0;
  bool bufferDeviceAddress = false;  // Context::hasBufferDeviceAddress
};

MemoryLimits memoryLimitsOf(const Context& ctx);

// Throws VulkanError for the first buffer over maxStorageBufferRange (one
// bound as a descriptor, or one read by address on a device that cannot) or
// maxMemoryAllocationSize (any), or phase over the device-local heap:
// "path hits: 160.0 MiB exceeds maxStorageBufferRange 128.0 MiB by 32.0 MiB".
void checkMemoryPlan(const std::vector<MemoryPhase>& phases, const MemoryLimits& limits);

}  // namespace hairvk::vk
