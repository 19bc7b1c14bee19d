#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH pass 6a (shaders/geometry/bvh_build.glsl): marks the binary nodes that
// become wide nodes, one dispatch per level from the root down, over the
// level's nodes as lbvh_node_levels.comp listed them. A marked node's
// internal wide children lie deeper, so they are marked before their level
// is dispatched; the barriers between dispatches order the writes.
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#define BVH_BINARY_NODES_BINDING MARKS_BINARY_NODES_BINDING
#include "kernels/bvh_kernel_buffers.glsl"

layout(std430, binding = MARKS_LEVELS_BINDING) readonly buffer Levels { BvhLevelRecord levels[]; };
layout(std430, binding = MARKS_LEVEL_NODES_BINDING) readonly buffer LevelNodes { uint levelNodes[]; };
// 1 for a wide node, by binary node; 0 before the pass.
layout(std430, binding = MARKS_WIDE_INDEX_BINDING) buffer WideMarks { uint wideMarks[]; };
layout(push_constant) uniform Push { uint level; };

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= levels[level].nodeCount) {
    return;
  }
  uint node = levelNodes[levels[level].firstSlot + index];
  if (level == 0u) {
    wideMarks[node] = 1u;  // the root is a wide node
  } else if (wideMarks[node] == 0u) {
    return;
  }
  BinaryBvhView view;
  view.nodeCount = 0u;  // unused by the accessor
  BvhWideChildren children = bvhWideChildren(view, node);
  for (uint slot = 0u; slot < children.count; ++slot) {
    if ((children.child[slot] & BVH_LEAF_BIT) == 0u) {
      wideMarks[children.child[slot]] = 1u;
    }
  }
}
