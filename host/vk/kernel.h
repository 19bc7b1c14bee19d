// Compute pipelines.
#pragma once

#include <cstdint>
#include <initializer_list>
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

// How a traversal kernel reads the model arrays it loads inside its loop
// (shaders/model_arrays.glsl MODEL_WORD_ARRAY): as storage buffers, or, in
// its variant built with MODEL_READS_TEXEL, as uniform texel buffers of
// RGBA32UI texels (vk::BufferUsage::StorageAndTexel buffers), which
// llvmpipe loads without a loop over the lanes. Texel reads need
// ModelArrays::Bound (no variant combines the two).
enum class ModelReads { Storage, Texel };

const char* modelReadsName(ModelReads reads);  // "storage" or "texel"

// The embedded kernel built for `arrays` and `reads`: `stem`, its
// MODEL_ARRAYS_BY_ADDRESS or its MODEL_READS_TEXEL variant
// (cmake/Shaders.cmake names them). std::invalid_argument for ByAddress
// with Texel.
std::string kernelVariant(std::string_view stem, ModelArrays arrays, ModelReads reads = ModelReads::Storage);

// A compute pipeline whose buffers are set 0, bindings 0..bufferCount-1,
// with pushConstantBytes (a multiple of 4, at most 128) of push constants.
// Each binding is a storage buffer, except those in texelBindings, which are
// uniform texel buffers (the buffer's Buffer::texelView()).
class Kernel {
 public:
  // `arrays`: how the SPIR-V reads model arrays; CommandList::bind binds
  // Addressed buffers only to a ModelArrays::ByAddress kernel.
  Kernel(Context& ctx, std::string name, std::span<const uint32_t> spirv, uint32_t bufferCount,
         uint32_t pushConstantBytes = 0, const Specialization& specialization = {},
         ModelArrays arrays = ModelArrays::Bound, std::vector<uint32_t> texelBindings = {});

  const std::string& name() const { return name_; }
  uint32_t bufferCount() const { return bufferCount_; }
  uint32_t pushConstantBytes() const { return pushConstantBytes_; }
  ModelArrays modelArrays() const { return modelArrays_; }
  bool texelBinding(uint32_t binding) const;
  VkPipeline pipeline() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  VkDescriptorSetLayout setLayout() const { return setLayout_.get(); }

 private:
  std::string name_;
  uint32_t bufferCount_;
  uint32_t pushConstantBytes_;
  ModelArrays modelArrays_;
  std::vector<uint32_t> texelBindings_;
  DeviceHandle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout> setLayout_;
  DeviceHandle<VkPipelineLayout, vkDestroyPipelineLayout> layout_;
  DeviceHandle<VkPipeline, vkDestroyPipeline> pipeline_;
};

class Buffer;
// A dispatch's buffers in binding order, each placed at the binding the
// kernel's records name (shaders/kernels/*_records.glsl); throws
// std::logic_error for a binding out of range, given twice or left out.
std::vector<const Buffer*> buffersAtBindings(uint32_t bindingCount,
                                             std::initializer_list<std::pair<uint32_t, const Buffer*>> bound);

}  // namespace hairvk::vk
