// What the LBVH build's kernels (lbvh_*.comp) and their host
// (host/geometry/gpu_lbvh.cpp) agree on, declared once in the shared GLSL
// subset that both compile: specialization-constant ids and each kernel's
// bindings (its buffers, in the order the host binds them). The records
// they read and write are geometry/bvh_records.glsl's.
#ifndef LBVH_KERNEL_RECORDS_GLSL
#define LBVH_KERNEL_RECORDS_GLSL

// The passes over segments and nodes.
const uint LBVH_LOCAL_SIZE_ID = 0u;
const uint LBVH_CURVE_MODE_ID = 1u;  // lbvh_segment_pieces, lbvh_segment_bounds: BVH_CURVE_LINEAR / BVH_CURVE_CUBIC
// lbvh_segment_pieces: the most leaves a segment is split into (a power of
// two; 1 builds the unsplit LBVH).
const uint LBVH_MAX_LEAF_PIECES_ID = 2u;
// The radix sort's histogram and scatter (their workgroup is RADIX_BUCKETS).
const uint RADIX_ITEMS_PER_INVOCATION_ID = 0u;

// lbvh_segment_pieces
const uint PIECES_POINTS_BINDING = 0u;
const uint PIECES_FIRST_POINTS_BINDING = 1u;
const uint PIECES_FIRST_REFERENCES_BINDING = 2u;  // each segment's piece count, scanned in place after
const uint PIECES_BINDING_COUNT = 3u;
// lbvh_segment_bounds (its invocations are segments, its outputs references)
const uint BOUNDS_POINTS_BINDING = 0u;
const uint BOUNDS_FIRST_POINTS_BINDING = 1u;
const uint BOUNDS_FIRST_REFERENCES_BINDING = 2u;
const uint BOUNDS_REFERENCE_BOXES_BINDING = 3u;
const uint BOUNDS_REFERENCE_SEGMENTS_BINDING = 4u;
const uint BOUNDS_CENTROID_BOUNDS_BINDING = 5u;
const uint BOUNDS_BINDING_COUNT = 6u;
// lbvh_morton_codes (over references)
const uint MORTON_REFERENCE_BOXES_BINDING = 0u;
const uint MORTON_CENTROID_BOUNDS_BINDING = 1u;
const uint MORTON_KEYS_BINDING = 2u;
const uint MORTON_REFERENCES_BINDING = 3u;
const uint MORTON_BINDING_COUNT = 4u;
// lbvh_radix_histogram
const uint HISTOGRAM_KEYS_BINDING = 0u;
const uint HISTOGRAM_DIGIT_COUNTS_BINDING = 1u;
const uint HISTOGRAM_BINDING_COUNT = 2u;
// lbvh_radix_scan (also the wide-node marks' scan)
const uint SCAN_VALUES_BINDING = 0u;
const uint SCAN_BINDING_COUNT = 1u;
// lbvh_radix_scatter
const uint SCATTER_KEYS_IN_BINDING = 0u;
const uint SCATTER_VALUES_IN_BINDING = 1u;
const uint SCATTER_DIGIT_OFFSETS_BINDING = 2u;
const uint SCATTER_KEYS_OUT_BINDING = 3u;
const uint SCATTER_VALUES_OUT_BINDING = 4u;
const uint SCATTER_BINDING_COUNT = 5u;
// lbvh_hierarchy (over references)
const uint HIERARCHY_KEYS_BINDING = 0u;
const uint HIERARCHY_REFERENCES_BINDING = 1u;
const uint HIERARCHY_BINARY_NODES_BINDING = 2u;
const uint HIERARCHY_BINDING_COUNT = 3u;
// lbvh_node_levels
const uint LEVELS_BINARY_NODES_BINDING = 0u;
const uint LEVELS_LEVELS_BINDING = 1u;
const uint LEVELS_LEVEL_NODES_BINDING = 2u;
const uint LEVELS_BINDING_COUNT = 3u;
// lbvh_node_boxes
const uint BOXES_REFERENCE_BOXES_BINDING = 0u;
const uint BOXES_BINARY_NODES_BINDING = 1u;
const uint BOXES_LEVELS_BINDING = 2u;
const uint BOXES_LEVEL_NODES_BINDING = 3u;
const uint BOXES_REFERENCE_SEGMENTS_BINDING = 4u;
const uint BOXES_BINDING_COUNT = 5u;
// lbvh_wide_marks
const uint MARKS_BINARY_NODES_BINDING = 0u;
const uint MARKS_LEVELS_BINDING = 1u;
const uint MARKS_LEVEL_NODES_BINDING = 2u;
const uint MARKS_WIDE_INDEX_BINDING = 3u;
const uint MARKS_BINDING_COUNT = 4u;
// lbvh_wide_nodes
const uint WIDE_BINARY_NODES_BINDING = 0u;
const uint WIDE_WIDE_INDEX_BINDING = 1u;
const uint WIDE_NODES_BINDING = 2u;
const uint WIDE_BINDING_COUNT = 3u;

#endif
