#version 450
#extension GL_GOOGLE_include_directive : require
// Wavefront renderer, one round: each queued shadow ray (sceneOccluded)
// and its contribution to the path's radiance (pathResolveShadow).
#include "common/glsl_prelude.glsl"
#include "kernels/render_kernel_buffers.glsl"

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= queues[push.round].shadowCount) return;
  uint slot = shadowQueue[index];
  ShadowRequest ray = loadShadowRequest(slot);
  bool occluded = sceneOccluded(renderSceneView(), ray.origin, ray.dir, ray.tMax, ray.ignorePrimitive);
  storePathState(slot, pathResolveShadow(loadPathState(slot), ray, occluded));
}
