// Move-only owner of one Vulkan device object.
#pragma once

#include <utility>

#include "vk/context.h"
#include "vk/loader.h"

namespace hairvk::vk {

// Every vkDestroy*/vkFreeMemory has the signature Destroy takes. Destroy
// refers to the function pointer (vk/loader.h), which is loaded at run time
// and so read only when the object is destroyed. Nothing is destroyed once
// the context is broken: the device may still use the object.
template <class T, void (VKAPI_PTR* const& Destroy)(VkDevice, T, const VkAllocationCallbacks*)>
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
