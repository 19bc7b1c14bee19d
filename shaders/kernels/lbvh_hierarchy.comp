#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH pass 4 (shaders/geometry/bvh_build.glsl): the children of each internal node
// (karrasInternalNode over the sorted keys), with leaves renamed from sorted
// positions to reference indices (lbvh_node_boxes.comp names their
// segments), and every internal child's parent link.
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#include "kernels/bvh_kernel_buffers.glsl"

layout(std430, binding = HIERARCHY_KEYS_BINDING) readonly buffer SortedKeys { uint sortedKeys[]; };
layout(std430, binding = HIERARCHY_REFERENCES_BINDING) readonly buffer SortedReferences { uint sortedReferences[]; };
MODEL_ARRAY(HIERARCHY_BINARY_NODES_BINDING, , BvhBinaryNodeRecord, nodes)
layout(push_constant) uniform Push { uint referenceCount; };

uint sortedKeyAt(SortedKeysView keys, uint index) {
  return sortedKeys[index];
}

// The child as the tree stores it; an internal child records `node` as
// its parent.
uint linkChild(uint child, uint node) {
  if ((child & BVH_LEAF_BIT) == 0u) {
    nodes.at[child].parent = node;
    return child;
  }
  return BVH_LEAF_BIT | sortedReferences[child & ~BVH_LEAF_BIT];
}

void main() {
  uint node = gl_GlobalInvocationID.x;
  if (node + 1u >= referenceCount) {
    return;
  }
  SortedKeysView keys;
  keys.count = referenceCount;
  KarrasNode karras = karrasInternalNode(keys, node);
  nodes.at[node].child0 = linkChild(karras.child[0], node);
  nodes.at[node].child1 = linkChild(karras.child[1], node);
  if (node == 0u) {
    nodes.at[0].parent = BVH_NO_PARENT;
  }
}
