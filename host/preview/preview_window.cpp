#include "preview/preview_window.h"

// After vk/loader.h's Vulkan header, so GLFW declares its Vulkan functions,
// and without GLFW's own choice of graphics headers.
#include "vk/loader.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "errors.h"
#include "vk/commands.h"

namespace hairvk {

// Window-system and graphics functions hairvk's compute core does not load
// (vk/loader.h): the surface functions exist only on an instance that
// enabled the surface extensions, so they are loaded here, from the
// window's instance, as the loader's trampolines.
#define HAIRVK_PREVIEW_VK_FUNCTIONS(X)         \
  X(vkDestroySurfaceKHR)                       \
  X(vkGetPhysicalDeviceSurfaceCapabilitiesKHR) \
  X(vkGetPhysicalDeviceSurfaceFormatsKHR)      \
  X(vkGetPhysicalDeviceSurfaceSupportKHR)      \
  X(vkCreateSwapchainKHR)                      \
  X(vkDestroySwapchainKHR)                     \
  X(vkGetSwapchainImagesKHR)                   \
  X(vkAcquireNextImageKHR)                     \
  X(vkQueuePresentKHR)                         \
  X(vkCreateImageView)                         \
  X(vkDestroyImageView)                        \
  X(vkCreateRenderPass)                        \
  X(vkDestroyRenderPass)                       \
  X(vkCreateFramebuffer)                       \
  X(vkDestroyFramebuffer)                      \
  X(vkCreateSemaphore)                         \
  X(vkDestroySemaphore)                        \
  X(vkResetFences)                             \
  X(vkResetCommandBuffer)                      \
  X(vkCmdBeginRenderPass)                      \
  X(vkCmdEndRenderPass)                        \
  X(vkCmdCopyBufferToImage)

struct PreviewWindow::Functions {
#define HAIRVK_PREVIEW_DECLARE(name) PFN_##name name = nullptr;
  HAIRVK_PREVIEW_VK_FUNCTIONS(HAIRVK_PREVIEW_DECLARE)
#undef HAIRVK_PREVIEW_DECLARE

  // Loaded once: the trampolines serve every instance (vk/loader.cpp).
  static const Functions& load(VkInstance instance) {
    static std::once_flag once;
    static Functions functions;
    std::call_once(once, [&] {
#define HAIRVK_PREVIEW_LOAD(name)                                                                 \
  functions.name = reinterpret_cast<PFN_##name>(vkGetInstanceProcAddr(instance, #name));         \
  if (!functions.name) throw vk::VulkanError("the Vulkan loader has no " #name " for the preview");
      HAIRVK_PREVIEW_VK_FUNCTIONS(HAIRVK_PREVIEW_LOAD)
#undef HAIRVK_PREVIEW_LOAD
    });
    return functions;
  }
};

namespace {

const char* kHeadless = "; hairvk render works headless (--device gpu or cpu)";

void checkImgui(VkResult result) { vk::check(result, "Dear ImGui's Vulkan backend"); }

PFN_vkVoidFunction imguiFunction(const char* name, void* instance) {
  return vkGetInstanceProcAddr(static_cast<VkInstance>(instance), name);
}

bool glfwHasDisplay() {
  const char* x11 = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  return (x11 && *x11) || (wayland && *wayland);
}

// 0 for non-finite values and clamped to [0, 1], as PNG files are written.
uint8_t srgb8(float linear) {
  const double v = std::isfinite(linear) ? std::clamp(double(linear), 0.0, 1.0) : 0.0;
  return uint8_t(std::lround(255 * linearToSrgb(v)));
}

}  // namespace

WindowSystem::WindowSystem() {
  if (!glfwHasDisplay())
    throw InputError(std::string("preview: no display (neither DISPLAY nor WAYLAND_DISPLAY is set)") + kHeadless);
  if (!glfwInit()) {
    const char* description = nullptr;
    glfwGetError(&description);
    throw InputError(std::string("preview: cannot open the display (") + (description ? description : "GLFW failed") +
                     ")" + kHeadless);
  }
  if (!glfwVulkanSupported()) {
    glfwTerminate();
    throw vk::VulkanError(std::string("preview: GLFW finds no Vulkan loader that can present to a window") + kHeadless);
  }
}

WindowSystem::~WindowSystem() { glfwTerminate(); }

std::unique_ptr<vk::Context> WindowSystem::createContext(const std::string& deviceSelector) const {
  vk::ContextOptions options;
  options.deviceSelector = deviceSelector;
  uint32_t count = 0;
  const char** extensions = glfwGetRequiredInstanceExtensions(&count);
  if (!extensions) throw vk::VulkanError(std::string("preview: Vulkan cannot present to this display") + kHeadless);
  options.instanceExtensions.assign(extensions, extensions + count);
  options.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  options.canPresent = [](VkInstance instance, VkPhysicalDevice device, uint32_t family) {
    return glfwGetPhysicalDevicePresentationSupport(instance, device, family) == GLFW_TRUE;
  };
  try {
    return std::make_unique<vk::Context>(options);
  } catch (const vk::VulkanError& e) {
    throw vk::VulkanError(e.what() + std::string(kHeadless));
  }
}

PreviewWindow::PreviewWindow(vk::Context& ctx, uint32_t width, uint32_t height, const std::string& title)
    : ctx_(ctx), fn_(Functions::load(ctx.instance())) {
  try {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    window_ = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
    if (!window_) throw vk::VulkanError(std::string("preview: GLFW cannot create a window") + kHeadless);
    vk::check(glfwCreateWindowSurface(ctx.instance(), window_, nullptr, &surface_), "glfwCreateWindowSurface");
    VkBool32 supported = VK_FALSE;
    vk::check(fn_.vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physicalDevice(), ctx.queueFamily(), surface_, &supported),
              "vkGetPhysicalDeviceSurfaceSupportKHR");
    if (!supported) throw vk::VulkanError("preview: the device's queue cannot present to the window" + std::string(kHeadless));

    // UNORM, so the bytes written are the sRGB values shown (as in a PNG)
    // and Dear ImGui's colours come out as it means them.
    uint32_t count = 0;
    vk::check(fn_.vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physicalDevice(), surface_, &count, nullptr),
              "vkGetPhysicalDeviceSurfaceFormatsKHR");
    std::vector<VkSurfaceFormatKHR> formats(count);
    vk::check(fn_.vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physicalDevice(), surface_, &count, formats.data()),
              "vkGetPhysicalDeviceSurfaceFormatsKHR");
    const auto unorm = std::find_if(formats.begin(), formats.end(), [](const VkSurfaceFormatKHR& f) {
      return (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) &&
             f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    });
    if (unorm == formats.end())
      throw vk::VulkanError("preview: the window offers no 8-bit UNORM sRGB swapchain format");
    format_ = *unorm;

    VkAttachmentDescription attachment{};
    attachment.format = format_.format;
    attachment.samples = VK_SAMPLE_COUNT_1_BIT;
    attachment.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // the image copied in, under the panel
    attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    attachment.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachment.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachment.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    attachment.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference reference{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &reference;
    VkSubpassDependency dependencies[2]{};
    // The copy (made visible by present()'s barrier) before the drawing ...
    dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[0].dstSubpass = 0;
    dependencies[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependencies[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependencies[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    // ... and the drawing before the presentation engine reads the image.
    dependencies[1].srcSubpass = 0;
    dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependencies[1].dstStageMask = VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT;
    dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo passInfo{};
    passInfo.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
    passInfo.attachmentCount = 1;
    passInfo.pAttachments = &attachment;
    passInfo.subpassCount = 1;
    passInfo.pSubpasses = &subpass;
    passInfo.dependencyCount = 2;
    passInfo.pDependencies = dependencies;
    vk::check(fn_.vkCreateRenderPass(ctx.device(), &passInfo, nullptr, &renderPass_), "vkCreateRenderPass");

    VkCommandPoolCreateInfo poolInfo{};
    poolInfo.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily();
    vk::check(vkCreateCommandPool(ctx.device(), &poolInfo, nullptr, &commandPool_), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo allocateInfo{};
    allocateInfo.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    allocateInfo.commandPool = commandPool_;
    allocateInfo.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocateInfo.commandBufferCount = 1;
    vk::check(vkAllocateCommandBuffers(ctx.device(), &allocateInfo, &commands_), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fenceInfo{};
    fenceInfo.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    vk::check(vkCreateFence(ctx.device(), &fenceInfo, nullptr, &frameDone_), "vkCreateFence");
    VkSemaphoreCreateInfo semaphoreInfo{};
    semaphoreInfo.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
    vk::check(fn_.vkCreateSemaphore(ctx.device(), &semaphoreInfo, nullptr, &imageAcquired_), "vkCreateSemaphore");

    createSwapchain();

    // The font atlas takes one combined image sampler set.
    VkDescriptorPoolSize poolSize{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
    VkDescriptorPoolCreateInfo descriptorInfo{};
    descriptorInfo.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    descriptorInfo.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    descriptorInfo.maxSets = 1;
    descriptorInfo.poolSizeCount = 1;
    descriptorInfo.pPoolSizes = &poolSize;
    vk::check(vkCreateDescriptorPool(ctx.device(), &descriptorInfo, nullptr, &imguiDescriptors_),
              "vkCreateDescriptorPool");

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working directory
    imguiGlfwReady_ = ImGui_ImplGlfw_InitForVulkan(window_, true);
    if (!ImGui_ImplVulkan_LoadFunctions(imguiFunction, ctx.instance()))
      throw vk::VulkanError("preview: Dear ImGui's Vulkan backend cannot load its functions");
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = ctx.instance();
    info.PhysicalDevice = ctx.physicalDevice();
    info.Device = ctx.device();
    info.QueueFamily = ctx.queueFamily();
    info.Queue = ctx.queue();
    info.PipelineCache = ctx.pipelineCache();
    info.DescriptorPool = imguiDescriptors_;
    info.MinImageCount = minImageCount_;
    info.ImageCount = uint32_t(images_.size());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkImgui;
    imguiVulkanReady_ = ImGui_ImplVulkan_Init(&info, renderPass_);
    if (!imguiVulkanReady_) throw vk::VulkanError("preview: Dear ImGui's Vulkan backend failed to start");
    ctx.run([](vk::CommandList& commands) { ImGui_ImplVulkan_CreateFontsTexture(commands.handle()); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  } catch (...) {
    release();
    throw;
  }
}

PreviewWindow::~PreviewWindow() { release(); }

void PreviewWindow::release() {
  if (ctx_.isBroken()) return;  // the device may still use the objects
  const VkDevice device = ctx_.device();
  (void)vkDeviceWaitIdle(device);
  if (imguiVulkanReady_) ImGui_ImplVulkan_Shutdown();
  if (imguiGlfwReady_) ImGui_ImplGlfw_Shutdown();
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  imguiVulkanReady_ = imguiGlfwReady_ = false;
  destroySwapchain();
  if (swapchain_) fn_.vkDestroySwapchainKHR(device, swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
  if (imguiDescriptors_) vkDestroyDescriptorPool(device, imguiDescriptors_, nullptr);
  if (imageAcquired_) fn_.vkDestroySemaphore(device, imageAcquired_, nullptr);
  if (frameDone_) vkDestroyFence(device, frameDone_, nullptr);
  if (commandPool_) vkDestroyCommandPool(device, commandPool_, nullptr);
  if (renderPass_) fn_.vkDestroyRenderPass(device, renderPass_, nullptr);
  if (surface_) fn_.vkDestroySurfaceKHR(ctx_.instance(), surface_, nullptr);
  if (window_) glfwDestroyWindow(window_);
  imguiDescriptors_ = VK_NULL_HANDLE;
  imageAcquired_ = VK_NULL_HANDLE;
  frameDone_ = VK_NULL_HANDLE;
  commandPool_ = VK_NULL_HANDLE;
  renderPass_ = VK_NULL_HANDLE;
  surface_ = VK_NULL_HANDLE;
  window_ = nullptr;
}

void PreviewWindow::createSwapchain() {
  const VkDevice device = ctx_.device();
  VkSurfaceCapabilitiesKHR caps{};
  vk::check(fn_.vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physicalDevice(), surface_, &caps),
            "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
  if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
    throw vk::VulkanError("preview: the window's swapchain images cannot be copied to");
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  extent_ = caps.currentExtent;
  if (extent_.width == UINT32_MAX) {  // the window takes the swapchain's size
    extent_.width = std::clamp(uint32_t(width), caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height = std::clamp(uint32_t(height), caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  minImageCount_ = caps.maxImageCount ? std::min(caps.minImageCount + 1, caps.maxImageCount) : caps.minImageCount + 1;
  minImageCount_ = std::max(minImageCount_, 2u);  // what Dear ImGui's backend requires

  VkSwapchainCreateInfoKHR info{};
  info.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
  info.surface = surface_;
  info.minImageCount = minImageCount_;
  info.imageFormat = format_.format;
  info.imageColorSpace = format_.colorSpace;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  for (VkCompositeAlphaFlagBitsKHR alpha : {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
                                            VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR,
                                            VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR}) {
    if (caps.supportedCompositeAlpha & alpha) {
      info.compositeAlpha = alpha;
      break;
    }
  }
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always there; the frame's GPU work sets the pace anyway
  info.clipped = VK_TRUE;
  info.oldSwapchain = swapchain_;
  VkSwapchainKHR created = VK_NULL_HANDLE;
  vk::check(fn_.vkCreateSwapchainKHR(device, &info, nullptr, &created), "vkCreateSwapchainKHR");
  if (swapchain_) fn_.vkDestroySwapchainKHR(device, swapchain_, nullptr);
  swapchain_ = created;

  uint32_t count = 0;
  vk::check(fn_.vkGetSwapchainImagesKHR(device, swapchain_, &count, nullptr), "vkGetSwapchainImagesKHR");
  images_.resize(count);
  vk::check(fn_.vkGetSwapchainImagesKHR(device, swapchain_, &count, images_.data()), "vkGetSwapchainImagesKHR");
  for (VkImage image : images_) {
    VkImageViewCreateInfo viewInfo{};
    viewInfo.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
    viewInfo.image = image;
    viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
    viewInfo.format = format_.format;
    viewInfo.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    vk::check(fn_.vkCreateImageView(device, &viewInfo, nullptr, &view), "vkCreateImageView");
    views_.push_back(view);
    VkFramebufferCreateInfo framebufferInfo{};
    framebufferInfo.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
    framebufferInfo.renderPass = renderPass_;
    framebufferInfo.attachmentCount = 1;
    framebufferInfo.pAttachments = &view;
    framebufferInfo.width = extent_.width;
    framebufferInfo.height = extent_.height;
    framebufferInfo.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    vk::check(fn_.vkCreateFramebuffer(device, &framebufferInfo, nullptr, &framebuffer), "vkCreateFramebuffer");
    framebuffers_.push_back(framebuffer);
    VkSemaphoreCreateInfo semaphoreInfo{};
    semaphoreInfo.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
    VkSemaphore semaphore = VK_NULL_HANDLE;
    vk::check(fn_.vkCreateSemaphore(device, &semaphoreInfo, nullptr, &semaphore), "vkCreateSemaphore");
    renderDone_.push_back(semaphore);
  }
  staging_.reset();
  staging_.emplace(ctx_, "preview pixels", VkDeviceSize(extent_.width) * extent_.height * 4);
  swapchainStale_ = false;
}

// Everything made from the swapchain but the swapchain, which the next one
// replaces (oldSwapchain).
void PreviewWindow::destroySwapchain() {
  const VkDevice device = ctx_.device();
  for (VkFramebuffer framebuffer : framebuffers_) fn_.vkDestroyFramebuffer(device, framebuffer, nullptr);
  for (VkImageView view : views_) fn_.vkDestroyImageView(device, view, nullptr);
  for (VkSemaphore semaphore : renderDone_) fn_.vkDestroySemaphore(device, semaphore, nullptr);
  framebuffers_.clear();
  views_.clear();
  renderDone_.clear();
  images_.clear();
  staging_.reset();
}

void PreviewWindow::beginFrame() {
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  while ((width == 0 || height == 0) && !glfwWindowShouldClose(window_)) {  // minimised
    glfwWaitEvents();
    glfwGetFramebufferSize(window_, &width, &height);
  }
  if (swapchainStale_ || uint32_t(width) != extent_.width || uint32_t(height) != extent_.height) {
    vk::check(vkDeviceWaitIdle(ctx_.device()), "vkDeviceWaitIdle");
    destroySwapchain();
    createSwapchain();
    ImGui_ImplVulkan_SetMinImageCount(minImageCount_);
  }
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void PreviewWindow::present(const RgbImage& image) {
  ImGui::Render();
  if (image.width != extent_.width || image.height != extent_.height)
    throw std::logic_error("PreviewWindow::present: the image is not the swapchain's size");
  const VkDevice device = ctx_.device();
  uint32_t index = 0;
  const VkResult acquired =
      fn_.vkAcquireNextImageKHR(device, swapchain_, UINT64_MAX, imageAcquired_, VK_NULL_HANDLE, &index);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {  // resized since beginFrame: skip this frame
    swapchainStale_ = true;
    return;
  }
  if (acquired != VK_SUBOPTIMAL_KHR) vk::check(acquired, "vkAcquireNextImageKHR");

  const bool bgra = format_.format == VK_FORMAT_B8G8R8A8_UNORM;
  std::vector<uint8_t> pixels(image.pixels.size() * 4);
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    const glm::vec3& c = image.pixels[i];
    pixels[4 * i + 0] = srgb8(bgra ? c.b : c.r);
    pixels[4 * i + 1] = srgb8(c.g);
    pixels[4 * i + 2] = srgb8(bgra ? c.r : c.b);
    pixels[4 * i + 3] = 255;
  }
  staging_->upload(pixels);

  vk::check(fn_.vkResetCommandBuffer(commands_, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vk::check(vkBeginCommandBuffer(commands_, &begin), "vkBeginCommandBuffer");
  VkImageMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
  barrier.srcQueueFamilyIndex = barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = images_[index];
  barrier.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  // The acquire semaphore's wait is at the transfer stage, which this
  // barrier's source scope chains to.
  barrier.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  barrier.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  barrier.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  vkCmdPipelineBarrier(commands_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &barrier);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent_.width, extent_.height, 1};
  fn_.vkCmdCopyBufferToImage(commands_, staging_->handle(), images_[index], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                             &region);
  barrier.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  barrier.newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  vkCmdPipelineBarrier(commands_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, 0,
                       nullptr, 0, nullptr, 1, &barrier);
  VkRenderPassBeginInfo pass{};
  pass.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
  pass.renderPass = renderPass_;
  pass.framebuffer = framebuffers_[index];
  pass.renderArea.extent = extent_;
  fn_.vkCmdBeginRenderPass(commands_, &pass, VK_SUBPASS_CONTENTS_INLINE);
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), commands_);
  fn_.vkCmdEndRenderPass(commands_);
  vk::check(vkEndCommandBuffer(commands_), "vkEndCommandBuffer");

  const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
  VkSubmitInfo submit{};
  submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &imageAcquired_;
  submit.pWaitDstStageMask = &waitStage;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &commands_;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &renderDone_[index];
  vk::check(fn_.vkResetFences(device, 1, &frameDone_), "vkResetFences");
  vk::check(vkQueueSubmit(ctx_.queue(), 1, &submit, frameDone_), "vkQueueSubmit", "preview frame");
  VkPresentInfoKHR presentInfo{};
  presentInfo.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
  presentInfo.waitSemaphoreCount = 1;
  presentInfo.pWaitSemaphores = &renderDone_[index];
  presentInfo.swapchainCount = 1;
  presentInfo.pSwapchains = &swapchain_;
  presentInfo.pImageIndices = &index;
  const VkResult presented = fn_.vkQueuePresentKHR(ctx_.queue(), &presentInfo);
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR || acquired == VK_SUBOPTIMAL_KHR)
    swapchainStale_ = true;
  else
    vk::check(presented, "vkQueuePresentKHR");
  // One frame in flight: the staging buffer, command buffer and acquire
  // semaphore are free again for the next.
  vk::check(vkWaitForFences(device, 1, &frameDone_, VK_TRUE, UINT64_MAX), "vkWaitForFences", "preview frame");
}

}  // namespace hairvk
