#version 450
#extension GL_GOOGLE_include_directive : require
// Wavefront renderer, one round: the closest hit of each queued path's ray
// (sceneClosestHit), stored for render_shade.
#include "common/glsl_prelude.glsl"
#include "kernels/render_kernel_buffers.glsl"

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= queues[push.round].pathCount) return;
  uint slot = queuedPathSlot(index);
  PathState s = loadPathState(slot);
  storeSurfaceHit(slot, sceneClosestHit(renderSceneView(), s.origin, s.dir, REAL_MAX, s.ignorePrimitive));
}
