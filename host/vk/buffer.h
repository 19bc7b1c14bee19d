// Storage buffers (and texel-buffer views of them).
#pragma once

#include <cstddef>
#include <memory>
#include <ranges>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "vk/handle.h"

namespace hairvk::vk {

enum class MemoryKind {
  HostVisible,  // mapped host memory the device reads directly
  DeviceLocal,  // device memory; mapped on unified memory, else copied via staging
};

enum class BufferUsage {
  Storage,                 // storage buffer, transfer source and destination
  StorageAndIndirectArgs,  // ... and vkCmdDispatchIndirect arguments
  // A model array (shaders/kernels/model_arrays.glsl) that kernels built with
  // MODEL_ARRAYS_BY_ADDRESS read through its device address: bounded by
  // maxMemoryAllocationSize, not by maxStorageBufferRange. It comes with a
  // 16-byte storage buffer holding that address (addressRecord()), which
  // CommandList::bind binds in its place; transfer source and destination
  // too. Needs Context::hasBufferDeviceAddress().
  Addressed,
  // A model array that kernels built with MODEL_READS_TEXEL read as a
  // uniform texel buffer of RGBA32UI texels (texelView(), the whole buffer;
  // shaders/model_arrays.glsl MODEL_WORD_ARRAY), and the others, the build
  // that writes it included, as a storage buffer. Its size must be a
  // multiple of 16 bytes, and its texels at most maxTexelBufferElements.
  StorageAndTexel,
};

// Vulkan has no empty buffers: a zero-size Buffer is made this size.
inline constexpr VkDeviceSize kSmallestBufferBytes = 16;
// An Addressed buffer's address record (Buffer::addressRecord).
inline constexpr VkDeviceSize kAddressRecordBytes = 16;

// A storage buffer bound whole. A zero-size buffer is still bindable (it
// binds a kSmallestBufferBytes dummy range), so kernels should take element
// counts from push constants rather than from .length().
class Buffer {
 public:
  // Throws VulkanError naming the buffer when `bytes` exceeds the device's
  // maxStorageBufferRange (BufferUsage::Addressed: maxMemoryAllocationSize;
  // StorageAndTexel: also maxTexelBufferElements texels), when the
  // allocation fails, or when an Addressed buffer's device lacks
  // bufferDeviceAddress; std::invalid_argument for a StorageAndTexel size
  // that is no whole number of texels.
  Buffer(Context& ctx, std::string name, VkDeviceSize bytes,
         MemoryKind memory = MemoryKind::HostVisible, BufferUsage usage = BufferUsage::Storage);

  void upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);
  void download(void* data, VkDeviceSize bytes, VkDeviceSize offset = 0) const;

  // Any contiguous range of trivially copyable values: vector, array, span.
  template <std::ranges::contiguous_range Range>
  void upload(const Range& values, VkDeviceSize offset = 0) {
    using T = std::ranges::range_value_t<Range>;
    static_assert(std::is_trivially_copyable_v<T>);
    upload(std::ranges::data(values), std::ranges::size(values) * sizeof(T), offset);
  }

  template <class T>
  std::vector<T> download(size_t count, VkDeviceSize offset = 0) const {
    static_assert(std::is_trivially_copyable_v<T>);
    std::vector<T> values(count);
    download(values.data(), count * sizeof(T), offset);
    return values;
  }

  // Sets every 32-bit word to `value` (runs its own submission).
  void fill(uint32_t value);

  VkDeviceSize size() const { return size_; }
  VkBuffer handle() const { return buffer_.get(); }
  const std::string& name() const { return name_; }
  bool indirectArgs() const { return usage_ == BufferUsage::StorageAndIndirectArgs; }
  bool addressed() const { return usage_ == BufferUsage::Addressed; }
  // A StorageAndTexel buffer's RGBA32UI view; VK_NULL_HANDLE for others.
  VkBufferView texelView() const { return texelView_.get(); }
  // An Addressed buffer's address record, the buffer kernels bind for it;
  // std::logic_error for other buffers.
  const Buffer& addressRecord() const;

 private:
  void checkRange(const char* operation, VkDeviceSize bytes, VkDeviceSize offset) const;

  // Counts the buffer's memory in its context's deviceBytesInUse while it
  // lives; moves hand the count over.
  class MemoryAccount {
   public:
    MemoryAccount() = default;
    MemoryAccount(Context& ctx, VkDeviceSize bytes) : ctx_(&ctx), bytes_(bytes) { ctx.recordAllocation(bytes); }
    MemoryAccount(MemoryAccount&& other) noexcept
        : ctx_(other.ctx_), bytes_(std::exchange(other.bytes_, 0)) {}
    MemoryAccount& operator=(MemoryAccount&& other) noexcept {
      if (this != &other) {
        release();
        ctx_ = other.ctx_;
        bytes_ = std::exchange(other.bytes_, 0);
      }
      return *this;
    }
    ~MemoryAccount() { release(); }

   private:
    void release() {
      if (bytes_ != 0) ctx_->recordRelease(bytes_);
      bytes_ = 0;
    }
    Context* ctx_ = nullptr;
    VkDeviceSize bytes_ = 0;
  };

  Context* ctx_;
  std::string name_;
  VkDeviceSize size_;
  BufferUsage usage_;
  std::unique_ptr<Buffer> addressRecord_;
  DeviceHandle<VkDeviceMemory, vkFreeMemory> memory_;  // outlives buffer_
  DeviceHandle<VkBuffer, vkDestroyBuffer> buffer_;
  DeviceHandle<VkBufferView, vkDestroyBufferView> texelView_;  // destroyed before buffer_
  MemoryAccount account_;
  std::byte* mapped_ = nullptr;  // null when transfers go through staging
};

}  // namespace hairvk::vk
