// Exclusive prefix sum across one workgroup (kernel side only): subgroup
// scans, then every invocation adds the totals of the subgroups before its
// own. Subgroup sizes vary by device (8 on lavapipe), so nothing here
// assumes one. The includer defines WORKGROUP_SCAN_SIZE, its workgroup
// size, first. Call from uniform control flow (it has barriers).
#ifndef WORKGROUP_SCAN_GLSL
#define WORKGROUP_SCAN_GLSL

#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require

shared uint workgroupScanSubgroupTotals[WORKGROUP_SCAN_SIZE];  // enough for subgroups of 1

struct WorkgroupScan {
  uint exclusive;  // sum of the values of the invocations before this one
  uint total;      // sum over the workgroup
};

WorkgroupScan workgroupExclusiveSum(uint value) {
  uint subgroupTotal = subgroupAdd(value);
  WorkgroupScan scan;
  scan.exclusive = subgroupExclusiveAdd(value);
  scan.total = 0u;
  if (subgroupElect()) {
    workgroupScanSubgroupTotals[gl_SubgroupID] = subgroupTotal;
  }
  barrier();
  for (uint s = 0u; s < gl_NumSubgroups; ++s) {
    uint total = workgroupScanSubgroupTotals[s];
    scan.exclusive += s < gl_SubgroupID ? total : 0u;
    scan.total += total;
  }
  barrier();  // the totals are reused by the next call
  return scan;
}

#endif
