#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH sort, pass b (shaders/geometry/bvh_build.glsl): exclusive prefix sum of the
// (digit, block) counts, in place, by one workgroup: each invocation sums a
// contiguous chunk, the workgroup scans the chunk sums, and each invocation
// rewrites its chunk. A single workgroup waits on no other; the host keeps
// the entry count small enough that chunks stay short (counts are
// RADIX_BUCKETS per 4,096 keys).
const uint SCAN_WORKGROUP_SIZE = 1024u;
layout(local_size_x = SCAN_WORKGROUP_SIZE) in;
#define WORKGROUP_SCAN_SIZE SCAN_WORKGROUP_SIZE
#include "common/workgroup_scan.glsl"

layout(std430, binding = SCAN_VALUES_BINDING) buffer BlockDigitCounts { uint blockDigitCounts[]; };
layout(push_constant) uniform Push { uint entryCount; };

void main() {
  uint chunk = (entryCount + SCAN_WORKGROUP_SIZE - 1u) / SCAN_WORKGROUP_SIZE;
  uint begin = min(gl_LocalInvocationIndex * chunk, entryCount);
  uint end = min(begin + chunk, entryCount);
  uint chunkSum = 0u;
  for (uint i = begin; i < end; ++i) {
    chunkSum += blockDigitCounts[i];
  }
  uint running = workgroupExclusiveSum(chunkSum).exclusive;
  for (uint i = begin; i < end; ++i) {
    uint count = blockDigitCounts[i];
    blockDigitCounts[i] = running;
    running += count;
  }
}
