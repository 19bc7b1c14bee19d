#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH pass 1a (shaders/geometry/bvh_build.glsl): how many references (leaves)
// each segment gets, bvhSegmentPieces up to MAX_LEAF_PIECES, written where
// the exclusive scan that follows (lbvh_radix_scan.comp) turns them into
// each segment's first reference; entry segmentCount, 0 here, becomes the
// reference count the host reads back.
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;
layout(constant_id = LBVH_CURVE_MODE_ID) const uint CURVE_MODE = 0u;  // BVH_CURVE_LINEAR / BVH_CURVE_CUBIC
layout(constant_id = LBVH_MAX_LEAF_PIECES_ID) const uint MAX_LEAF_PIECES = 1u;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#define SEGMENT_POINTS_BINDING PIECES_POINTS_BINDING
#define SEGMENT_FIRST_POINT_BINDING PIECES_FIRST_POINTS_BINDING
#include "kernels/bvh_kernel_buffers.glsl"

layout(std430, binding = PIECES_FIRST_REFERENCES_BINDING) writeonly buffer FirstReferences { uint firstReferences[]; };
layout(push_constant) uniform Push { uint segmentCount; };

void main() {
  uint segment = gl_GlobalInvocationID.x;
  if (segment > segmentCount) {
    return;
  }
  if (segment == segmentCount) {
    firstReferences[segment] = 0u;
    return;
  }
  firstReferences[segment] = bvhSegmentPieces(lbvhCurvesView(segmentCount, CURVE_MODE), segment, MAX_LEAF_PIECES);
}
