// Move-only owner of one Vulkan device object.
#pragma once

#include <utility>

#include "vk/context.h"

namespace hairvk::vk {

// Every vkDestroy*/vkFreeMemory has the signature Destroy takes. Nothing is
// destroyed once the context is broken: the device may still use the object.
template <class T, void (*Destroy)(VkDevice, T, const VkAllocationCallbacks*)>
class DeviceHandle {
 public:
  DeviceHandle() = default;
  DeviceHandle(const Context& ctx, T handle) : ctx_(&ctx), handle_(handle) {}
  DeviceHandle(DeviceHandle&& other) noexcept
      : ctx_(other.ctx_), handle_(std::exchange(other.handle_, VK_NULL_HANDLE)) {}
  DeviceHandle& operator=(DeviceHandle&& other) noexcept {
    if (this != &other) {
      reset();
      ctx_ = other.ctx_;
      handle_ = std::exchange(other.handle_, VK_NULL_HANDLE);
    }
    return *this;
  }
  ~DeviceHandle() { reset(); }

  T get() const { return handle_; }

 private:
  void reset() {
    if (handle_ != VK_NULL_HANDLE && !ctx_->isBroken()) Destroy(ctx_->device(), handle_, nullptr);
    handle_ = VK_NULL_HANDLE;
  }

  const Context* ctx_ = nullptr;
  T handle_ = VK_NULL_HANDLE;
};

}  // namespace hairvk::vk
