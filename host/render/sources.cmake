# The renderer: the render scene built from a scene file, the shared path
# tracer's C++ build, the CPU reference renderer, the GPU wavefront renderer
# and its kernels, the measurements bench render and tradeoff share, and
# Blender Cycles run beside them.
set(HAIRVK_RENDER_SOURCES
  host/render/render_scene.cpp
  host/render/host_memory_plan.cpp
  host/render/film.cpp
  host/render/render_merge.cpp
  host/render/cpu_renderer.cpp
  host/render/gpu_renderer.cpp
  host/render/render_measure.cpp
  host/render/render_metadata.cpp
  host/render/cycles_peer.cpp
)
set(HAIRVK_RENDER_KERNELS
  shaders/kernels/render_generate.comp
  shaders/kernels/render_extend.comp
  shaders/kernels/render_shade.comp
  shaders/kernels/render_connect.comp
  shaders/kernels/render_accumulate.comp
)
# Each also built to read the model arrays by address (shaders/kernels/model_arrays.glsl).
set(HAIRVK_RENDER_KERNELS_BY_ADDRESS ${HAIRVK_RENDER_KERNELS})
list(TRANSFORM HAIRVK_RENDER_KERNELS_BY_ADDRESS APPEND "+MODEL_ARRAYS_BY_ADDRESS")
list(APPEND HAIRVK_RENDER_KERNELS ${HAIRVK_RENDER_KERNELS_BY_ADDRESS})
# The two that traverse the hair BVH also built to read its nodes as texels
# (vk::ModelReads).
list(APPEND HAIRVK_RENDER_KERNELS shaders/kernels/render_extend.comp+MODEL_READS_TEXEL
  shaders/kernels/render_connect.comp+MODEL_READS_TEXEL)
