#include "vk/commands.h"

#include <algorithm>

#include "vk/buffer.h"
#include "vk/kernel.h"
#include "vk/loader.h"

namespace hairvk::vk {

namespace {

// Sizes of each descriptor pool; another is added when one runs out.
constexpr uint32_t kSetsPerPool = 256;
constexpr uint32_t kDescriptorsPerPool = 2048;

// Every command this class records writes from one of these stages.
constexpr VkPipelineStageFlags kWritingStages =
    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;

// Makes all compute and transfer writes so far visible to `dstAccess` in `dstStages`.
void memoryBarrier(VkCommandBuffer commands, VkPipelineStageFlags dstStages,
                   VkAccessFlags dstAccess) {
  VkMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  barrier.dstAccessMask = dstAccess;
  vkCmdPipelineBarrier(commands, kWritingStages, dstStages, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

}  // namespace

StageTimings Context::run(const std::function<void(CommandList&)>& record,
                          std::chrono::milliseconds timeout) {
  if (broken_) {
    throw VulkanError("the Vulkan device is unusable after an earlier timeout or device loss");
  }
  CommandList commands(*this);
  record(commands);
  return commands.submit(timeout);
}

CommandList::CommandList(Context& ctx) : ctx_(ctx) {
  VkCommandBufferAllocateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  info.commandPool = ctx.commandPool_;
  info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  info.commandBufferCount = 1;
  check(vkAllocateCommandBuffers(ctx.device(), &info, &commands_), "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(commands_, &begin), "vkBeginCommandBuffer");

  if (ctx.hasTimestamps()) {
    VkQueryPoolCreateInfo queryInfo{};
    queryInfo.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    queryInfo.queryType = VK_QUERY_TYPE_TIMESTAMP;
    queryInfo.queryCount = kMaxTimestamps;
    VkQueryPool pool = VK_NULL_HANDLE;
    check(vkCreateQueryPool(ctx.device(), &queryInfo, nullptr, &pool), "vkCreateQueryPool");
    timestamps_ = {ctx, pool};
    vkCmdResetQueryPool(commands_, pool, 0, kMaxTimestamps);
    // Query 0 marks the start of the run, so the first stage has a duration.
    vkCmdWriteTimestamp(commands_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, pool, 0);
  }
}

CommandList::~CommandList() {
  // A broken context's command buffer may still be executing.
  if (!ctx_.isBroken()) vkFreeCommandBuffers(ctx_.device(), ctx_.commandPool_, 1, &commands_);
}

VkDescriptorSet CommandList::allocateDescriptorSet(const Kernel& kernel) {
  const uint32_t needed = kernel.bufferCount();
  if (descriptorPools_.empty() || setsLeft_ == 0 || descriptorsLeft_ < needed) {
    const uint32_t descriptors = std::max(kDescriptorsPerPool, needed);
    // Either type may take all of a set's descriptors (descriptorsLeft_
    // counts both together).
    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, descriptors},
                                          {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, descriptors}};
    VkDescriptorPoolCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    info.maxSets = kSetsPerPool;
    info.poolSizeCount = 2;
    info.pPoolSizes = sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    check(vkCreateDescriptorPool(ctx_.device(), &info, nullptr, &pool), "vkCreateDescriptorPool");
    descriptorPools_.emplace_back(ctx_, pool);
    setsLeft_ = kSetsPerPool;
    descriptorsLeft_ = descriptors;
  }
  const VkDescriptorSetLayout layout = kernel.setLayout();
  VkDescriptorSetAllocateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  info.descriptorPool = descriptorPools_.back().get();
  info.descriptorSetCount = 1;
  info.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  check(vkAllocateDescriptorSets(ctx_.device(), &info, &set), "vkAllocateDescriptorSets",
        kernel.name());
  --setsLeft_;
  descriptorsLeft_ -= needed;
  return set;
}

void CommandList::bind(const Kernel& kernel, const std::vector<const Buffer*>& buffers,
                       std::span<const std::byte> push) {
  if (buffers.size() != kernel.bufferCount()) {
    throw std::invalid_argument("kernel '" + kernel.name() + "' takes " +
                                std::to_string(kernel.bufferCount()) + " buffers, got " +
                                std::to_string(buffers.size()));
  }
  if (push.size() != kernel.pushConstantBytes()) {
    throw std::invalid_argument("kernel '" + kernel.name() + "' takes " +
                                std::to_string(kernel.pushConstantBytes()) +
                                " bytes of push constants, got " + std::to_string(push.size()));
  }
  for (size_t i = 0; i < buffers.size(); ++i) {
    if (!buffers[i]) {
      throw std::invalid_argument("kernel '" + kernel.name() + "': buffer " + std::to_string(i) +
                                  " is null");
    }
    if (kernel.texelBinding(uint32_t(i)) && buffers[i]->texelView() == VK_NULL_HANDLE) {
      throw std::invalid_argument("kernel '" + kernel.name() + "' reads buffer '" + buffers[i]->name() +
                                  "' as texels, but it has no texel view (BufferUsage::StorageAndTexel)");
    }
    if (buffers[i]->addressed() && kernel.modelArrays() != ModelArrays::ByAddress) {
      throw std::invalid_argument("kernel '" + kernel.name() + "' binds buffer '" + buffers[i]->name() +
                                  "', which is read by address, but reads its model arrays bound");
    }
  }
  vkCmdBindPipeline(commands_, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.pipeline());
  if (!buffers.empty()) {
    const VkDescriptorSet set = allocateDescriptorSet(kernel);
    std::vector<VkDescriptorBufferInfo> infos;
    std::vector<VkBufferView> views;
    std::vector<VkWriteDescriptorSet> writes;
    infos.reserve(buffers.size());  // writes point into them
    views.reserve(buffers.size());
    for (uint32_t i = 0; i < buffers.size(); ++i) {
      VkWriteDescriptorSet write{};
      write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      write.dstSet = set;
      write.dstBinding = i;
      write.descriptorCount = 1;
      if (kernel.texelBinding(i)) {
        views.push_back(buffers[i]->texelView());
        write.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        write.pTexelBufferView = &views.back();
      } else {
        const Buffer& bound = buffers[i]->addressed() ? buffers[i]->addressRecord() : *buffers[i];
        infos.push_back({bound.handle(), 0, VK_WHOLE_SIZE});
        write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        write.pBufferInfo = &infos.back();
      }
      writes.push_back(write);
    }
    vkUpdateDescriptorSets(ctx_.device(), uint32_t(writes.size()), writes.data(), 0, nullptr);
    vkCmdBindDescriptorSets(commands_, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.layout(), 0, 1, &set,
                            0, nullptr);
  }
  if (!push.empty()) {
    vkCmdPushConstants(commands_, kernel.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                       uint32_t(push.size()), push.data());
  }
}

void CommandList::dispatch(const Kernel& kernel, const std::vector<const Buffer*>& buffers,
                           std::span<const std::byte> push, uint32_t groupsX, uint32_t groupsY,
                           uint32_t groupsZ) {
  const uint32_t groups[3] = {groupsX, groupsY, groupsZ};
  for (int axis = 0; axis < 3; ++axis) {
    const uint32_t limit = ctx_.limits().maxComputeWorkGroupCount[axis];
    if (groups[axis] > limit) {
      throw std::invalid_argument("kernel '" + kernel.name() + "': " +
                                  std::to_string(groups[axis]) + " workgroups along " +
                                  "xyz"[axis] + " exceed the device's limit of " +
                                  std::to_string(limit));
    }
  }
  bind(kernel, buffers, push);
  vkCmdDispatch(commands_, groupsX, groupsY, groupsZ);
}

void CommandList::dispatchIndirect(const Kernel& kernel, const std::vector<const Buffer*>& buffers,
                                   std::span<const std::byte> push, const Buffer& args,
                                   VkDeviceSize offset) {
  if (!args.indirectArgs()) {
    throw std::invalid_argument("kernel '" + kernel.name() + "': buffer '" + args.name() +
                                "' was not created with BufferUsage::StorageAndIndirectArgs");
  }
  if (offset % 4 != 0 || offset > args.size() || args.size() - offset < 3 * sizeof(uint32_t)) {
    throw std::invalid_argument("kernel '" + kernel.name() + "': no dispatch arguments at offset " +
                                std::to_string(offset) + " of buffer '" + args.name() + "'");
  }
  bind(kernel, buffers, push);
  vkCmdDispatchIndirect(commands_, args.handle(), offset);
}

void CommandList::barrier() {
  memoryBarrier(commands_, kWritingStages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                    VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                    VK_ACCESS_TRANSFER_WRITE_BIT);
}

void CommandList::fill(const Buffer& buffer, uint32_t value) {
  vkCmdFillBuffer(commands_, buffer.handle(), 0, VK_WHOLE_SIZE, value);
}

void CommandList::copy(const Buffer& src, const Buffer& dst, VkDeviceSize bytes,
                       VkDeviceSize srcOffset, VkDeviceSize dstOffset) {
  if (srcOffset > src.size() || bytes > src.size() - srcOffset || dstOffset > dst.size() ||
      bytes > dst.size() - dstOffset) {
    throw std::out_of_range("copy of " + std::to_string(bytes) + " bytes from '" + src.name() +
                            "' (offset " + std::to_string(srcOffset) + ") to '" + dst.name() +
                            "' (offset " + std::to_string(dstOffset) + ") overruns a buffer");
  }
  if (bytes == 0) return;  // Vulkan forbids empty copy regions
  const VkBufferCopy region{srcOffset, dstOffset, bytes};
  vkCmdCopyBuffer(commands_, src.handle(), dst.handle(), 1, &region);
}

void CommandList::timestamp(std::string label) {
  if (!ctx_.hasTimestamps()) return;
  const uint32_t query = uint32_t(stageLabels_.size()) + 1;  // query 0 is the start
  if (query >= kMaxTimestamps) {
    throw std::length_error("more than " + std::to_string(kMaxTimestamps - 1) +
                            " timestamps in one run");
  }
  vkCmdWriteTimestamp(commands_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, timestamps_.get(), query);
  stageLabels_.push_back(std::move(label));
}

StageTimings CommandList::submit(std::chrono::milliseconds timeout) {
  // Makes the results visible to download() once the fence has signalled.
  memoryBarrier(commands_, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  check(vkEndCommandBuffer(commands_), "vkEndCommandBuffer");

  VkFenceCreateInfo fenceInfo{};
  fenceInfo.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  VkFence fence = VK_NULL_HANDLE;
  check(vkCreateFence(ctx_.device(), &fenceInfo, nullptr, &fence), "vkCreateFence");
  const DeviceHandle<VkFence, vkDestroyFence> fenceOwner(ctx_, fence);

  VkSubmitInfo submitInfo{};
  submitInfo.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submitInfo.commandBufferCount = 1;
  submitInfo.pCommandBuffers = &commands_;
  const char* call = "vkQueueSubmit";
  VkResult result = ctx_.injectedSubmitResult();
  if (result == VK_SUCCESS) result = vkQueueSubmit(ctx_.queue(), 1, &submitInfo, fence);
  const bool submitted = result == VK_SUCCESS;
  if (submitted) {
    call = "vkWaitForFences";
    const auto nanoseconds = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout);
    result = vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, uint64_t(nanoseconds.count()));
  }
  if (result == VK_TIMEOUT || result == VK_ERROR_DEVICE_LOST) {
    ctx_.broken_ = true;
    // Submitted for real (not an injected fault): the device may still be running it.
    if (submitted) ctx_.abandonedFences_.push_back(fence);
    if (result == VK_TIMEOUT) {
      throw VulkanError("GPU work did not finish within " + std::to_string(timeout.count()) +
                        " ms (vkWaitForFences: VK_TIMEOUT); the device is left unusable");
    }
    throw VulkanError("the Vulkan device was lost (VK_ERROR_DEVICE_LOST) while running work");
  }
  check(result, call);

  StageTimings timings;
  if (stageLabels_.empty()) return timings;
  std::vector<uint64_t> ticks(stageLabels_.size() + 1);
  check(vkGetQueryPoolResults(ctx_.device(), timestamps_.get(), 0, uint32_t(ticks.size()),
                              ticks.size() * sizeof(uint64_t), ticks.data(), sizeof(uint64_t),
                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
        "vkGetQueryPoolResults");
  // Counters narrower than 64 bits wrap; masking the difference undoes one wrap.
  const uint32_t bits = ctx_.timestampValidBits();
  const uint64_t mask = bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1;
  const double millisecondsPerTick = double(ctx_.limits().timestampPeriod) * 1e-6;
  for (size_t i = 0; i < stageLabels_.size(); ++i) {
    const uint64_t elapsed = (ticks[i + 1] - ticks[i]) & mask;
    timings.emplace_back(std::move(stageLabels_[i]), double(elapsed) * millisecondsPerTick);
  }
  return timings;
}

}  // namespace hairvk::vk
