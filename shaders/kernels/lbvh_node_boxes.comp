#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH pass 5b (shaders/geometry/bvh_build.glsl): boxes bottom-up, one dispatch per
// level from the deepest to the root, over the level's nodes as
// lbvh_node_levels.comp listed them. A node's internal children are one
// level deeper, so their boxes were written by the previous dispatch and the
// barrier between dispatches makes them visible: no in-shader fences, and
// the same code on every device. Leaf children name references until
// here; each is written as BVH_LEAF_BIT | its reference's segment, the
// name the collapse and the traversal read.
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#include "kernels/bvh_kernel_buffers.glsl"

MODEL_ARRAY(BOXES_REFERENCE_BOXES_BINDING, readonly, ReferenceBoxRecord, referenceBoxes)
layout(std430, binding = BOXES_REFERENCE_SEGMENTS_BINDING) readonly buffer ReferenceSegments {
  uint referenceSegments[];
};
MODEL_ARRAY(BOXES_BINARY_NODES_BINDING, , BvhBinaryNodeRecord, nodes)
layout(std430, binding = BOXES_LEVELS_BINDING) readonly buffer Levels { BvhLevelRecord levels[]; };
layout(std430, binding = BOXES_LEVEL_NODES_BINDING) readonly buffer LevelNodes { uint levelNodes[]; };
layout(push_constant) uniform Push { uint level; };

// The box of a child as its parent stores it.
Aabb childBox(uint child) {
  Aabb box;
  if ((child & BVH_LEAF_BIT) != 0u) {
    box.lo = referenceBoxes.at[child & ~BVH_LEAF_BIT].lo.xyz;
    box.hi = referenceBoxes.at[child & ~BVH_LEAF_BIT].hi.xyz;
    return box;
  }
  Aabb second;
  box.lo = nodes.at[child].lo0;
  box.hi = nodes.at[child].hi0;
  second.lo = nodes.at[child].lo1;
  second.hi = nodes.at[child].hi1;
  return aabbUnion(box, second);
}

// The child as the traversal names it: a leaf by its reference's segment.
uint namedChild(uint child) {
  return (child & BVH_LEAF_BIT) != 0u ? BVH_LEAF_BIT | referenceSegments[child & ~BVH_LEAF_BIT] : child;
}

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= levels[level].nodeCount) {
    return;
  }
  uint node = levelNodes[levels[level].firstSlot + index];
  uint child0 = nodes.at[node].child0;
  uint child1 = nodes.at[node].child1;
  Aabb box0 = childBox(child0);
  Aabb box1 = childBox(child1);
  nodes.at[node].child0 = namedChild(child0);
  nodes.at[node].child1 = namedChild(child1);
  nodes.at[node].lo0 = box0.lo;
  nodes.at[node].hi0 = box0.hi;
  nodes.at[node].lo1 = box1.lo;
  nodes.at[node].hi1 = box1.hi;
}
