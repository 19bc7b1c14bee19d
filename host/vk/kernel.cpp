#include "vk/kernel.h"

#include <algorithm>
#include <stdexcept>

#include "vk/loader.h"

namespace hairvk::vk {

uint32_t groupCountFor(uint32_t items, uint32_t localSize) {
  if (localSize == 0) throw std::invalid_argument("groupCountFor: localSize is 0");
  return items / localSize + (items % localSize != 0);
}

const char* modelReadsName(ModelReads reads) { return reads == ModelReads::Texel ? "texel" : "storage"; }

std::string kernelVariant(std::string_view stem, ModelArrays arrays, ModelReads reads) {
  if (arrays == ModelArrays::ByAddress && reads == ModelReads::Texel) {
    throw std::invalid_argument("kernel '" + std::string(stem) +
                                "': no variant reads model arrays both by address and as texels");
  }
  if (reads == ModelReads::Texel) return std::string(stem) + "__model_reads_texel";
  return std::string(stem) + (arrays == ModelArrays::ByAddress ? "__model_arrays_by_address" : "");
}

bool Kernel::texelBinding(uint32_t binding) const {
  return std::find(texelBindings_.begin(), texelBindings_.end(), binding) != texelBindings_.end();
}

Kernel::Kernel(Context& ctx, std::string name, std::span<const uint32_t> spirv,
               uint32_t bufferCount, uint32_t pushConstantBytes,
               const Specialization& specialization, ModelArrays arrays, std::vector<uint32_t> texelBindings)
    : name_(std::move(name)), bufferCount_(bufferCount), pushConstantBytes_(pushConstantBytes),
      modelArrays_(arrays), texelBindings_(std::move(texelBindings)) {
  if (spirv.empty()) throw std::invalid_argument("kernel '" + name_ + "': no SPIR-V");
  if (pushConstantBytes % 4 != 0 || pushConstantBytes > 128) {
    throw std::invalid_argument("kernel '" + name_ + "': " + std::to_string(pushConstantBytes) +
                                " bytes of push constants; need a multiple of 4, at most 128");
  }
  for (uint32_t binding : texelBindings_) {
    if (binding >= bufferCount) {
      throw std::invalid_argument("kernel '" + name_ + "': texel binding " + std::to_string(binding) +
                                  " is past its " + std::to_string(bufferCount) + " bindings");
    }
  }
  const VkDevice device = ctx.device();

  std::vector<VkDescriptorSetLayoutBinding> bindings(bufferCount);
  for (uint32_t i = 0; i < bufferCount; ++i) {
    const VkDescriptorType type =
        texelBinding(i) ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    bindings[i] = {i, type, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  }
  VkDescriptorSetLayoutCreateInfo setInfo{};
  setInfo.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  setInfo.bindingCount = bufferCount;
  setInfo.pBindings = bindings.data();
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  check(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &setLayout),
        "vkCreateDescriptorSetLayout", name_);
  setLayout_ = {ctx, setLayout};

  const VkPushConstantRange pushRange{VK_SHADER_STAGE_COMPUTE_BIT, 0, pushConstantBytes};
  VkPipelineLayoutCreateInfo layoutInfo{};
  layoutInfo.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &setLayout;
  layoutInfo.pushConstantRangeCount = pushConstantBytes ? 1 : 0;
  layoutInfo.pPushConstantRanges = &pushRange;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &layout), "vkCreatePipelineLayout",
        name_);
  layout_ = {ctx, layout};

  VkShaderModuleCreateInfo moduleInfo{};
  moduleInfo.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  moduleInfo.codeSize = spirv.size_bytes();
  moduleInfo.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device, &moduleInfo, nullptr, &module), "vkCreateShaderModule", name_);
  const DeviceHandle<VkShaderModule, vkDestroyShaderModule> moduleOwner(ctx, module);

  std::vector<VkSpecializationMapEntry> entries;
  std::vector<uint32_t> values;
  for (const auto& [id, value] : specialization) {
    entries.push_back({id, uint32_t(values.size() * sizeof(uint32_t)), sizeof(uint32_t)});
    values.push_back(value);
  }
  const VkSpecializationInfo specializationInfo{uint32_t(entries.size()), entries.data(),
                                                values.size() * sizeof(uint32_t), values.data()};

  VkComputePipelineCreateInfo pipelineInfo{};
  pipelineInfo.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  pipelineInfo.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipelineInfo.stage.module = module;
  pipelineInfo.stage.pName = "main";
  pipelineInfo.stage.pSpecializationInfo = &specializationInfo;
  pipelineInfo.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vkCreateComputePipelines(device, ctx.pipelineCache(), 1, &pipelineInfo, nullptr, &pipeline),
        "vkCreateComputePipelines", name_);
  pipeline_ = {ctx, pipeline};
  ctx.setObjectName(VK_OBJECT_TYPE_PIPELINE, uint64_t(pipeline), name_);
}

std::vector<const Buffer*> buffersAtBindings(uint32_t bindingCount,
                                             std::initializer_list<std::pair<uint32_t, const Buffer*>> bound) {
  std::vector<const Buffer*> buffers(bindingCount, nullptr);
  for (const auto& [binding, buffer] : bound) {
    if (binding >= bindingCount || buffers[binding] || !buffer)
      throw std::logic_error("buffersAtBindings: binding " + std::to_string(binding) + " of " +
                             std::to_string(bindingCount) + " out of range, given twice or without a buffer");
    buffers[binding] = buffer;
  }
  for (uint32_t binding = 0; binding < bindingCount; ++binding)
    if (!buffers[binding])
      throw std::logic_error("buffersAtBindings: binding " + std::to_string(binding) + " has no buffer");
  return buffers;
}

}  // namespace hairvk::vk
