#version 450
#extension GL_GOOGLE_include_directive : require
// LBVH pass 2 (shaders/geometry/bvh_build.glsl): the Morton key of each segment's
// box in the centroid bounds, paired with the segment index for the sort.
layout(local_size_x_id = 0) in;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#include "kernels/bvh_kernel_buffers.glsl"

MODEL_ARRAY(0, readonly, SegmentBoxRecord, segmentBoxes)
layout(std430, binding = 1) readonly buffer CentroidBounds { uint centroidBounds[6]; };
layout(std430, binding = 2) writeonly buffer Keys { uint keys[]; };
layout(std430, binding = 3) writeonly buffer Values { uint values[]; };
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
