#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
#extension GL_KHR_shader_subgroup_arithmetic : require
// LBVH pass 1 (shaders/geometry/bvh_build.glsl): each segment's box (linear segment
// or cubic curve, by CURVE_MODE: bvhPrimitiveBounds), and the box of
// the boxes' centres reduced per subgroup, then per workgroup in shared
// memory, then across workgroups with atomics on order-preserving uints
// (min and max are exact, so the result does not depend on the order).
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;
layout(constant_id = LBVH_CURVE_MODE_ID) const uint CURVE_MODE = 0u;  // BVH_CURVE_LINEAR / BVH_CURVE_CUBIC

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#define SEGMENT_POINTS_BINDING BOUNDS_POINTS_BINDING
#define SEGMENT_FIRST_POINT_BINDING BOUNDS_FIRST_POINTS_BINDING
#include "kernels/bvh_kernel_buffers.glsl"

MODEL_ARRAY(BOUNDS_SEGMENT_BOXES_BINDING, writeonly, SegmentBoxRecord, segmentBoxes)
// Ordered uints (bvh_kernel_buffers.glsl): lo.xyz then hi.xyz; the host
// sets them to the identities of min and max.
layout(std430, binding = BOUNDS_CENTROID_BOUNDS_BINDING) buffer CentroidBounds { uint centroidBounds[6]; };
layout(push_constant) uniform Push { uint segmentCount; };

shared uint groupCentroidBounds[6];

void main() {
  if (gl_LocalInvocationIndex < 6u) {
    groupCentroidBounds[gl_LocalInvocationIndex] = gl_LocalInvocationIndex < 3u ? 0xFFFFFFFFu : 0u;
  }
  barrier();
  uint segment = gl_GlobalInvocationID.x;
  vec3 centreLo = vec3(REAL_MAX);
  vec3 centreHi = vec3(-REAL_MAX);
  if (segment < segmentCount) {
    BvhView view;
    view.nodeCount = 0u;
    view.segmentCount = segmentCount;
    view.curveMode = CURVE_MODE;
    view.cubicMaxDepth = 0u;  // no flattening: a curve's box holds every flattening
    view.cubicTolerance = 0.0;
    Aabb box = bvhPrimitiveBounds(view, segment);
    segmentBoxes.at[segment].lo = vec4(box.lo, 0.0);
    segmentBoxes.at[segment].hi = vec4(box.hi, 0.0);
    centreLo = Real(0.5) * (box.lo + box.hi);
    centreHi = centreLo;
  }
  centreLo = subgroupMin(centreLo);
  centreHi = subgroupMax(centreHi);
  if (subgroupElect()) {
    for (uint axis = 0u; axis < 3u; ++axis) {
      atomicMin(groupCentroidBounds[axis], orderedUintFromFloat(centreLo[axis]));
      atomicMax(groupCentroidBounds[3u + axis], orderedUintFromFloat(centreHi[axis]));
    }
  }
  barrier();
  uint k = gl_LocalInvocationIndex;
  if (k < 3u) {
    atomicMin(centroidBounds[k], groupCentroidBounds[k]);
  } else if (k < 6u) {
    atomicMax(centroidBounds[k], groupCentroidBounds[k]);
  }
}
