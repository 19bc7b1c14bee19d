// The Vulkan instance, the chosen device and its compute queue.
#pragma once

#include "vk/loader.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hairvk::vk {

// Any Vulkan failure, no driver or no usable device. main() exits 3.
struct VulkanError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "VK_ERROR_DEVICE_LOST" and so on.
std::string resultName(VkResult result);

// Throws VulkanError "<call> failed: <result name> (<what>)" unless VK_SUCCESS.
void check(VkResult result, std::string_view call, std::string_view what = {});

// "3.2 GiB", "512 B": sizes in messages.
std::string formatBytes(uint64_t bytes);

struct DeviceInfo {
  uint32_t index = 0;  // position in the driver's enumeration order
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t apiVersion = 0;
  std::string driver;  // driver name and version
  uint32_t subgroupSize = 0;
  bool float64 = false;  // shaderFloat64
  bool int64 = false;    // shaderInt64
  bool bufferDeviceAddress = false;  // Vulkan 1.2 bufferDeviceAddress
  std::string unusableReason;    // empty when a Context can run on it
  bool automaticChoice = false;  // what an empty deviceSelector picks
};

// "discrete GPU", "CPU", ...
const char* deviceTypeName(VkPhysicalDeviceType type);

// "1.3.230"
std::string versionString(uint32_t version);

// Every device the loader reports, from an instance of its own.
std::vector<DeviceInfo> listDevices();

struct ContextOptions {
  // "" picks a discrete GPU, else integrated, else virtual, else CPU. A
  // decimal number is an index into listDevices(); anything else is a
  // case-insensitive substring of the device name (the first match wins).
  std::string deviceSelector{};  // {} keeps -Wextra quiet about {.validation = true}
  // Khronos validation layer (with synchronization validation). Also on when
  // the environment has HAIRVK_VALIDATION=1, as every test does.
  bool validation = false;
  // Extensions a window needs (surface, swapchain); none for compute.
  std::vector<std::string> instanceExtensions{};
  std::vector<std::string> deviceExtensions{};
  // When set, the queue must also do graphics and pass this test (can it
  // present to the window's display?); a device without such a queue
  // family throws VulkanError.
  std::function<bool(VkInstance, VkPhysicalDevice, uint32_t queueFamily)> canPresent{};
};

class CommandList;

// Milliseconds per stage, in recording order; each label names the stage
// that ended at that timestamp (see CommandList::timestamp).
using StageTimings = std::vector<std::pair<std::string, double>>;

inline constexpr std::chrono::milliseconds kDefaultSubmitTimeout{60'000};
inline constexpr std::chrono::milliseconds kAbandonedWorkGrace{5'000};

// True once a broken Context was destroyed while work it gave up on may
// still run on the device (lavapipe's queue thread, say, still compiling the
// kernel that timed out). Exit's static destructors (LLVM's, the validation
// layer's) would then pull the code from under that thread, a crash at
// exit: main() leaves with _exit after flushing its output instead.
bool abandonedWorkMayStillRun();

// Not thread-safe: one thread records and runs work at a time. Buffers and
// Kernels keep a pointer to their Context, which must outlive them.
class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // Records work with `record`, submits it and waits for it. A run that does
  // not finish within `timeout`, or a lost device, throws VulkanError and
  // leaves the context broken. Returns the stage timings; empty when the
  // queue has no timestamps (hasTimestamps() is false).
  StageTimings run(const std::function<void(CommandList&)>& record,
                   std::chrono::milliseconds timeout = kDefaultSubmitTimeout);

  const DeviceInfo& deviceInfo() const { return info_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
  const VkPhysicalDeviceMemoryProperties& memoryProperties() const { return memory_; }
  uint32_t subgroupSize() const { return info_.subgroupSize; }
  bool hasFloat64() const { return info_.float64; }  // enabled when supported
  bool hasInt64() const { return info_.int64; }      // enabled when supported
  // Buffers read through their device address (vk::BufferUsage::Addressed);
  // enabled when supported.
  bool hasBufferDeviceAddress() const { return info_.bufferDeviceAddress; }
  bool hasTimestamps() const { return timestampValidBits_ != 0; }
  uint32_t timestampValidBits() const { return timestampValidBits_; }

  bool validationEnabled() const { return messenger_ != VK_NULL_HANDLE; }
  // Validation WARNING and ERROR messages so far; each is also printed to
  // stderr prefixed "hairvk: validation: ".
  size_t validationMessageCount() const { return validationMessages_; }

  // True after a run timed out or lost the device. The device may still be
  // busy, so objects of a broken context are leaked rather than destroyed
  // (destroying them could hang or crash); further runs throw.
  bool isBroken() const { return broken_; }

  // After a timeout: waits at most `timeout` for the submitted work that
  // was given up on to finish. True when it has (or none was left running);
  // false after a device loss, whose work can never be seen to finish. The
  // destructor waits kAbandonedWorkGrace; should the work still run then,
  // abandonedWorkMayStillRun() is true from then on.
  bool waitForAbandonedWork(std::chrono::milliseconds timeout);

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return physicalDevice_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queueFamily() const { return queueFamily_; }
  VkPipelineCache pipelineCache() const { return pipelineCache_; }

  // Device memory held by Buffers now, and the most held at once since the
  // context was made or resetPeakDeviceBytes().
  uint64_t deviceBytesInUse() const { return deviceBytesInUse_; }
  uint64_t peakDeviceBytes() const { return peakDeviceBytes_; }
  void resetPeakDeviceBytes() { peakDeviceBytes_ = deviceBytesInUse_; }
  void recordAllocation(uint64_t bytes) {
    deviceBytesInUse_ += bytes;
    peakDeviceBytes_ = std::max(peakDeviceBytes_, deviceBytesInUse_);
  }
  void recordRelease(uint64_t bytes) { deviceBytesInUse_ -= bytes; }

  // Names an object in validation messages; no-op without validation.
  void setObjectName(VkObjectType type, uint64_t handle, const std::string& name) const;

 private:
  friend class CommandList;  // allocates from the command pool, marks broken, counts submissions

  void create(const ContextOptions& options);
  void destroy();
  // Test hook (docs/robustness.md): with HAIRVK_INJECT_VK_ERROR=<n>:device-lost
  // or <n>:out-of-device-memory in the environment, the n-th queue submission
  // of this context (counting from 1) reports that VkResult instead of
  // running. Called once per submission: the result to report, VK_SUCCESS
  // to submit for real.
  VkResult injectedSubmitResult();
  static VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(
      VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
      const VkDebugUtilsMessengerCallbackDataEXT* data, void* self);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName_ = nullptr;
  VkPhysicalDevice physicalDevice_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queueFamily_ = 0;
  uint32_t timestampValidBits_ = 0;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  VkPipelineCache pipelineCache_ = VK_NULL_HANDLE;
  DeviceInfo info_;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  std::atomic<size_t> validationMessages_{0};
  bool broken_ = false;
  std::vector<VkFence> abandonedFences_;  // of runs that timed out or lost the device, never destroyed
  uint64_t submissions_ = 0;
  uint64_t faultySubmission_ = 0;  // 0: none
  VkResult injectedResult_ = VK_SUCCESS;
  uint64_t deviceBytesInUse_ = 0;
  uint64_t peakDeviceBytes_ = 0;
};

}  // namespace hairvk::vk
