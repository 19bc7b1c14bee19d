#version 450
#extension GL_GOOGLE_include_directive : require
// Wavefront renderer, end of a chunk: per pixel of the chunk, the sum of
// its samples' radiance and of their squared deviations from its mean.
// Deviations, not squares: a float sum of squares loses the small variance
// of a pixel whose samples nearly agree to cancellation. The loops run
// sampleCount times, which the host keeps small (lavapipe's loop cap).
#include "common/glsl_prelude.glsl"
#include "kernels/render_kernel_buffers.glsl"

vec3 sampleRadiance(uint sampleInChunk, uint index) {
  return uintBitsToFloat(pathRadianceIgnore[sampleInChunk * push.pixelCount + index].xyz);
}

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= push.pixelCount) return;
  vec3 sum = vec3(0.0);
  for (uint s = 0u; s < push.sampleCount; ++s) sum += sampleRadiance(s, index);
  vec3 mean = sum / float(push.sampleCount);
  vec3 squaredDeviations = vec3(0.0);
  for (uint s = 0u; s < push.sampleCount; ++s) {
    vec3 deviation = sampleRadiance(s, index) - mean;
    squaredDeviations += deviation * deviation;
  }
  chunkSum[index] = vec4(sum, 0.0);
  chunkSquaredDeviation[index] = vec4(squaredDeviations, 0.0);
}
