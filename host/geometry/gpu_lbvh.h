// The LBVH of host/geometry/lbvh.h built on a Vulkan device by the same
// passes (shaders/lbvh_*.comp), left in device buffers for the traversal
// kernel (host/geometry/trace.h).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "geometry/cubic_curves.h"
#include "geometry/lbvh.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/kernel.h"
#include "vk/memory_plan.h"

namespace hairvk {

// A BVH as the kernels bind it: wide nodes (BvhNodeRecord) and the curves'
// points and first-point indices (HairCurves).
struct GpuBvh {
  uint32_t segmentCount;
  uint32_t nodeCount;  // wide nodes
  uint32_t curveMode;  // BVH_CURVE_LINEAR or BVH_CURVE_CUBIC
  // How kernels reach nodes and points: the variant of every kernel that
  // reads them must match (vk::kernelVariant).
  vk::ModelArrays modelArrays;
  // How traversal kernels read the nodes (vk::kernelVariant): Texel needs
  // Bound arrays, and then the nodes are a StorageAndTexel buffer.
  vk::ModelReads modelReads;
  // How traversals flatten cubic curves; a traversal setting, free to
  // change after the build (boxes hold every flattening).
  CurveFlattening flattening;
  vk::Buffer nodes;
  vk::Buffer pointRadius;
  vk::Buffer segmentFirstPoint;
  // The tree's leaves: segmentCount, or more with split references.
  uint32_t referenceCount = 0;

  // Bytes of nodes the traversal reads, and of the geometry it indexes.
  uint64_t nodeBytes() const { return nodes.size(); }
  uint64_t geometryBytes() const { return pointRadius.size() + segmentFirstPoint.size(); }

  // The tree as buildLbvh returns it, for checkBvh and comparisons.
  Bvh download() const;
};

// The device buffers buildLbvhOnGpu makes for `segmentCount` segments over
// `pointCount` points and `referenceCount` references (the tree's leaves:
// one a segment, more with split references), with the sizes it makes them
// with, so that a caller can check the memory before the build
// (vk::checkMemoryPlan): the GpuBvh's, alive as long as it is, and the
// build's scratch, alive until it returns (none for fewer than two
// segments). The wide nodes are all alive at the build's end. How many
// references and wide nodes the build makes is known only during it: a
// plan made before it takes the most references it can make
// (lbvhMostReferences: maxLeafPieces a segment) and by default the most wide
// nodes, one per binary node (about twice the usual count), so it is an
// upper bound by those; GpuBvh::referenceCount and nodeCount make it exact.
// With ModelArrays::ByAddress the model arrays (wide nodes, points, binary
// nodes, reference boxes; shaders/kernels/model_arrays.glsl) are planned
// byAddress.
inline constexpr uint64_t kMostWideNodes = ~uint64_t(0);
uint64_t lbvhMostReferences(uint64_t segmentCount, uint32_t maxLeafPieces);
struct LbvhBuildBuffers {
  vk::PlannedBuffer nodes, pointRadius, segmentFirstPoint;
  std::vector<vk::PlannedBuffer> scratch;
  std::vector<vk::PlannedBuffer> bvh() const { return {nodes, pointRadius, segmentFirstPoint}; }
  // All of them, alive at the build's end: the scratch first, so that a
  // limit the build's binary nodes exceed is reported for them, not for the
  // wide nodes' upper bound of the same size.
  std::vector<vk::PlannedBuffer> building() const;
};
LbvhBuildBuffers lbvhBuildBuffers(uint64_t segmentCount, uint64_t pointCount, uint64_t referenceCount,
                                  uint64_t wideNodeCount = kMostWideNodes,
                                  vk::ModelArrays arrays = vk::ModelArrays::Bound);

// How a model of `segmentCount` segments over `pointCount` points with
// `referenceCount` references is built and traversed: ByAddress when one of
// its model arrays would exceed maxStorageBufferRange, else Bound
// (descriptors are faster on lavapipe).
vk::ModelArrays lbvhModelArrays(const vk::MemoryLimits& limits, uint64_t segmentCount, uint64_t pointCount,
                                uint64_t referenceCount);

// How the traversal kernels on `device` read the nodes of a BVH whose model
// arrays are `arrays`: Texel on a CPU device (lavapipe: 2x-3x the rays/s of
// storage reads, docs/performance.md) when the arrays are bound, Storage
// otherwise (real GPUs: not measured yet, so the long-standing path).
vk::ModelReads lbvhModelReads(const vk::DeviceInfo& device, vk::ModelArrays arrays);

// The bindings a traversal kernel built for `reads` takes as texel buffers
// (vk::Kernel's texelBindings), its nodes bound at `nodesBinding`.
std::vector<uint32_t> traversalTexelBindings(vk::ModelReads reads, uint32_t nodesBinding);

// The usage of the wide nodes' buffer that kernels built for `reads` bind.
vk::BufferUsage lbvhNodeUsage(vk::ModelArrays arrays, vk::ModelReads reads);

// Checks lbvhBuildBuffers against the device's limits (vk::checkMemoryPlan)
// before it allocates anything (with one reference a segment, the fewest),
// then runs the six passes of shaders/geometry/bvh_build.glsl in three
// submissions: the reference count (up to maxLeafPieces a segment, a power
// of two: split references, lbvh.h) is read back after the first to check
// the plan again, exactly, and size the reference buffers, the wide-node
// count after the second to size the node buffer. The model arrays are
// chosen for the counted references. The result is node-for-node what
// buildLbvh(curveView(curves), maxLeafPieces) builds.
// `stages` gets each pass's device time (timestamps; empty without them).
// `arrays` overrides lbvhModelArrays and `reads` lbvhModelReads (tests
// compare the ways; std::invalid_argument for ByAddress with Texel, and for a
// maxLeafPieces that is no power of two). Throws
// vk::VulkanError naming the buffer when one would exceed a device limit
// (maxMemoryAllocationSize; maxStorageBufferRange for the arrays still
// bound, and for all on a device without bufferDeviceAddress), and when the
// device lacks the subgroup operations the sort uses.
GpuBvh buildLbvhOnGpu(vk::Context& ctx, const HairCurves& curves, vk::StageTimings* stages = nullptr,
                      std::optional<vk::ModelArrays> arrays = std::nullopt,
                      std::optional<vk::ModelReads> reads = std::nullopt, uint32_t maxLeafPieces = 1);

// The build's sort pass on its own: a stable LSD radix sort of (key, value)
// pairs, the same passes as radixSortPairs on the CPU.
void radixSortPairsOnGpu(vk::Context& ctx, std::vector<uint32_t>& keys, std::vector<uint32_t>& values);

}  // namespace hairvk
