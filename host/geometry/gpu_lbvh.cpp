#include "geometry/gpu_lbvh.h"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <string>

#include "embedded_shaders.h"
#include "math/shader_math.h"
#include "vk/commands.h"
#include "vk/kernel.h"

namespace hairvk {
namespace {

// The build kernels' ids and bindings (shaders/kernels/lbvh_kernel_records.glsl).
namespace lbvh_kernel {
using namespace ::hairvk::glsl;
#include "kernels/lbvh_kernel_records.glsl"
}  // namespace lbvh_kernel
using namespace lbvh_kernel;

// Invocations per workgroup of the one-invocation-per-element passes.
constexpr uint32_t kElementLocalSize = 256;
// A radix-sort block is one workgroup of RADIX_BUCKETS invocations, each
// owning this many consecutive keys: 4,096 keys, lbvh.cpp's block size.
constexpr uint32_t kRadixItemsPerInvocation = 16;
constexpr uint32_t kRadixBlockSize = f32::RADIX_BUCKETS * kRadixItemsPerInvocation;
static_assert(f32::RADIX_PASSES % 2 == 0, "the sort's ping-pong must end in the input buffers");
// Keys in a block are numbered in 16 bits inside lbvh_radix_scatter.comp.
static_assert(kRadixBlockSize <= 65536);

struct RadixPassPush {
  uint32_t keyCount;
  uint32_t radixPass;
};

// The scan kernel scans with subgroup arithmetic; Vulkan 1.1 requires only
// basic subgroup operations, so say clearly when a device lacks it.
void requireSubgroupArithmetic(const vk::Context& ctx) {
  VkPhysicalDeviceSubgroupProperties subgroup{};
  subgroup.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
  VkPhysicalDeviceProperties2 properties{};
  properties.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  properties.pNext = &subgroup;
  vkGetPhysicalDeviceProperties2(ctx.physicalDevice(), &properties);
  const VkSubgroupFeatureFlags needed = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_ARITHMETIC_BIT;
  if ((subgroup.supportedOperations & needed) != needed || !(subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT)) {
    throw vk::VulkanError("the GPU BVH build needs subgroup arithmetic in compute shaders, which '" +
                          ctx.deviceInfo().name + "' does not support");
  }
}

uint32_t groupsFor(const vk::Context& ctx, uint64_t items, uint32_t localSize, const char* pass) {
  const uint64_t groups = (items + localSize - 1) / localSize;
  if (groups > ctx.limits().maxComputeWorkGroupCount[0]) {
    throw vk::VulkanError(std::string(pass) + ": " + std::to_string(items) + " items need " + std::to_string(groups) +
                          " workgroups, more than the device's maxComputeWorkGroupCount of " +
                          std::to_string(ctx.limits().maxComputeWorkGroupCount[0]));
  }
  return uint32_t(groups);
}

vk::Buffer deviceBuffer(vk::Context& ctx, const vk::PlannedBuffer& planned,
                        vk::BufferUsage usage = vk::BufferUsage::Storage) {
  return vk::Buffer(ctx, planned.name, planned.bytes, vk::MemoryKind::DeviceLocal,
                    planned.byAddress ? vk::BufferUsage::Addressed : usage);
}

// The radix sort's scratch for `count` pairs.
struct RadixScratch {
  vk::PlannedBuffer keys, values, digitOffsets;
};

RadixScratch radixScratch(uint64_t count) {
  const uint64_t blocks = (count + kRadixBlockSize - 1) / kRadixBlockSize;
  return {{"radix sort keys (scratch)", count * 4},
          {"radix sort values (scratch)", count * 4},
          {"radix sort digit offsets", blocks * f32::RADIX_BUCKETS * 4}};
}

// The build's own scratch, besides the sort's: over segments, each one's
// first reference (and the count after the last); over references (the
// leaves, `references` >= 2), the rest.
struct BuildScratch {
  vk::PlannedBuffer firstReferences, binaryNodes, referenceBoxes, referenceSegments, centroidBounds, mortonKeys,
      sortedReferences, levels, levelNodes, wideIndex;
};

BuildScratch buildScratch(uint64_t segments, uint64_t references, vk::ModelArrays arrays) {
  const uint64_t binaryNodes = references - 1;
  const bool byAddress = arrays == vk::ModelArrays::ByAddress;
  return {{"segment first references", (segments + 1) * 4},
          {"bvh binary nodes (build scratch)", binaryNodes * sizeof(BvhBinaryNodeRecord), byAddress},
          {"reference boxes", references * sizeof(ReferenceBoxRecord), byAddress},
          {"reference segments", references * 4},
          {"centroid bounds", 6 * sizeof(uint32_t)},
          {"morton keys", references * 4},
          {"sorted references", references * 4},
          {"bvh levels", f32::BVH_MAX_INTERNAL_LEVELS * sizeof(BvhLevelRecord)},
          {"bvh nodes by level", binaryNodes * 4},
          {"bvh wide-node index", (binaryNodes + 1) * 4}};
}

// A pass over model arrays, built for `arrays`.
vk::Kernel elementKernel(vk::Context& ctx, const char* stem, vk::ModelArrays arrays, uint32_t bufferCount,
                         const vk::Specialization& more = {}) {
  vk::Specialization specialization{{LBVH_LOCAL_SIZE_ID, kElementLocalSize}};
  specialization.insert(specialization.end(), more.begin(), more.end());
  return vk::Kernel(ctx, stem, embeddedShader(vk::kernelVariant(stem, arrays)), bufferCount, sizeof(uint32_t),
                    specialization, arrays);
}

// The sort's kernels and its scratch: keys and values ping-pong between the
// caller's buffers and the scratch ones; digitOffsets holds the (digit,
// block) counts, scanned in place.
class RadixSorter {
 public:
  RadixSorter(vk::Context& ctx, uint32_t count)
      : count_(count),
        blocks_(groupsFor(ctx, count, kRadixBlockSize, "radix sort")),
        histogram_(ctx, "lbvh_radix_histogram", embeddedShader("lbvh_radix_histogram"), HISTOGRAM_BINDING_COUNT,
                   sizeof(RadixPassPush), {{RADIX_ITEMS_PER_INVOCATION_ID, kRadixItemsPerInvocation}}),
        scan_(ctx, "lbvh_radix_scan", embeddedShader("lbvh_radix_scan"), SCAN_BINDING_COUNT, sizeof(uint32_t)),
        scatter_(ctx, "lbvh_radix_scatter", embeddedShader("lbvh_radix_scatter"), SCATTER_BINDING_COUNT,
                 sizeof(RadixPassPush), {{RADIX_ITEMS_PER_INVOCATION_ID, kRadixItemsPerInvocation}}),
        keysScratch_(deviceBuffer(ctx, radixScratch(count).keys)),
        valuesScratch_(deviceBuffer(ctx, radixScratch(count).values)),
        digitOffsets_(deviceBuffer(ctx, radixScratch(count).digitOffsets)) {}

  // Records the sort of keys/values (count_ each); the result is in them.
  void record(vk::CommandList& cmd, const vk::Buffer& keys, const vk::Buffer& values) const {
    std::array<const vk::Buffer*, 2> keysIn{&keys, &keysScratch_}, valuesIn{&values, &valuesScratch_};
    const uint32_t entries = blocks_ * f32::RADIX_BUCKETS;
    for (uint32_t pass = 0; pass < f32::RADIX_PASSES; ++pass) {
      const vk::Buffer* keysFrom = keysIn[pass % 2];
      const vk::Buffer* valuesFrom = valuesIn[pass % 2];
      const RadixPassPush push{count_, pass};
      cmd.dispatch(histogram_,
                   vk::buffersAtBindings(HISTOGRAM_BINDING_COUNT, {{HISTOGRAM_KEYS_BINDING, keysFrom},
                                                                   {HISTOGRAM_DIGIT_COUNTS_BINDING, &digitOffsets_}}),
                   vk::pushConstants(push), blocks_);
      cmd.barrier();
      cmd.dispatch(scan_, vk::buffersAtBindings(SCAN_BINDING_COUNT, {{SCAN_VALUES_BINDING, &digitOffsets_}}),
                   vk::pushConstants(entries), 1);
      cmd.barrier();
      cmd.dispatch(scatter_,
                   vk::buffersAtBindings(SCATTER_BINDING_COUNT, {{SCATTER_KEYS_IN_BINDING, keysFrom},
                                                                 {SCATTER_VALUES_IN_BINDING, valuesFrom},
                                                                 {SCATTER_DIGIT_OFFSETS_BINDING, &digitOffsets_},
                                                                 {SCATTER_KEYS_OUT_BINDING, keysIn[1 - pass % 2]},
                                                                 {SCATTER_VALUES_OUT_BINDING, valuesIn[1 - pass % 2]}}),
                   vk::pushConstants(push), blocks_);
      cmd.barrier();
    }
  }

 private:
  uint32_t count_;
  uint32_t blocks_;
  vk::Kernel histogram_, scan_, scatter_;
  vk::Buffer keysScratch_, valuesScratch_, digitOffsets_;
};

// The level records before lbvh_node_levels.comp's first dispatch: the
// root (node 0) alone at level 0, no nodes below it yet.
std::vector<BvhLevelRecord> rootLevelRecords() {
  std::vector<BvhLevelRecord> levels(f32::BVH_MAX_INTERNAL_LEVELS, BvhLevelRecord{0, 1, 1, 0, 0});
  levels[0] = BvhLevelRecord{1, 1, 1, 1, 0};
  return levels;
}

// The nodes of trees of fewer than two segments, whose pieces are too few
// for the device passes to pay: buildLbvh's, uploaded as they are.
vk::Buffer uploadTinyTree(vk::Context& ctx, const HairCurves& curves, uint32_t maxLeafPieces, vk::ModelArrays arrays,
                          vk::ModelReads reads, uint32_t* nodeCount, uint32_t* referenceCount) {
  const Bvh bvh = buildLbvh(curveView(curves), maxLeafPieces);
  *nodeCount = uint32_t(bvh.nodes.size());
  *referenceCount = bvhLeafCount(bvh);
  vk::Buffer nodes = deviceBuffer(
      ctx, lbvhBuildBuffers(curves.segmentCount(), 0, curves.segmentCount(), bvh.nodes.size(), arrays).nodes,
      lbvhNodeUsage(arrays, reads));
  nodes.upload(bvh.nodes);
  return nodes;
}

}  // namespace

std::vector<vk::PlannedBuffer> LbvhBuildBuffers::building() const {
  std::vector<vk::PlannedBuffer> all = scratch;
  const std::vector<vk::PlannedBuffer> kept = bvh();
  all.insert(all.end(), kept.begin(), kept.end());
  return all;
}

uint64_t lbvhMostReferences(uint64_t segmentCount, uint32_t maxLeafPieces) {
  return segmentCount * maxLeafPieces;
}

LbvhBuildBuffers lbvhBuildBuffers(uint64_t segmentCount, uint64_t pointCount, uint64_t referenceCount,
                                  uint64_t wideNodeCount, vk::ModelArrays arrays) {
  if (wideNodeCount == kMostWideNodes) wideNodeCount = referenceCount < 2 ? referenceCount : referenceCount - 1;
  const bool byAddress = arrays == vk::ModelArrays::ByAddress;
  LbvhBuildBuffers buffers{{"bvh nodes", wideNodeCount * sizeof(BvhNodeRecord), byAddress},
                           {"segment points", pointCount * sizeof(glm::vec4), byAddress},
                           {"segment first points", segmentCount * 4},
                           {}};
  if (segmentCount < 2) return buffers;
  const RadixScratch sort = radixScratch(referenceCount);
  const BuildScratch build = buildScratch(segmentCount, referenceCount, arrays);
  buffers.scratch = {sort.keys,           sort.values,          sort.digitOffsets,     build.firstReferences,
                     build.binaryNodes,   build.referenceBoxes, build.referenceSegments, build.centroidBounds,
                     build.mortonKeys,    build.sortedReferences, build.levels,        build.levelNodes,
                     build.wideIndex};
  return buffers;
}

vk::ModelArrays lbvhModelArrays(const vk::MemoryLimits& limits, uint64_t segmentCount, uint64_t pointCount,
                                uint64_t referenceCount) {
  for (const vk::PlannedBuffer& buffer :
       lbvhBuildBuffers(segmentCount, pointCount, referenceCount, kMostWideNodes, vk::ModelArrays::ByAddress)
           .building()) {
    if (buffer.byAddress && buffer.bytes > limits.maxStorageBufferRange) return vk::ModelArrays::ByAddress;
  }
  return vk::ModelArrays::Bound;
}

vk::ModelReads lbvhModelReads(const vk::DeviceInfo& device, vk::ModelArrays arrays) {
  return device.type == VK_PHYSICAL_DEVICE_TYPE_CPU && arrays == vk::ModelArrays::Bound ? vk::ModelReads::Texel
                                                                                          : vk::ModelReads::Storage;
}

std::vector<uint32_t> traversalTexelBindings(vk::ModelReads reads, uint32_t nodesBinding) {
  if (reads == vk::ModelReads::Texel) return {nodesBinding};
  return {};
}

vk::BufferUsage lbvhNodeUsage(vk::ModelArrays arrays, vk::ModelReads reads) {
  if (arrays == vk::ModelArrays::ByAddress) return vk::BufferUsage::Addressed;
  return reads == vk::ModelReads::Texel ? vk::BufferUsage::StorageAndTexel : vk::BufferUsage::Storage;
}

Bvh GpuBvh::download() const {
  Bvh bvh;
  bvh.nodes = nodes.download<BvhNodeRecord>(nodeCount);
  return bvh;
}

GpuBvh buildLbvhOnGpu(vk::Context& ctx, const HairCurves& curves, vk::StageTimings* stages,
                      std::optional<vk::ModelArrays> requestedArrays, std::optional<vk::ModelReads> requestedReads,
                      uint32_t maxLeafPieces) {
  if (maxLeafPieces == 0 || (maxLeafPieces & (maxLeafPieces - 1)) != 0) {
    throw std::invalid_argument("GPU BVH build: " + std::to_string(maxLeafPieces) +
                                " leaves a segment is no power of two");
  }
  if (curves.segmentCount() > std::numeric_limits<uint32_t>::max() / 2) {
    throw vk::VulkanError("GPU BVH build: " + std::to_string(curves.segmentCount()) +
                          " segments do not fit 31-bit leaf indices");
  }
  if (requestedArrays == vk::ModelArrays::ByAddress && requestedReads == vk::ModelReads::Texel) {
    throw std::invalid_argument("GPU BVH build: texel reads of the nodes need bound model arrays, not by address");
  }
  const uint32_t count = uint32_t(curves.segmentCount());
  const uint64_t pointCount = curves.pointRadius.size();
  const uint32_t curveMode = curves.bvhCurveMode();
  const vk::MemoryLimits limits = vk::memoryLimitsOf(ctx);
  // Until the references are counted, the arrays and the memory check take
  // the fewest the build can make, one a segment.
  const auto arraysFor = [&](uint64_t references) {
    return requestedArrays.value_or(lbvhModelArrays(limits, count, pointCount, references));
  };
  vk::ModelArrays arrays = arraysFor(count);
  LbvhBuildBuffers planned = lbvhBuildBuffers(count, pointCount, count, kMostWideNodes, arrays);
  vk::checkMemoryPlan({{"device memory while building the BVH", planned.building()}}, limits);
  std::optional<vk::Buffer> points(deviceBuffer(ctx, planned.pointRadius));
  vk::Buffer firstPoints = deviceBuffer(ctx, planned.segmentFirstPoint);
  points->upload(curves.pointRadius);
  firstPoints.upload(curves.segmentFirstPoint);
  if (stages) stages->clear();
  if (count < 2) {
    const vk::ModelReads reads = requestedReads.value_or(lbvhModelReads(ctx.deviceInfo(), arrays));
    uint32_t nodeCount = 0, referenceCount = 0;
    vk::Buffer nodes = uploadTinyTree(ctx, curves, maxLeafPieces, arrays, reads, &nodeCount, &referenceCount);
    GpuBvh bvh{count, nodeCount, curveMode, arrays, reads, CurveFlattening{}, std::move(nodes), std::move(*points),
               std::move(firstPoints)};
    bvh.referenceCount = referenceCount;
    return bvh;
  }
  requireSubgroupArithmetic(ctx);

  // Submission 1: each segment's pieces and, scanned, its first reference;
  // the last entry is the reference count.
  const vk::Kernel pieces = elementKernel(ctx, "lbvh_segment_pieces", arrays, PIECES_BINDING_COUNT,
                                          {{LBVH_CURVE_MODE_ID, curveMode}, {LBVH_MAX_LEAF_PIECES_ID, maxLeafPieces}});
  // The exclusive scans (first references, wide-node marks); the sort's
  // one-workgroup scan serves, as its chunks stay short enough (a few
  // thousand entries per invocation for 4M segments or references).
  const vk::Kernel scan(ctx, "lbvh_radix_scan", embeddedShader("lbvh_radix_scan"), SCAN_BINDING_COUNT,
                        sizeof(uint32_t));
  vk::Buffer firstReferences = deviceBuffer(ctx, buildScratch(count, count, arrays).firstReferences);
  vk::StageTimings timings = ctx.run([&](vk::CommandList& cmd) {
    cmd.dispatch(pieces,
                 vk::buffersAtBindings(PIECES_BINDING_COUNT, {{PIECES_POINTS_BINDING, &*points},
                                                              {PIECES_FIRST_POINTS_BINDING, &firstPoints},
                                                              {PIECES_FIRST_REFERENCES_BINDING, &firstReferences}}),
                 vk::pushConstants(count), groupsFor(ctx, uint64_t(count) + 1, kElementLocalSize, "segment pieces"));
    cmd.barrier();
    cmd.dispatch(scan, vk::buffersAtBindings(SCAN_BINDING_COUNT, {{SCAN_VALUES_BINDING, &firstReferences}}),
                 vk::pushConstants(count + 1), 1);
    cmd.barrier();
    cmd.timestamp("segment pieces");
  });
  uint32_t referenceCount = 0;
  firstReferences.download(&referenceCount, sizeof(referenceCount), uint64_t(count) * 4);
  if (referenceCount > std::numeric_limits<uint32_t>::max() / 2) {
    throw vk::VulkanError("GPU BVH build: " + std::to_string(referenceCount) +
                          " references do not fit 31-bit leaf indices");
  }
  // Now exact: a model whose references take a model array past the
  // storage-buffer range has its points uploaded again, to be read by
  // address.
  const vk::ModelArrays counted = arraysFor(referenceCount);
  if (counted != arrays) {
    arrays = counted;
    points.reset();
    points.emplace(
        deviceBuffer(ctx, lbvhBuildBuffers(count, pointCount, referenceCount, kMostWideNodes, arrays).pointRadius));
    points->upload(curves.pointRadius);
  }
  const vk::ModelReads reads = requestedReads.value_or(lbvhModelReads(ctx.deviceInfo(), arrays));
  if (arrays == vk::ModelArrays::ByAddress && reads == vk::ModelReads::Texel) {
    throw std::invalid_argument("GPU BVH build: texel reads of the nodes need bound model arrays, not by address");
  }
  planned = lbvhBuildBuffers(count, pointCount, referenceCount, kMostWideNodes, arrays);
  vk::checkMemoryPlan({{"device memory while building the BVH", planned.building()}}, limits);

  const uint32_t binaryNodeCount = referenceCount - 1;
  const uint32_t segmentGroups = groupsFor(ctx, count, kElementLocalSize, "segment passes");
  const uint32_t referenceGroups = groupsFor(ctx, referenceCount, kElementLocalSize, "reference passes");
  const vk::Kernel bounds =
      elementKernel(ctx, "lbvh_segment_bounds", arrays, BOUNDS_BINDING_COUNT, {{LBVH_CURVE_MODE_ID, curveMode}});
  const vk::Kernel morton = elementKernel(ctx, "lbvh_morton_codes", arrays, MORTON_BINDING_COUNT);
  const vk::Kernel hierarchy = elementKernel(ctx, "lbvh_hierarchy", arrays, HIERARCHY_BINDING_COUNT);
  const vk::Kernel nodeLevels = elementKernel(ctx, "lbvh_node_levels", arrays, LEVELS_BINDING_COUNT);
  const vk::Kernel nodeBoxes = elementKernel(ctx, "lbvh_node_boxes", arrays, BOXES_BINDING_COUNT);
  const vk::Kernel wideMarks = elementKernel(ctx, "lbvh_wide_marks", arrays, MARKS_BINDING_COUNT);
  const vk::Kernel wideNodes = elementKernel(ctx, "lbvh_wide_nodes", arrays, WIDE_BINDING_COUNT);
  const RadixSorter sorter(ctx, referenceCount);

  const BuildScratch scratch = buildScratch(count, referenceCount, arrays);
  vk::Buffer binaryNodes = deviceBuffer(ctx, scratch.binaryNodes);
  vk::Buffer referenceBoxes = deviceBuffer(ctx, scratch.referenceBoxes);
  vk::Buffer referenceSegments = deviceBuffer(ctx, scratch.referenceSegments);
  vk::Buffer centroidBounds = deviceBuffer(ctx, scratch.centroidBounds);
  vk::Buffer keys = deviceBuffer(ctx, scratch.mortonKeys);
  vk::Buffer sortedReferences = deviceBuffer(ctx, scratch.sortedReferences);
  vk::Buffer levels = deviceBuffer(ctx, scratch.levels, vk::BufferUsage::StorageAndIndirectArgs);
  vk::Buffer levelNodes = deviceBuffer(ctx, scratch.levelNodes);
  vk::Buffer wideIndex = deviceBuffer(ctx, scratch.wideIndex);
  // The identities of min (lo) and max (hi) as order-preserving uints.
  const std::array<uint32_t, 6> emptyBounds{0xFFFFFFFFu, 0xFFFFFFFFu, 0xFFFFFFFFu, 0u, 0u, 0u};
  centroidBounds.upload(emptyBounds);
  levels.upload(rootLevelRecords());
  levelNodes.upload(std::array<uint32_t, 1>{0});

  // The per-level passes' buffers, the same for every level.
  const auto levelsBindings = vk::buffersAtBindings(LEVELS_BINDING_COUNT, {{LEVELS_BINARY_NODES_BINDING, &binaryNodes},
                                                                           {LEVELS_LEVELS_BINDING, &levels},
                                                                           {LEVELS_LEVEL_NODES_BINDING, &levelNodes}});
  const auto boxesBindings =
      vk::buffersAtBindings(BOXES_BINDING_COUNT, {{BOXES_REFERENCE_BOXES_BINDING, &referenceBoxes},
                                                  {BOXES_BINARY_NODES_BINDING, &binaryNodes},
                                                  {BOXES_LEVELS_BINDING, &levels},
                                                  {BOXES_LEVEL_NODES_BINDING, &levelNodes},
                                                  {BOXES_REFERENCE_SEGMENTS_BINDING, &referenceSegments}});
  const auto marksBindings = vk::buffersAtBindings(MARKS_BINDING_COUNT, {{MARKS_BINARY_NODES_BINDING, &binaryNodes},
                                                                         {MARKS_LEVELS_BINDING, &levels},
                                                                         {MARKS_LEVEL_NODES_BINDING, &levelNodes},
                                                                         {MARKS_WIDE_INDEX_BINDING, &wideIndex}});
  const vk::StageTimings treeTimings = ctx.run([&](vk::CommandList& cmd) {
    cmd.fill(binaryNodes, 0);  // reserved words stay 0, as in buildLbvh
    cmd.fill(wideIndex, 0);
    cmd.barrier();
    cmd.dispatch(bounds,
                 vk::buffersAtBindings(BOUNDS_BINDING_COUNT,
                                       {{BOUNDS_POINTS_BINDING, &*points},
                                        {BOUNDS_FIRST_POINTS_BINDING, &firstPoints},
                                        {BOUNDS_FIRST_REFERENCES_BINDING, &firstReferences},
                                        {BOUNDS_REFERENCE_BOXES_BINDING, &referenceBoxes},
                                        {BOUNDS_REFERENCE_SEGMENTS_BINDING, &referenceSegments},
                                        {BOUNDS_CENTROID_BOUNDS_BINDING, &centroidBounds}}),
                 vk::pushConstants(count), segmentGroups);
    cmd.barrier();
    cmd.timestamp("reference bounds");
    const auto push = vk::pushConstants(referenceCount);
    cmd.dispatch(morton,
                 vk::buffersAtBindings(MORTON_BINDING_COUNT, {{MORTON_REFERENCE_BOXES_BINDING, &referenceBoxes},
                                                              {MORTON_CENTROID_BOUNDS_BINDING, &centroidBounds},
                                                              {MORTON_KEYS_BINDING, &keys},
                                                              {MORTON_REFERENCES_BINDING, &sortedReferences}}),
                 push, referenceGroups);
    cmd.barrier();
    cmd.timestamp("morton codes");
    sorter.record(cmd, keys, sortedReferences);
    cmd.timestamp("radix sort");
    cmd.dispatch(hierarchy,
                 vk::buffersAtBindings(HIERARCHY_BINDING_COUNT, {{HIERARCHY_KEYS_BINDING, &keys},
                                                                 {HIERARCHY_REFERENCES_BINDING, &sortedReferences},
                                                                 {HIERARCHY_BINARY_NODES_BINDING, &binaryNodes}}),
                 push, referenceGroups);
    cmd.barrier();
    cmd.timestamp("karras hierarchy");
    // A dispatch per possible level, those below the tree's depth empty: the
    // depth is known only on the device, and an empty dispatch costs little.
    // The deepest level's nodes have only leaves, so none lists below it.
    for (uint32_t level = 0; level + 1 < f32::BVH_MAX_INTERNAL_LEVELS; ++level) {
      cmd.dispatchIndirect(nodeLevels, levelsBindings, vk::pushConstants(level), levels,
                           level * sizeof(BvhLevelRecord));
      cmd.barrier();
    }
    cmd.timestamp("node levels");
    for (uint32_t level = f32::BVH_MAX_INTERNAL_LEVELS; level-- > 0;) {
      cmd.dispatchIndirect(nodeBoxes, boxesBindings, vk::pushConstants(level), levels,
                           level * sizeof(BvhLevelRecord));
      cmd.barrier();
    }
    cmd.timestamp("bottom-up boxes");
    for (uint32_t level = 0; level < f32::BVH_MAX_INTERNAL_LEVELS; ++level) {
      cmd.dispatchIndirect(wideMarks, marksBindings, vk::pushConstants(level), levels,
                           level * sizeof(BvhLevelRecord));
      cmd.barrier();
    }
    cmd.dispatch(scan, vk::buffersAtBindings(SCAN_BINDING_COUNT, {{SCAN_VALUES_BINDING, &wideIndex}}),
                 vk::pushConstants(binaryNodeCount + 1), 1);
    cmd.barrier();
    cmd.timestamp("wide-node marks");
  });
  timings.insert(timings.end(), treeTimings.begin(), treeTimings.end());
  uint32_t wideCount = 0;
  wideIndex.download(&wideCount, sizeof(wideCount), uint64_t(binaryNodeCount) * 4);
  vk::Buffer nodes = deviceBuffer(ctx, lbvhBuildBuffers(count, pointCount, referenceCount, wideCount, arrays).nodes,
                                  lbvhNodeUsage(arrays, reads));
  const vk::StageTimings encodeTimings = ctx.run([&](vk::CommandList& cmd) {
    cmd.dispatch(wideNodes,
                 vk::buffersAtBindings(WIDE_BINDING_COUNT, {{WIDE_BINARY_NODES_BINDING, &binaryNodes},
                                                            {WIDE_WIDE_INDEX_BINDING, &wideIndex},
                                                            {WIDE_NODES_BINDING, &nodes}}),
                 vk::pushConstants(binaryNodeCount),
                 groupsFor(ctx, binaryNodeCount, kElementLocalSize, "wide nodes"));
    cmd.barrier();
    cmd.timestamp("wide nodes");
  });
  timings.insert(timings.end(), encodeTimings.begin(), encodeTimings.end());
  if (stages) *stages = timings;
  GpuBvh bvh{count, wideCount, curveMode, arrays, reads, CurveFlattening{}, std::move(nodes), std::move(*points),
             std::move(firstPoints)};
  bvh.referenceCount = referenceCount;
  return bvh;
}

void radixSortPairsOnGpu(vk::Context& ctx, std::vector<uint32_t>& keys, std::vector<uint32_t>& values) {
  if (keys.size() != values.size()) {
    throw std::invalid_argument("radixSortPairsOnGpu: " + std::to_string(keys.size()) + " keys but " +
                                std::to_string(values.size()) + " values");
  }
  if (keys.empty()) return;
  const uint32_t count = uint32_t(keys.size());
  vk::Buffer keyBuffer = deviceBuffer(ctx, {"radix sort keys", uint64_t(count) * 4});
  vk::Buffer valueBuffer = deviceBuffer(ctx, {"radix sort values", uint64_t(count) * 4});
  keyBuffer.upload(keys);
  valueBuffer.upload(values);
  requireSubgroupArithmetic(ctx);
  const RadixSorter sorter(ctx, count);
  ctx.run([&](vk::CommandList& cmd) { sorter.record(cmd, keyBuffer, valueBuffer); });
  keyBuffer.download(keys.data(), uint64_t(count) * 4);
  valueBuffer.download(values.data(), uint64_t(count) * 4);
}

}  // namespace hairvk
