// The preview's window: GLFW for the window and input, a Vulkan swapchain on
// the context's queue, each frame an 8-bit sRGB image copied in with Dear
// ImGui's draw data on top.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "vk/buffer.h"
#include "vk/context.h"

struct GLFWwindow;
struct ImDrawData;

namespace hairvk {

// glfwInit and glfwTerminate. Throws InputError, saying that `hairvk
// render` works headless, when there is no display or GLFW cannot open it.
class WindowSystem {
 public:
  WindowSystem();
  ~WindowSystem();
  WindowSystem(const WindowSystem&) = delete;
  WindowSystem& operator=(const WindowSystem&) = delete;

  // A context that can present to this display: the surface extensions,
  // the swapchain extension and a queue family that passes GLFW's
  // presentation test. Its VulkanError says that `hairvk render` works
  // headless.
  std::unique_ptr<vk::Context> createContext(const std::string& deviceSelector) const;
};

class PreviewWindow {
 public:
  // A window of `width` x `height` pixels (the framebuffer may differ, see
  // extent()) with Dear ImGui set up for it.
  PreviewWindow(vk::Context& ctx, uint32_t width, uint32_t height, const std::string& title);
  ~PreviewWindow();
  PreviewWindow(const PreviewWindow&) = delete;
  PreviewWindow& operator=(const PreviewWindow&) = delete;

  GLFWwindow* handle() const { return window_; }
  // The swapchain images' size, which the image to show must have; after
  // the window was resized, the new size (the swapchain follows at once).
  uint32_t width() const { return extent_.width; }
  uint32_t height() const { return extent_.height; }

  // Starts Dear ImGui's frame; recreates the swapchain first when the
  // window's framebuffer changed size (so width()/height() may change).
  void beginFrame();
  // Shows `image` (linear radiance, width() x height(), tone-mapped to sRGB
  // like a PNG) and the frame's ImGui draw data, and waits for it.
  void present(const RgbImage& image);

 private:
  struct Functions;
  void createSwapchain();
  void destroySwapchain();
  void release();  // everything, for the destructor and a failed constructor

  vk::Context& ctx_;
  const Functions& fn_;
  GLFWwindow* window_ = nullptr;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkSurfaceFormatKHR format_{};
  VkRenderPass renderPass_ = VK_NULL_HANDLE;
  VkDescriptorPool imguiDescriptors_ = VK_NULL_HANDLE;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
  VkFence frameDone_ = VK_NULL_HANDLE;
  VkSemaphore imageAcquired_ = VK_NULL_HANDLE;
  bool imguiVulkanReady_ = false;
  bool imguiGlfwReady_ = false;

  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkExtent2D extent_{};
  uint32_t minImageCount_ = 0;
  std::vector<VkImage> images_;
  std::vector<VkImageView> views_;
  std::vector<VkFramebuffer> framebuffers_;
  std::vector<VkSemaphore> renderDone_;  // one per swapchain image
  std::optional<vk::Buffer> staging_;  // 8-bit pixels of the swapchain's size
  bool swapchainStale_ = false;
};

}  // namespace hairvk
