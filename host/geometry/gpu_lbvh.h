// The LBVH of host/geometry/lbvh.h built on a Vulkan device by the same
// passes (shaders/lbvh_*.comp), left in device buffers for the traversal
// kernel (host/geometry/trace.h).
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/cubic_curves.h"
#include "geometry/lbvh.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/memory_plan.h"

namespace hairvk {

// A BVH as the kernels bind it: nodes (BvhNodeRecord), the curves' points
// and first-point indices (HairCurves) and each segment's parent node.
struct GpuBvh {
  uint32_t segmentCount;
  uint32_t nodeCount;
  uint32_t curveMode;  // BVH_CURVE_LINEAR or BVH_CURVE_CUBIC
  // How traversals flatten cubic curves; a traversal setting, free to
  // change after the build (boxes hold every flattening).
  CurveFlattening flattening;
  vk::Buffer nodes;
  vk::Buffer pointRadius;
  vk::Buffer segmentFirstPoint;
  vk::Buffer segmentParent;

  // Bytes of nodes the traversal reads, and of the geometry it indexes.
  uint64_t nodeBytes() const { return nodes.size(); }
  uint64_t geometryBytes() const { return pointRadius.size() + segmentFirstPoint.size(); }

  // The tree as buildLbvh returns it, for checkBvh and comparisons.
  Bvh download() const;
};

// The device buffers buildLbvhOnGpu makes for `segmentCount` segments over
// `pointCount` points, with the sizes it makes them with, so that a caller
// can check the memory before the build (vk::checkMemoryPlan): the GpuBvh's,
// alive as long as it is, and the build's scratch, freed before it returns
// (none for fewer than two segments).
struct LbvhBuildBuffers {
  vk::PlannedBuffer nodes, pointRadius, segmentFirstPoint, segmentParent;
  std::vector<vk::PlannedBuffer> scratch;
  std::vector<vk::PlannedBuffer> bvh() const { return {nodes, pointRadius, segmentFirstPoint, segmentParent}; }
};
LbvhBuildBuffers lbvhBuildBuffers(uint64_t segmentCount, uint64_t pointCount);

// Runs the five passes of shaders/bvh_build.glsl in one submission; the
// result is node-for-node what buildLbvh(curveView(curves)) builds. `stages` gets
// each pass's device time (timestamps; empty without them). Throws
// vk::VulkanError naming the buffer when one would exceed the device's
// maxStorageBufferRange (nodes take 64 bytes per segment), and when the
// device lacks the subgroup operations the sort uses.
GpuBvh buildLbvhOnGpu(vk::Context& ctx, const HairCurves& curves, vk::StageTimings* stages = nullptr);

// The build's sort pass on its own: a stable LSD radix sort of (key, value)
// pairs, the same passes as radixSortPairs on the CPU.
void radixSortPairsOnGpu(vk::Context& ctx, std::vector<uint32_t>& keys, std::vector<uint32_t>& values);

}  // namespace hairvk
