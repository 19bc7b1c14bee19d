// Recording a batch of work for Context::run.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "vk/handle.h"

namespace hairvk::vk {

class Buffer;
class Kernel;

// The bytes of a push-constant struct, for CommandList::dispatch.
template <class T>
std::span<const std::byte> pushConstants(const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  return std::as_bytes(std::span(&value, 1));
}

// One command buffer, handed to the function given to Context::run. Commands
// run in order but may overlap: put barrier() between a command that writes a
// buffer and one that reads it.
class CommandList {
 public:
  ~CommandList();
  CommandList(const CommandList&) = delete;
  CommandList& operator=(const CommandList&) = delete;

  // `buffers` binds to bindings 0..N-1 and must match kernel.bufferCount();
  // `push` must be exactly kernel.pushConstantBytes() long.
  void dispatch(const Kernel& kernel, const std::vector<const Buffer*>& buffers,
                std::span<const std::byte> push, uint32_t groupsX, uint32_t groupsY = 1,
                uint32_t groupsZ = 1);
  // Group counts come from three uint32 in `args` at `offset`, which must be
  // a BufferUsage::StorageAndIndirectArgs buffer written before a barrier().
  void dispatchIndirect(const Kernel& kernel, const std::vector<const Buffer*>& buffers,
                        std::span<const std::byte> push, const Buffer& args,
                        VkDeviceSize offset = 0);
  // Makes compute and transfer writes visible to later compute, indirect
  // argument and transfer reads and writes.
  void barrier();
  void fill(const Buffer& buffer, uint32_t value);
  void copy(const Buffer& src, const Buffer& dst, VkDeviceSize bytes, VkDeviceSize srcOffset = 0,
            VkDeviceSize dstOffset = 0);
  // Ends the stage called `label`, which began at the previous timestamp or
  // at the start of the run. No-op when the device has no timestamps.
  void timestamp(std::string label);

  VkCommandBuffer handle() const { return commands_; }  // for raw vkCmd* calls

 private:
  friend class Context;
  explicit CommandList(Context& ctx);
  StageTimings submit(std::chrono::milliseconds timeout);
  void bind(const Kernel& kernel, const std::vector<const Buffer*>& buffers,
            std::span<const std::byte> push);
  VkDescriptorSet allocateDescriptorSet(const Kernel& kernel);

  static constexpr uint32_t kMaxTimestamps = 256;

  Context& ctx_;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
  std::vector<DeviceHandle<VkDescriptorPool, vkDestroyDescriptorPool>> descriptorPools_;
  uint32_t setsLeft_ = 0;         // in descriptorPools_.back()
  uint32_t descriptorsLeft_ = 0;  // in descriptorPools_.back()
  DeviceHandle<VkQueryPool, vkDestroyQueryPool> timestamps_;
  std::vector<std::string> stageLabels_;
};

}  // namespace hairvk::vk
