#version 450
#extension GL_GOOGLE_include_directive : require
// LBVH pass 5 (shaders/bvh_build.glsl): boxes bottom-up. Each segment climbs
// from its leaf; at each node an atomic counter lets the first arrival stop
// and the second, whose sibling subtree is then complete, write the node's
// child boxes and go on. Nobody waits: a climb is at most the tree depth
// (62 levels, bvh_traverse.glsl) long.
layout(local_size_x_id = 0) in;
// Fences between a subtree's box writes and its arrival, and between an
// arrival and the sibling's box reads. Off on lavapipe only: there, any
// memoryBarrierBuffer() in this divergent loop drops later stores of some
// invocations (Mesa 22.3.6; see climbNeedsFences in
// host/geometry/gpu_lbvh.cpp), and it needs none: its atomics are
// sequentially consistent on coherent host memory.
layout(constant_id = 1) const bool CLIMB_FENCES = true;

#include "glsl_prelude.glsl"
#include "bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#include "bvh_kernel_buffers.glsl"

layout(std430, binding = 0) readonly buffer SegmentBoxes { SegmentBoxRecord segmentBoxes[]; };
layout(std430, binding = 1) readonly buffer SegmentParents { uint segmentParent[]; };
layout(std430, binding = 2) coherent buffer Nodes { BvhNodeRecord nodes[]; };
layout(std430, binding = 3) coherent buffer Arrivals { uint arrivals[]; };  // zero before the pass
layout(push_constant) uniform Push { uint segmentCount; };

// The box of a child as its parent stores it.
Aabb childBox(uint child) {
  Aabb box;
  if ((child & BVH_LEAF_BIT) != 0u) {
    box.lo = segmentBoxes[child & ~BVH_LEAF_BIT].lo.xyz;
    box.hi = segmentBoxes[child & ~BVH_LEAF_BIT].hi.xyz;
    return box;
  }
  Aabb second;
  box.lo = nodes[child].lo0;
  box.hi = nodes[child].hi0;
  second.lo = nodes[child].lo1;
  second.hi = nodes[child].hi1;
  return aabbUnion(box, second);
}

void main() {
  uint segment = gl_GlobalInvocationID.x;
  if (segment >= segmentCount) {
    return;
  }
  // The leaf's box was written by an earlier dispatch: nothing to publish
  // before the first arrival.
  uint node = segmentParent[segment];
  bool secondArrival = atomicAdd(arrivals[node], 1u) != 0u;
  while (secondArrival) {
    if (CLIMB_FENCES) {
      memoryBarrierBuffer();  // see the sibling subtree's boxes (it arrived first)
    }
    Aabb box0 = childBox(nodes[node].child0);
    Aabb box1 = childBox(nodes[node].child1);
    nodes[node].lo0 = box0.lo;
    nodes[node].hi0 = box0.hi;
    nodes[node].lo1 = box1.lo;
    nodes[node].hi1 = box1.hi;
    node = nodes[node].parent;
    if (CLIMB_FENCES) {
      memoryBarrierBuffer();  // publish this node's boxes before arriving at the parent
    }
    secondArrival = node != BVH_NO_PARENT && atomicAdd(arrivals[node], 1u) != 0u;
  }
}
