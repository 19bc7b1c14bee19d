#version 450
#extension GL_GOOGLE_include_directive : require
// Wavefront renderer, one round: shadePath at each queued path's hit; the
// paths that go on are queued for the next round, the shadow rays they
// request for render_connect in this round.
#include "common/glsl_prelude.glsl"
#include "kernels/render_kernel_buffers.glsl"

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= queues[push.round].pathCount) return;
  uint slot = queuedPathSlot(index);
  ShadeResult result = shadePath(renderSceneView(), renderSettings(), loadPathState(slot), loadSurfaceHit(slot));
  storePathState(slot, result.state);
  uint groupSize = gl_WorkGroupSize.x;
  if ((result.state.flags & PATH_ACTIVE) != 0u) {
    uint next = atomicAdd(queues[push.round + 1u].pathCount, 1u);
    pathQueues[((push.round + 1u) % 2u) * constants.poolSize + next] = slot;
    atomicMax(queues[push.round + 1u].pathGroupsX, next / groupSize + 1u);
  }
  if (result.shadow.requested) {
    storeShadowRequest(slot, result.shadow);
    uint shadow = atomicAdd(queues[push.round].shadowCount, 1u);
    shadowQueue[shadow] = slot;
    atomicMax(queues[push.round].shadowGroupsX, shadow / groupSize + 1u);
  }
}
