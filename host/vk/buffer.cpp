#include "vk/buffer.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include "vk/commands.h"
#include "vk/loader.h"
#include "vk/memory_plan.h"

namespace hairvk::vk {

namespace {

// An RGBA32UI texel.
constexpr VkDeviceSize kTexelBytes = 16;

constexpr VkMemoryPropertyFlags kMappable =
    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

// The first allowed memory type with all `required` flags, preferring one
// that also has the `preferred` flags.
uint32_t findMemoryType(const VkPhysicalDeviceMemoryProperties& memory, uint32_t allowedTypes,
                        VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred,
                        const std::string& bufferName) {
  for (VkMemoryPropertyFlags flags : {required | preferred, required}) {
    for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
      if ((allowedTypes & (1u << i)) && (memory.memoryTypes[i].propertyFlags & flags) == flags) {
        return i;
      }
    }
  }
  throw VulkanError("no suitable Vulkan memory type for buffer '" + bufferName + "'");
}

}  // namespace

Buffer::Buffer(Context& ctx, std::string name, VkDeviceSize bytes, MemoryKind memory,
               BufferUsage usage)
    : ctx_(&ctx), name_(std::move(name)), size_(bytes), usage_(usage) {
  if (addressed() && !ctx.hasBufferDeviceAddress()) {
    throw VulkanError("buffer '" + name_ + "' is read through its device address, which needs the " +
                      "Vulkan 1.2 feature bufferDeviceAddress; '" + ctx.deviceInfo().name +
                      "' does not support it");
  }
  const bool texels = usage == BufferUsage::StorageAndTexel;
  if (texels && bytes % kTexelBytes != 0) {
    throw std::invalid_argument("buffer '" + name_ + "' of " + std::to_string(bytes) +
                                " bytes is read as texels of " + std::to_string(kTexelBytes) +
                                " bytes, so needs a multiple of that");
  }
  const uint64_t texelLimit = ctx.limits().maxTexelBufferElements;
  if (texels && bytes / kTexelBytes > texelLimit) {
    throw VulkanError("buffer '" + name_ + "' is read as " + std::to_string(bytes / kTexelBytes) +
                      " RGBA32UI texels but the device's maxTexelBufferElements is " + std::to_string(texelLimit));
  }
  const VkDeviceSize limit =
      addressed() ? memoryLimitsOf(ctx).maxMemoryAllocationSize : ctx.limits().maxStorageBufferRange;
  if (bytes > limit) {
    throw VulkanError("buffer '" + name_ + "' needs " + formatBytes(bytes) + " (" +
                      std::to_string(bytes) + " bytes) but the device's " +
                      (addressed() ? "maxMemoryAllocationSize" : "maxStorageBufferRange") + " is " +
                      formatBytes(limit) + " (" + std::to_string(limit) + " bytes)");
  }

  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = std::max(bytes, kSmallestBufferBytes);
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
               VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  if (indirectArgs()) info.usage |= VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
  if (texels) info.usage |= VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
  if (addressed()) {
    info.usage = VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                 VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  }
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buffer = VK_NULL_HANDLE;
  check(vkCreateBuffer(ctx.device(), &info, nullptr, &buffer), "vkCreateBuffer", name_);
  buffer_ = {ctx, buffer};
  ctx.setObjectName(VK_OBJECT_TYPE_BUFFER, uint64_t(buffer), name_);

  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(ctx.device(), buffer, &requirements);
  // The first device-local type is the one drivers mean for device data; on
  // unified memory it is also mappable, which saves the staging copies.
  const uint32_t type =
      memory == MemoryKind::HostVisible
          ? findMemoryType(ctx.memoryProperties(), requirements.memoryTypeBits, kMappable,
                           VK_MEMORY_PROPERTY_HOST_CACHED_BIT, name_)
          : findMemoryType(ctx.memoryProperties(), requirements.memoryTypeBits,
                           VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0, name_);
  VkMemoryAllocateInfo allocation{};
  allocation.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  allocation.allocationSize = requirements.size;
  allocation.memoryTypeIndex = type;
  VkMemoryAllocateFlagsInfo allocationFlags{};
  allocationFlags.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO;
  allocationFlags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
  if (addressed()) allocation.pNext = &allocationFlags;
  VkDeviceMemory deviceMemory = VK_NULL_HANDLE;
  check(vkAllocateMemory(ctx.device(), &allocation, nullptr, &deviceMemory), "vkAllocateMemory",
        "allocating " + formatBytes(requirements.size) + " for '" + name_ + "'");
  memory_ = {ctx, deviceMemory};
  account_ = MemoryAccount(ctx, requirements.size);
  check(vkBindBufferMemory(ctx.device(), buffer, deviceMemory, 0), "vkBindBufferMemory", name_);

  if ((ctx.memoryProperties().memoryTypes[type].propertyFlags & kMappable) == kMappable) {
    void* mapped = nullptr;
    check(vkMapMemory(ctx.device(), deviceMemory, 0, VK_WHOLE_SIZE, 0, &mapped), "vkMapMemory",
          name_);
    mapped_ = static_cast<std::byte*>(mapped);
  }

  if (texels) {
    VkBufferViewCreateInfo viewInfo{};
    viewInfo.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
    viewInfo.buffer = buffer;
    viewInfo.format = VK_FORMAT_R32G32B32A32_UINT;  // uniform texel buffers of it are required of every device
    viewInfo.offset = 0;
    viewInfo.range = VK_WHOLE_SIZE;
    VkBufferView view = VK_NULL_HANDLE;
    check(vkCreateBufferView(ctx.device(), &viewInfo, nullptr, &view), "vkCreateBufferView", name_);
    texelView_ = {ctx, view};
  }

  if (addressed()) {
    VkBufferDeviceAddressInfo addressInfo{};
    addressInfo.sType = VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO;
    addressInfo.buffer = buffer;
    const std::array<VkDeviceAddress, kAddressRecordBytes / sizeof(VkDeviceAddress)> record{
        vkGetBufferDeviceAddress(ctx.device(), &addressInfo)};
    addressRecord_ = std::make_unique<Buffer>(ctx, name_ + " (address)", sizeof(record));
    addressRecord_->upload(record);
  }
}

const Buffer& Buffer::addressRecord() const {
  if (!addressed()) {
    throw std::logic_error("buffer '" + name_ + "' was not made with BufferUsage::Addressed");
  }
  return *addressRecord_;
}

void Buffer::checkRange(const char* operation, VkDeviceSize bytes, VkDeviceSize offset) const {
  if (offset > size_ || bytes > size_ - offset) {
    throw std::out_of_range(std::string(operation) + " of " + std::to_string(bytes) +
                            " bytes at offset " + std::to_string(offset) + " overruns buffer '" +
                            name_ + "' of " + std::to_string(size_) + " bytes");
  }
}

void Buffer::upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
  checkRange("upload", bytes, offset);
  if (bytes == 0) return;
  if (mapped_) {
    std::memcpy(mapped_ + offset, data, bytes);
    return;
  }
  Buffer staging(*ctx_, name_ + " (upload staging)", bytes);
  staging.upload(data, bytes);
  ctx_->run([&](CommandList& cmd) { cmd.copy(staging, *this, bytes, 0, offset); });
}

void Buffer::download(void* data, VkDeviceSize bytes, VkDeviceSize offset) const {
  checkRange("download", bytes, offset);
  if (bytes == 0) return;
  if (mapped_) {
    std::memcpy(data, mapped_ + offset, bytes);
    return;
  }
  Buffer staging(*ctx_, name_ + " (download staging)", bytes);
  ctx_->run([&](CommandList& cmd) { cmd.copy(*this, staging, bytes, offset, 0); });
  staging.download(data, bytes);
}

void Buffer::fill(uint32_t value) {
  ctx_->run([&](CommandList& cmd) { cmd.fill(*this, value); });
}

}  // namespace hairvk::vk
