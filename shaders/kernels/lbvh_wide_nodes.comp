#version 450
#extension GL_GOOGLE_include_directive : require
// LBVH pass 6c (shaders/geometry/bvh_build.glsl): writes each wide node, one
// invocation per binary node. wideIndex is the exclusive scan of the marks
// of pass 6a over the binary nodes plus one: node n is a wide node iff
// wideIndex[n + 1] > wideIndex[n], and then wide node wideIndex[n].
layout(local_size_x_id = 0) in;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#define BVH_BINARY_NODES_BINDING 0
#include "kernels/bvh_kernel_buffers.glsl"

layout(std430, binding = 1) readonly buffer WideIndex { uint wideIndex[]; };
MODEL_ARRAY(2, writeonly, BvhNodeRecord, wideNodes)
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
