// The BVH's records as the GPU stores them (std430): declared once here, in
// the shared GLSL subset. The BVH kernels bind arrays of them
// (kernels/bvh_kernel_buffers.glsl); host/math/bvh_records.h compiles this
// file as C++ and checks that the C++ layout is the std430 one (vec3s start
// at multiples of 16 bytes). The node layouts are bvh_node.glsl's.
#ifndef BVH_RECORDS_GLSL
#define BVH_RECORDS_GLSL

// The build's binary node, 64 bytes. child* carry BVH_LEAF_BIT for a segment.
struct BvhBinaryNodeRecord {
  vec3 lo0;
  uint child0;
  vec3 hi0;
  uint child1;
  vec3 lo1;
  uint parent;  // BVH_NO_PARENT for the root
  vec3 hi1;
  uint reserved;  // keeps the record 64 bytes
};

// The traversal's wide node with quantised child boxes, 64 bytes.
struct BvhNodeRecord {
  vec3 origin;
  uint scaleExponents;
  uvec3 quantLo;
  uint reserved0;
  uvec3 quantHi;
  uint reserved1;
  uvec4 child;  // BVH_LEAF_BIT | segment, a node, or BVH_NO_CHILD
};

// A reference's box between the build's passes (its segment's, or with
// split references one piece's, bvhPieceBounds); w unused.
struct ReferenceBoxRecord {
  vec4 lo;
  vec4 hi;
};

// One depth of the tree's internal nodes for the bottom-up box pass
// (lbvh_node_levels.comp): the vkCmdDispatchIndirect group counts over the
// level's nodes, then which nodes, levelNodes[firstSlot .. firstSlot +
// nodeCount - 1].
struct BvhLevelRecord {
  uint groupsX;
  uint groupsY;
  uint groupsZ;
  uint nodeCount;
  uint firstSlot;
};

#endif
