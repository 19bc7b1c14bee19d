// Compute pipelines.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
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

// How a kernel reaches the model arrays (shaders/kernels/model_arrays.glsl): through
// descriptors of the buffers, or, in its variant built with
// MODEL_ARRAYS_BY_ADDRESS, through their device addresses
// (vk::BufferUsage::Addressed buffers).
enum class ModelArrays { Bound, ByAddress };

// The embedded kernel built for `arrays`: `stem`, or its
// MODEL_ARRAYS_BY_ADDRESS variant (cmake/Shaders.cmake names it).
std::string kernelVariant(std::string_view stem, ModelArrays arrays);

// A compute pipeline whose storage buffers are set 0, bindings
// 0..bufferCount-1, with pushConstantBytes (a multiple of 4, at most 128) of
// push constants.
class Kernel {
 public:
  // `arrays`: how the SPIR-V reads model arrays; CommandList::bind binds
  // Addressed buffers only to a ModelArrays::ByAddress kernel.
  Kernel(Context& ctx, std::string name, std::span<const uint32_t> spirv, uint32_t bufferCount,
         uint32_t pushConstantBytes = 0, const Specialization& specialization = {},
         ModelArrays arrays = ModelArrays::Bound);

  const std::string& name() const { return name_; }
  uint32_t bufferCount() const { return bufferCount_; }
  uint32_t pushConstantBytes() const { return pushConstantBytes_; }
  ModelArrays modelArrays() const { return modelArrays_; }
  VkPipeline pipeline() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  VkDescriptorSetLayout setLayout() const { return setLayout_.get(); }

 private:
  std::string name_;
  uint32_t bufferCount_;
  uint32_t pushConstantBytes_;
  ModelArrays modelArrays_;
  DeviceHandle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout> setLayout_;
  DeviceHandle<VkPipelineLayout, vkDestroyPipelineLayout> layout_;
  DeviceHandle<VkPipeline, vkDestroyPipeline> pipeline_;
};

}  // namespace hairvk::vk
