// Compute pipelines.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "vk/handle.h"

namespace hairvk::vk {

// {constant_id, value} pairs. Values are 32 bits: a bool is 0 or 1, a float
// is bit-cast (std::bit_cast<uint32_t>(0.5f)). A kernel that declares
// layout(local_size_x_id = 0) takes its workgroup size from constant 0.
using Specialization = std::vector<std::pair<uint32_t, uint32_t>>;

// Workgroups needed to cover `items` with `localSize` invocations each.
uint32_t groupCountFor(uint32_t items, uint32_t localSize);

// A compute pipeline whose storage buffers are set 0, bindings
// 0..bufferCount-1, with pushConstantBytes (a multiple of 4, at most 128) of
// push constants.
class Kernel {
 public:
  Kernel(Context& ctx, std::string name, std::span<const uint32_t> spirv, uint32_t bufferCount,
         uint32_t pushConstantBytes = 0, const Specialization& specialization = {});

  const std::string& name() const { return name_; }
  uint32_t bufferCount() const { return bufferCount_; }
  uint32_t pushConstantBytes() const { return pushConstantBytes_; }
  VkPipeline pipeline() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  VkDescriptorSetLayout setLayout() const { return setLayout_.get(); }

 private:
  std::string name_;
  uint32_t bufferCount_;
  uint32_t pushConstantBytes_;
  DeviceHandle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout> setLayout_;
  DeviceHandle<VkPipelineLayout, vkDestroyPipelineLayout> layout_;
  DeviceHandle<VkPipeline, vkDestroyPipeline> pipeline_;
};

}  // namespace hairvk::vk
