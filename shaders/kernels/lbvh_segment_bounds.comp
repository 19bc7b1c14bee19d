#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
#extension GL_KHR_shader_subgroup_arithmetic : require
// LBVH pass 1b (shaders/geometry/bvh_build.glsl): each reference's box
// (bvhPieceBounds of its segment's piece; the whole linear segment or cubic
// curve, by CURVE_MODE, when it has one) and segment, written from its
// segment's first reference (lbvh_segment_pieces.comp, then the scan), and
// the box of the references' centres reduced per invocation, per subgroup,
// then per workgroup in shared memory, then across workgroups with atomics
// on order-preserving uints (min and max are exact, so the result does not
// depend on the order).
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;
layout(constant_id = LBVH_CURVE_MODE_ID) const uint CURVE_MODE = 0u;  // BVH_CURVE_LINEAR / BVH_CURVE_CUBIC

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#define SEGMENT_POINTS_BINDING BOUNDS_POINTS_BINDING
#define SEGMENT_FIRST_POINT_BINDING BOUNDS_FIRST_POINTS_BINDING
#include "kernels/bvh_kernel_buffers.glsl"

layout(std430, binding = BOUNDS_FIRST_REFERENCES_BINDING) readonly buffer FirstReferences { uint firstReferences[]; };
MODEL_ARRAY(BOUNDS_REFERENCE_BOXES_BINDING, writeonly, ReferenceBoxRecord, referenceBoxes)
layout(std430, binding = BOUNDS_REFERENCE_SEGMENTS_BINDING) writeonly buffer ReferenceSegments {
  uint referenceSegments[];
};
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
    BvhView view = lbvhCurvesView(segmentCount, CURVE_MODE);
    uint first = firstReferences[segment];
    uint pieces = firstReferences[segment + 1u] - first;
    for (uint piece = 0u; piece < pieces; ++piece) {
      Aabb box = bvhPieceBounds(view, segment, piece, pieces);
      referenceBoxes.at[first + piece].lo = vec4(box.lo, 0.0);
      referenceBoxes.at[first + piece].hi = vec4(box.hi, 0.0);
      referenceSegments[first + piece] = segment;
      vec3 centre = Real(0.5) * (box.lo + box.hi);
      centreLo = min(centreLo, centre);
      centreHi = max(centreHi, centre);
    }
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
