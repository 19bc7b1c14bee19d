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

#endif
