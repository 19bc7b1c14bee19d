#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH pass 5a (shaders/geometry/bvh_build.glsl): sorts the internal nodes by depth
// for the bottom-up box pass, one dispatch per level from the root down.
// The dispatch of level `level` appends the internal children of that
// level's nodes to level + 1, right after it in levelNodes, and sizes level
// + 1's indirect dispatch. Each dispatch only reads what earlier dispatches
// wrote, so the barriers between dispatches order everything: no in-shader
// fences, and the same code on every device.
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#include "kernels/bvh_kernel_buffers.glsl"

MODEL_ARRAY(LEVELS_BINARY_NODES_BINDING, readonly, BvhBinaryNodeRecord, nodes)
// Level 0 holds the root; the others start with no nodes and no groups.
layout(std430, binding = LEVELS_LEVELS_BINDING) buffer Levels { BvhLevelRecord levels[]; };
layout(std430, binding = LEVELS_LEVEL_NODES_BINDING) buffer LevelNodes { uint levelNodes[]; };
layout(push_constant) uniform Push { uint level; };

void appendChild(uint child, uint nextFirstSlot) {
  if ((child & BVH_LEAF_BIT) != 0u) {
    return;
  }
  uint index = atomicAdd(levels[level + 1u].nodeCount, 1u);
  levelNodes[nextFirstSlot + index] = child;
  atomicMax(levels[level + 1u].groupsX, index / gl_WorkGroupSize.x + 1u);
}

void main() {
  uint index = gl_GlobalInvocationID.x;
  uint firstSlot = levels[level].firstSlot;
  uint nodeCount = levels[level].nodeCount;
  if (index == 0u) {
    levels[level + 1u].firstSlot = firstSlot + nodeCount;
  }
  if (index >= nodeCount) {
    return;
  }
  uint node = levelNodes[firstSlot + index];
  appendChild(nodes.at[node].child0, firstSlot + nodeCount);
  appendChild(nodes.at[node].child1, firstSlot + nodeCount);
}
