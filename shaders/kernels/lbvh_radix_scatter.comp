#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernels/lbvh_kernel_records.glsl"
// LBVH sort, pass c (shaders/geometry/bvh_build.glsl): each block writes its keys
// and values, in their order, from its scanned offset for their digit.
// Stable ranks within the block come from sorting the block by digit in
// shared memory with one stable 1-bit split per digit bit (Satish, Harris
// and Garland 2009): each invocation owns RADIX_ITEMS_PER_INVOCATION
// consecutive positions, so a split is a workgroup scan of per-invocation
// counts. An element's destination is then its digit's offset for the
// block plus its position among the block's keys of that digit.
#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"

layout(local_size_x = RADIX_BUCKETS) in;
layout(constant_id = RADIX_ITEMS_PER_INVOCATION_ID) const uint RADIX_ITEMS_PER_INVOCATION = 16u;
#define WORKGROUP_SCAN_SIZE RADIX_BUCKETS
#include "common/workgroup_scan.glsl"

layout(std430, binding = SCATTER_KEYS_IN_BINDING) readonly buffer KeysIn { uint keysIn[]; };
layout(std430, binding = SCATTER_VALUES_IN_BINDING) readonly buffer ValuesIn { uint valuesIn[]; };
layout(std430, binding = SCATTER_DIGIT_OFFSETS_BINDING) readonly buffer DigitOffsets { uint digitOffsets[]; };
layout(std430, binding = SCATTER_KEYS_OUT_BINDING) writeonly buffer KeysOut { uint keysOut[]; };
layout(std430, binding = SCATTER_VALUES_OUT_BINDING) writeonly buffer ValuesOut { uint valuesOut[]; };
layout(push_constant) uniform Push {
  uint keyCount;
  uint radixPass;
};

// Block positions as (digit << 16) | position in the block before sorting.
const uint TILE_SIZE = RADIX_BUCKETS * RADIX_ITEMS_PER_INVOCATION;
const uint DIGIT_SHIFT = 16u;
const uint POSITION_MASK = (1u << DIGIT_SHIFT) - 1u;
shared uint tile[TILE_SIZE];
shared uint digitStartInBlock[RADIX_BUCKETS];

void main() {
  uint lane = gl_LocalInvocationIndex;
  uint blockStart = gl_WorkGroupID.x * TILE_SIZE;
  uint blockKeys = min(TILE_SIZE, keyCount - blockStart);
  uint firstPosition = lane * RADIX_ITEMS_PER_INVOCATION;

  // Positions past the end take the last digit: being last in the block
  // they sort after every real key, so they shift no real key's rank.
  uint packed[RADIX_ITEMS_PER_INVOCATION];
  for (uint k = 0u; k < RADIX_ITEMS_PER_INVOCATION; ++k) {
    uint position = firstPosition + k;
    uint digit = position < blockKeys ? radixDigit(keysIn[blockStart + position], radixPass) : RADIX_BUCKETS - 1u;
    packed[k] = (digit << DIGIT_SHIFT) | position;
  }

  for (uint bit = DIGIT_SHIFT; bit < DIGIT_SHIFT + RADIX_DIGIT_BITS; ++bit) {
    uint ones = 0u;
    for (uint k = 0u; k < RADIX_ITEMS_PER_INVOCATION; ++k) {
      ones += (packed[k] >> bit) & 1u;
    }
    WorkgroupScan scan = workgroupExclusiveSum(ones);
    uint nextZero = firstPosition - scan.exclusive;
    uint nextOne = (TILE_SIZE - scan.total) + scan.exclusive;
    for (uint k = 0u; k < RADIX_ITEMS_PER_INVOCATION; ++k) {
      bool one = ((packed[k] >> bit) & 1u) != 0u;
      tile[one ? nextOne : nextZero] = packed[k];
      nextOne += one ? 1u : 0u;
      nextZero += one ? 0u : 1u;
    }
    barrier();
    for (uint k = 0u; k < RADIX_ITEMS_PER_INVOCATION; ++k) {
      packed[k] = tile[firstPosition + k];
    }
    barrier();  // the next split overwrites the tile
  }

  for (uint k = 0u; k < RADIX_ITEMS_PER_INVOCATION; ++k) {
    uint position = firstPosition + k;
    uint digit = packed[k] >> DIGIT_SHIFT;
    uint previousDigit = position > 0u ? tile[position - 1u] >> DIGIT_SHIFT : RADIX_BUCKETS;
    if (digit != previousDigit) {
      digitStartInBlock[digit] = position;
    }
  }
  barrier();

  for (uint k = 0u; k < RADIX_ITEMS_PER_INVOCATION; ++k) {
    uint source = packed[k] & POSITION_MASK;
    if (source < blockKeys) {
      uint digit = packed[k] >> DIGIT_SHIFT;
      uint destination = digitOffsets[digit * gl_NumWorkGroups.x + gl_WorkGroupID.x] +
                         (firstPosition + k - digitStartInBlock[digit]);
      keysOut[destination] = keysIn[blockStart + source];
      valuesOut[destination] = valuesIn[blockStart + source];
    }
  }
}
