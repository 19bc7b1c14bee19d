#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH pass 6c (shaders/geometry/bvh_build.glsl): writes each wide node, one
// invocation per binary node. wideIndex is the exclusive scan of the marks
// of pass 6a over the binary nodes plus one: node n is a wide node iff
// wideIndex[n + 1] > wideIndex[n], and then wide node wideIndex[n].
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#define BVH_BINARY_NODES_BINDING WIDE_BINARY_NODES_BINDING
#include "kernels/bvh_kernel_buffers.glsl"

layout(std430, binding = WIDE_WIDE_INDEX_BINDING) readonly buffer WideIndex { uint wideIndex[]; };
MODEL_ARRAY(WIDE_NODES_BINDING, writeonly, BvhNodeRecord, wideNodes)
layout(push_constant) uniform Push { uint binaryNodeCount; };

void main() {
  uint node = gl_GlobalInvocationID.x;
  if (node >= binaryNodeCount || wideIndex[node + 1u] == wideIndex[node]) {
    return;
  }
  BinaryBvhView view;
  view.nodeCount = binaryNodeCount;
  BvhWideChildren children = bvhWideChildren(view, node);
  for (uint slot = 0u; slot < children.count; ++slot) {
    if ((children.child[slot] & BVH_LEAF_BIT) == 0u) {
      children.child[slot] = wideIndex[children.child[slot]];
    }
  }
  wideNodes.at[wideIndex[node]] = bvhNodeRecordFrom(bvhEncodeWideNode(children));
}
