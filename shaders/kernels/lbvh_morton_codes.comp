#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH pass 2 (shaders/geometry/bvh_build.glsl): the Morton key of each segment's
// box in the centroid bounds, paired with the segment index for the sort.
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#include "kernels/bvh_kernel_buffers.glsl"

MODEL_ARRAY(MORTON_SEGMENT_BOXES_BINDING, readonly, SegmentBoxRecord, segmentBoxes)
layout(std430, binding = MORTON_CENTROID_BOUNDS_BINDING) readonly buffer CentroidBounds { uint centroidBounds[6]; };
layout(std430, binding = MORTON_KEYS_BINDING) writeonly buffer Keys { uint keys[]; };
layout(std430, binding = MORTON_SEGMENTS_BINDING) writeonly buffer Values { uint values[]; };
layout(push_constant) uniform Push { uint segmentCount; };

void main() {
  uint segment = gl_GlobalInvocationID.x;
  if (segment >= segmentCount) {
    return;
  }
  Aabb centroids;
  centroids.lo = vec3(floatFromOrderedUint(centroidBounds[0]), floatFromOrderedUint(centroidBounds[1]),
                      floatFromOrderedUint(centroidBounds[2]));
  centroids.hi = vec3(floatFromOrderedUint(centroidBounds[3]), floatFromOrderedUint(centroidBounds[4]),
                      floatFromOrderedUint(centroidBounds[5]));
  Aabb box;
  box.lo = segmentBoxes.at[segment].lo.xyz;
  box.hi = segmentBoxes.at[segment].hi.xyz;
  keys[segment] = mortonCodeOfBox(box, centroids);
  values[segment] = segment;
}
