# Hair geometry: strands, generators, cubic curves, the LBVH build and traversal.
# Paths are relative to the project root.
set(HAIRVK_GEOMETRY_SOURCES
  host/geometry/hair_model.cpp
  host/geometry/generators.cpp
  host/geometry/groom.cpp
  host/geometry/lbvh.cpp
  host/geometry/sah_bvh.cpp
  host/geometry/cubic_curves.cpp
  host/geometry/gpu_lbvh.cpp
  host/geometry/trace.cpp
  host/geometry/traversal_counts.cpp
)
# Kernels that read model arrays (shaders/kernels/model_arrays.glsl), each also
# built to read them by address.
set(HAIRVK_MODEL_ARRAY_GEOMETRY_KERNELS
  shaders/kernels/lbvh_segment_pieces.comp
  shaders/kernels/lbvh_segment_bounds.comp
  shaders/kernels/lbvh_morton_codes.comp
  shaders/kernels/lbvh_hierarchy.comp
  shaders/kernels/lbvh_node_levels.comp
  shaders/kernels/lbvh_node_boxes.comp
  shaders/kernels/lbvh_wide_marks.comp
  shaders/kernels/lbvh_wide_nodes.comp
  shaders/kernels/trace_rays.comp
)
set(HAIRVK_GEOMETRY_KERNELS
  shaders/kernels/lbvh_radix_histogram.comp
  shaders/kernels/lbvh_radix_scan.comp
  shaders/kernels/lbvh_radix_scatter.comp
  ${HAIRVK_MODEL_ARRAY_GEOMETRY_KERNELS}
)
list(TRANSFORM HAIRVK_MODEL_ARRAY_GEOMETRY_KERNELS APPEND "+MODEL_ARRAYS_BY_ADDRESS")
list(APPEND HAIRVK_GEOMETRY_KERNELS ${HAIRVK_MODEL_ARRAY_GEOMETRY_KERNELS})
# The traversal also built to read nodes as texels (vk::ModelReads).
list(APPEND HAIRVK_GEOMETRY_KERNELS shaders/kernels/trace_rays.comp+MODEL_READS_TEXEL)
