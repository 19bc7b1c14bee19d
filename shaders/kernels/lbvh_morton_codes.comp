#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH pass 2 (shaders/geometry/bvh_build.glsl): the Morton key of each reference's
// box in the centroid bounds, paired with the reference index for the sort.
layout(local_size_x_id = LBVH_LOCAL_SIZE_ID) in;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#include "kernels/bvh_kernel_buffers.glsl"

MODEL_ARRAY(MORTON_REFERENCE_BOXES_BINDING, readonly, ReferenceBoxRecord, referenceBoxes)
layout(std430, binding = MORTON_CENTROID_BOUNDS_BINDING) readonly buffer CentroidBounds { uint centroidBounds[6]; };
layout(std430, binding = MORTON_KEYS_BINDING) writeonly buffer Keys { uint keys[]; };
layout(std430, binding = MORTON_REFERENCES_BINDING) writeonly buffer Values { uint values[]; };
layout(push_constant) uniform Push { uint referenceCount; };

void main() {
  uint reference = gl_GlobalInvocationID.x;
  if (reference >= referenceCount) {
    return;
  }
  Aabb centroids;
  centroids.lo = vec3(floatFromOrderedUint(centroidBounds[0]), floatFromOrderedUint(centroidBounds[1]),
                      floatFromOrderedUint(centroidBounds[2]));
  centroids.hi = vec3(floatFromOrderedUint(centroidBounds[3]), floatFromOrderedUint(centroidBounds[4]),
                      floatFromOrderedUint(centroidBounds[5]));
  Aabb box;
  box.lo = referenceBoxes.at[reference].lo.xyz;
  box.hi = referenceBoxes.at[reference].hi.xyz;
  keys[reference] = mortonCodeOfBox(box, centroids);
  values[reference] = reference;
}
