#version 450
#extension GL_GOOGLE_include_directive : require
// Wavefront renderer, start of a chunk: the camera ray of every (pixel,
// sample) pair of the chunk into its pool slot (pathStart), every slot
// queued for round 0 (the host sets round 0's queue record).
#include "common/glsl_prelude.glsl"
#include "kernels/render_kernel_buffers.glsl"

void main() {
  uint slot = gl_GlobalInvocationID.x;
  if (slot >= push.pixelCount * push.sampleCount) return;
  uvec2 resolution = uvec2(constants.filmWidth, constants.filmHeight);
  uint pixel = passPixel(push.firstPixel + slot % push.pixelCount, resolution, push.pixelOrder);
  uvec2 pixelXY = uvec2(pixel % resolution.x, pixel / resolution.x);
  storePathState(slot, pathStart(renderCamera(), pixelXY, resolution, push.firstSample + slot / push.pixelCount,
                                 renderSettings()));
  pathQueues[slot] = slot;
}
