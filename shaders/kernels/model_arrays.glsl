// The model-sized arrays of records: the BVH's wide nodes and points, the
// build's binary nodes and segment boxes. They are the first buffers to
// outgrow maxStorageBufferRange (128 MiB on lavapipe, where the binary nodes
// reach it at about 2.1M segments), so the kernels that read them are built
// twice (cmake/Shaders.cmake, kernel.comp+MODEL_ARRAYS_BY_ADDRESS):
//   - as written: each array is a storage buffer descriptor;
//   - with MODEL_ARRAYS_BY_ADDRESS: the binding holds the array's buffer
//     device address instead (GL_EXT_buffer_reference), so the array is
//     bounded by maxMemoryAllocationSize and the heap only.
// The host takes the second only for a model that needs it
// (vk::ModelArrays, host/vk/kernel.h): on lavapipe the address build
// traces about 30% fewer rays a second and builds a quarter slower
// (`hairvk bench trace --model-arrays bound|address`, docs/renderer.md).
// Both read the same: MODEL_ARRAY(binding, qualifier, Element, name) at
// global scope, then name.at[i]. Arrays of uints (indices, keys) stay
// descriptors: at 4 bytes an element they reach the limit only at 33.5M
// segments, past the build's other limits.
#ifndef MODEL_ARRAYS_GLSL
#define MODEL_ARRAYS_GLSL

#ifdef MODEL_ARRAYS_BY_ADDRESS
#extension GL_EXT_buffer_reference : require
#define MODEL_ARRAY(bindingIndex, qualifier, Element, name)                                      \
  layout(buffer_reference, std430, buffer_reference_align = 16) qualifier buffer name##Elements { \
    Element at[];                                                                                \
  };                                                                                             \
  layout(std430, binding = bindingIndex) readonly buffer name##Address { name##Elements name; };
#else
#define MODEL_ARRAY(bindingIndex, qualifier, Element, name) \
  layout(std430, binding = bindingIndex) qualifier buffer name##Elements { Element at[]; } name;
#endif

// Arrays of uvec4 words that traversals read inside their loop (the wide
// nodes): MODEL_WORD_ARRAY(binding, name) at global scope, then name(i).
// llvmpipe compiles a storage-buffer load there as a loop over the SIMD
// lanes with a branch and a bounds check per lane and component, but a
// texel fetch as vector loads and a transpose (docs/performance.md). So the
// traversal kernels are also built with MODEL_READS_TEXEL
// (kernel.comp+MODEL_READS_TEXEL), which reads these arrays as uniform
// texel buffers of RGBA32UI texels; the host picks that build per device
// (vk::ModelReads, host/geometry/gpu_lbvh.h lbvhModelReads). Texel buffers
// would lift the storage-buffer range too (maxTexelBufferElements texels),
// but the build still writes the arrays as storage buffers, so this build
// takes bound arrays.
#ifdef MODEL_READS_TEXEL
#ifdef MODEL_ARRAYS_BY_ADDRESS
#error "MODEL_READS_TEXEL reads bound model arrays; no variant combines it with MODEL_ARRAYS_BY_ADDRESS"
#endif
#define MODEL_WORD_ARRAY(bindingIndex, name)                         \
  layout(binding = bindingIndex) uniform usamplerBuffer name##Texels; \
  uvec4 name(uint index) { return texelFetch(name##Texels, int(index)); }
#else
#define MODEL_WORD_ARRAY(bindingIndex, name)             \
  MODEL_ARRAY(bindingIndex, readonly, uvec4, name##Words) \
  uvec4 name(uint index) { return name##Words.at[index]; }
#endif

#endif
