#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH sort, pass a (shaders/geometry/bvh_build.glsl): how many keys of each block
// have each digit. One workgroup per block of RADIX_BUCKETS *
// RADIX_ITEMS_PER_INVOCATION keys; counts are stored digit-major,
// blockDigitCounts[digit * blockCount + block], so one exclusive scan gives
// every (digit, block) its first destination.
#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"

layout(local_size_x = RADIX_BUCKETS) in;
layout(constant_id = RADIX_ITEMS_PER_INVOCATION_ID) const uint RADIX_ITEMS_PER_INVOCATION = 16u;

layout(std430, binding = HISTOGRAM_KEYS_BINDING) readonly buffer Keys { uint keys[]; };
layout(std430, binding = HISTOGRAM_DIGIT_COUNTS_BINDING) writeonly buffer BlockDigitCounts { uint blockDigitCounts[]; };
layout(push_constant) uniform Push {
  uint keyCount;
  uint radixPass;
};

shared uint digitCounts[RADIX_BUCKETS];

void main() {
  uint lane = gl_LocalInvocationIndex;
  uint block = gl_WorkGroupID.x;
  uint blockStart = block * RADIX_BUCKETS * RADIX_ITEMS_PER_INVOCATION;
  digitCounts[lane] = 0u;
  barrier();
  for (uint k = 0u; k < RADIX_ITEMS_PER_INVOCATION; ++k) {
    uint index = blockStart + k * RADIX_BUCKETS + lane;
    if (index < keyCount) {
      atomicAdd(digitCounts[radixDigit(keys[index], radixPass)], 1u);
    }
  }
  barrier();
  blockDigitCounts[lane * gl_NumWorkGroups.x + block] = digitCounts[lane];
}
