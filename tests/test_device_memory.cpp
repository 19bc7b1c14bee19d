// The GPU renderer's device memory plan (gpuRendererMemoryPlan,
// vk::checkMemoryPlan; docs/renderer.md): its peak is the peak the context
// measures for every scene, and a buffer or phase over one of the device's
// limits is refused naming the buffer, the limit and the excess before
// anything is allocated.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/gpu_lbvh.h"
#include "render/gpu_renderer.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "run_command.h"
#include "vk_test_fixture.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;

using DeviceMemoryPlan = test::VulkanTest;

// The plan leaves out staging buffers, which only devices whose device-local
// memory is not mappable use.
bool deviceLocalMemoryIsMappable(const vk::Context& ctx) {
  const VkPhysicalDeviceMemoryProperties& memory = ctx.memoryProperties();
  for (uint32_t i = 0; i < memory.memoryTypeCount; ++i)
    if (memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)
      return memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
  return false;
}

// Every scene of scenes/ at 8x8, with a pool small enough that the BVH
// build is the peak for the hair scenes and one large enough that rendering
// is, and with the small pool again with the model arrays read by address
// (their address records planned too): the planned peak is the measured one
// to the byte (lavapipe rounds no buffer up).
TEST_F(DeviceMemoryPlan, PlannedPeakIsTheMeasuredPeakForEveryScene) {
  if (!deviceLocalMemoryIsMappable(ctx())) GTEST_SKIP() << "uploads here use staging buffers, which the plan omits";
  if (!ctx().hasBufferDeviceAddress()) GTEST_SKIP() << "no bufferDeviceAddress on " << ctx().deviceInfo().name;
  bool buildPhasePeaked = false, renderPhasePeaked = false;
  for (const fs::directory_entry& entry : fs::directory_iterator(HAIRVK_SCENES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    Scene scene = loadScene(entry.path().string());
    scene.camera.width = scene.camera.height = 8;
    const RenderScene renderScene = buildRenderScene(scene);
    for (const auto& [pool, arrays] : {std::pair{64u, vk::ModelArrays::Bound}, std::pair{16384u, vk::ModelArrays::Bound},
                                       std::pair{64u, vk::ModelArrays::ByAddress}}) {
      ASSERT_EQ(ctx().deviceBytesInUse(), 0u);
      GpuRenderOptions options;
      options.settings.poolSize = pool;
      options.settings.modelArrays = arrays;
      const GpuRender render = renderGpu(ctx(), renderScene, scene.camera, scene.integrator, options);
      EXPECT_EQ(render.plannedPeakDeviceBytes, render.peakDeviceBytes)
          << entry.path() << ", pool " << pool << (arrays == vk::ModelArrays::ByAddress ? ", by address" : "");
      // Before the build the plan counts kSplitLeafPieces references a
      // segment and one wide node per binary node: its BVH buffers are those
      // of that many, the rest as built (the tree is the host renderer's).
      const std::vector<vk::MemoryPhase> phases =
          gpuRendererMemoryPlan(renderScene, scene.integrator, options.settings, vk::memoryLimitsOf(ctx()));
      ASSERT_EQ(phases.size(), 2u);
      const uint64_t segments = renderScene.geometry.hairCurves.segmentCount(),
                     points = renderScene.geometry.hairCurves.pointRadius.size();
      const Bvh& built = renderScene.geometry.hostBvh();
      const auto bytes = [](const std::vector<vk::PlannedBuffer>& buffers) {
        uint64_t total = 0;
        for (const vk::PlannedBuffer& buffer : buffers) total += buffer.bytes;
        return total;
      };
      const LbvhBuildBuffers most =
          lbvhBuildBuffers(segments, points, lbvhMostReferences(segments, kSplitLeafPieces), kMostWideNodes, arrays);
      const LbvhBuildBuffers exact =
          lbvhBuildBuffers(segments, points, bvhLeafCount(built), built.nodes.size(), arrays);
      const uint64_t buildPhase = phases[0].bytes() - bytes(most.building()) + bytes(exact.building()),
                     renderPhase = phases[1].bytes() - bytes(most.bvh()) + bytes(exact.bvh());
      EXPECT_EQ(std::max(buildPhase, renderPhase), render.plannedPeakDeviceBytes) << entry.path() << ", pool " << pool;
      (buildPhase > renderPhase ? buildPhasePeaked : renderPhasePeaked) = true;
    }
  }
  EXPECT_TRUE(buildPhasePeaked) << "no scene's peak was the BVH build's";
  EXPECT_TRUE(renderPhasePeaked) << "no scene's peak was rendering's";
}

// A pool whose hit buffer (64 bytes a path) is 1.25x maxStorageBufferRange
// (128 MiB on lavapipe: "path hits: 160.0 MiB exceeds maxStorageBufferRange
// 128.0 MiB by 32.0 MiB") is refused by the GpuRenderer before it allocates
// anything, and by `hairvk render` with exit 3 and nothing written.
TEST_F(DeviceMemoryPlan, PoolOverStorageBufferRangeIsRefusedBeforeAnyAllocation) {
  const uint64_t limit = ctx().limits().maxStorageBufferRange;
  const uint64_t pool = (limit + limit / 4) / 64;
  if (pool > uint64_t(ctx().limits().maxComputeWorkGroupCount[0]) * 64)
    GTEST_SKIP() << "a pool of " << pool << " paths exceeds one dispatch here";
  const std::string expected = "path hits: " + vk::formatBytes(pool * 64) + " exceeds maxStorageBufferRange " +
                               vk::formatBytes(limit) + " by " + vk::formatBytes(pool * 64 - limit);
  Scene scene = loadScene(HAIRVK_SCENES_DIR "/furnace.json");
  scene.camera.width = scene.camera.height = 4;
  const RenderScene renderScene = buildRenderScene(scene);
  GpuRendererSettings settings;
  settings.poolSize = uint32_t(pool);
  ctx().resetPeakDeviceBytes();
  try {
    GpuRenderer renderer(ctx(), renderScene, scene.camera, scene.integrator, settings);
    FAIL() << "no error for a pool of " << pool << " paths";
  } catch (const vk::VulkanError& error) {
    EXPECT_EQ(std::string(error.what()), expected);
  }
  EXPECT_EQ(ctx().peakDeviceBytes(), 0u) << "allocated before the check";

  test::TemporaryDirectory directory;
  const fs::path output = directory.path() / "out.exr";
  const test::RunResult run = test::runCommand(
      HAIRVK_BINARY,
      {"render", HAIRVK_SCENES_DIR "/furnace.json", "-o", output.string(), "--res", "4x4", "--spp", "1", "--device",
       "gpu", "--pool", std::to_string(pool)},
      {}, directory);
  EXPECT_EQ(run.status, 3) << run.err;
  EXPECT_EQ(run.err, "hairvk: Vulkan error: " + expected + "\n");
  EXPECT_FALSE(fs::exists(output));
}

// A model whose planned nodes (before the build, at most one 64-byte wide
// node per segment) are 1.25x the device's maxStorageBufferRange (planned
// without the model, never allocated) has its model arrays read by address:
// they pass the buffer limits where the device has bufferDeviceAddress, and
// are refused naming the node buffer and the missing feature where it has
// not; a maxMemoryAllocationSize under them is named. One whose nodes are
// 1.25x maxMemoryAllocationSize is refused naming the first limit it meets.
TEST_F(DeviceMemoryPlan, BvhNodesBeyondStorageBufferRangeAreReadByAddress) {
  const vk::MemoryLimits limits = vk::memoryLimitsOf(ctx());
  vk::MemoryLimits roomyHeap = limits;
  roomyHeap.deviceLocalHeapBytes = ~uint64_t(0);
  roomyHeap.bufferDeviceAddress = true;
  const auto buildPhase = [&](uint64_t nodeBytes) {
    const uint64_t segments = nodeBytes / 64 + 1, points = nodeBytes / 64 + 2;
    const vk::ModelArrays arrays = lbvhModelArrays(limits, segments, points, segments);
    EXPECT_EQ(arrays, vk::ModelArrays::ByAddress);
    const LbvhBuildBuffers build = lbvhBuildBuffers(segments, points, segments, kMostWideNodes, arrays);
    EXPECT_EQ(build.nodes.bytes, nodeBytes);
    EXPECT_TRUE(build.nodes.byAddress);
    EXPECT_FALSE(build.segmentFirstPoint.byAddress);
    return std::vector<vk::MemoryPhase>{{"device memory while building the BVH", build.building()}};
  };
  const uint64_t range = limits.maxStorageBufferRange;
  const uint64_t overRange = (range + range / 4) / 64 * 64;
  if (overRange < limits.maxMemoryAllocationSize) {
    EXPECT_NO_THROW(vk::checkMemoryPlan(buildPhase(overRange), roomyHeap));
    vk::MemoryLimits withoutAddresses = roomyHeap;
    withoutAddresses.bufferDeviceAddress = false;
    // The scratch's binary nodes, listed first, are as large as the nodes.
    const uint64_t binaryNodeBytes = overRange;
    try {
      vk::checkMemoryPlan(buildPhase(overRange), withoutAddresses);
      FAIL() << "no error without bufferDeviceAddress";
    } catch (const vk::VulkanError& error) {
      EXPECT_EQ(std::string(error.what()),
                "bvh binary nodes (build scratch): " + vk::formatBytes(binaryNodeBytes) +
                    " exceeds maxStorageBufferRange " + vk::formatBytes(range) + " by " +
                    vk::formatBytes(binaryNodeBytes - range) +
                    ", and the device lacks the Vulkan 1.2 feature bufferDeviceAddress through which larger arrays "
                    "are read");
    }
  }

  // With a maxMemoryAllocationSize 64 bytes under those nodes (made up).
  vk::MemoryLimits smallAllocations = roomyHeap;
  smallAllocations.maxMemoryAllocationSize = overRange - 64;
  try {
    vk::checkMemoryPlan(buildPhase(overRange), smallAllocations);
    FAIL() << "no error for " << overRange << " bytes of nodes";
  } catch (const vk::VulkanError& error) {
    EXPECT_EQ(std::string(error.what()), "bvh binary nodes (build scratch): " + vk::formatBytes(overRange) +
                                             " exceeds maxMemoryAllocationSize " +
                                             vk::formatBytes(overRange - 64) + " by 64 B");
  }

  // Nodes of 1.25x maxMemoryAllocationSize (2 GiB on lavapipe: 42M segments)
  // on the real device: the first limit such a model meets is that of the
  // arrays of uints, still bound (the sort's 4-byte keys over
  // maxStorageBufferRange past 33.5M segments on lavapipe).
  const uint64_t nodeBytes = (limits.maxMemoryAllocationSize + limits.maxMemoryAllocationSize / 4) / 64 * 64;
  const uint64_t keyBytes = (nodeBytes / 64 + 1) * 4;
  ASSERT_GT(keyBytes, range);
  try {
    vk::checkMemoryPlan(buildPhase(nodeBytes), roomyHeap);
    FAIL() << "no error for " << nodeBytes << " bytes of nodes";
  } catch (const vk::VulkanError& error) {
    EXPECT_EQ(std::string(error.what()), "radix sort keys (scratch): " + vk::formatBytes(keyBytes) +
                                             " exceeds maxStorageBufferRange " + vk::formatBytes(range) + " by " +
                                             vk::formatBytes(keyBytes - range));
  }
}

// The model arrays of a model that fits stay bound: descriptors are faster.
TEST_F(DeviceMemoryPlan, ModelArraysOfAModelThatFitsAreBound) {
  const vk::MemoryLimits limits = vk::memoryLimitsOf(ctx());
  // Binary nodes of 64 bytes a segment are the first to reach the range.
  // With split references the references count, not the segments.
  const uint64_t fitting = limits.maxStorageBufferRange / 64;
  EXPECT_EQ(lbvhModelArrays(limits, fitting, fitting + 1, fitting), vk::ModelArrays::Bound);
  EXPECT_EQ(lbvhModelArrays(limits, fitting + 2, fitting + 3, fitting + 2), vk::ModelArrays::ByAddress);
  EXPECT_EQ(lbvhModelArrays(limits, fitting / 4, fitting / 4 + 1, fitting), vk::ModelArrays::Bound);
  EXPECT_EQ(lbvhModelArrays(limits, fitting / 4, fitting / 4 + 1, fitting + 2), vk::ModelArrays::ByAddress);
  const LbvhBuildBuffers build = lbvhBuildBuffers(fitting, fitting + 1, fitting, kMostWideNodes,
                                                  lbvhModelArrays(limits, fitting, fitting + 1, fitting));
  for (const vk::PlannedBuffer& buffer : build.building()) EXPECT_FALSE(buffer.byAddress) << buffer.name;
}

// `hairvk render --device gpu` of a scene whose hair (32,769 straight
// strands of 65 points, 2.1M segments: the model of
// GpuGeometryTest.BuildAndTraceBeyondStorageBufferRange) has BVH build
// buffers over lavapipe's 128 MiB maxStorageBufferRange, at 8x8 and 1 spp:
// it renders (exit 0, the image written) with its model arrays read by
// address, and its peak device memory is the planned one.
TEST_F(DeviceMemoryPlan, RendersAModelBeyondStorageBufferRange) {
  if (!deviceLocalMemoryIsMappable(ctx())) GTEST_SKIP() << "uploads here use staging buffers, which the plan omits";
  if (ctx().limits().maxStorageBufferRange != 128u << 20)
    GTEST_SKIP() << "the model is sized for a 128 MiB maxStorageBufferRange";
  test::TemporaryDirectory directory;
  const fs::path scenePath = directory.path() / "big.json";
  std::ofstream(scenePath) << R"({
    "camera": {"look_at": {"eye": [0, -0.3, 2.4], "target": [0, -0.55, 0], "up": [0, 1, 0]}, "vfov_deg": 40,
               "resolution": [8, 8]},
    "film": {"output": "big.exr", "spp": 1, "seed": 1},
    "integrator": {"max_depth": 4, "rr_start": 2},
    "lights": [{"type": "directional", "direction": [0.4, 0.8, 0.6], "irradiance": [3, 2.9, 2.7]}],
    "materials": {"blond": {"type": "hair", "eta": 1.55, "beta_m": 0.25, "beta_n": 0.3, "alpha_deg": 2,
                            "melanin": {"eumelanin": 0.3, "pheomelanin": 0.15}}},
    "objects": [{"type": "hair", "material": "blond",
                 "generator": {"type": "straight", "strands": 32769, "points_per_strand": 65, "length": 1.0,
                               "root_radius": 0.004, "tip_radius": 0.002, "randomness": 0.3, "seed": 5}}]
  })";
  const Scene scene = loadScene(scenePath.string());
  const std::vector<vk::MemoryPhase> phases =
      gpuRendererMemoryPlan(buildRenderScene(scene), scene.integrator, GpuRendererSettings{}, vk::memoryLimitsOf(ctx()));
  uint64_t largest = 0;
  bool byAddress = false;
  for (const vk::MemoryPhase& phase : phases) {
    for (const vk::PlannedBuffer& buffer : phase.buffers) {
      largest = std::max<uint64_t>(largest, buffer.bytes);
      byAddress = byAddress || buffer.byAddress;
    }
  }
  ASSERT_GT(largest, ctx().limits().maxStorageBufferRange);
  EXPECT_TRUE(byAddress);

  const fs::path output = directory.path() / "out.exr";
  const test::RunResult run = test::runCommand(
      HAIRVK_BINARY, {"render", scenePath.string(), "-o", output.string(), "--device", "gpu", "--stats"}, {}, directory);
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(fs::exists(output));
  const std::string stats = run.out + run.err;
  const size_t line = stats.find("peak device memory ");
  ASSERT_NE(line, std::string::npos) << stats;
  const std::string peak = stats.substr(line, stats.find('\n', line) - line);
  const size_t open = peak.find('('), semicolon = peak.find(" bytes; planned ");
  ASSERT_NE(semicolon, std::string::npos) << peak;
  EXPECT_EQ(peak.substr(open + 1, semicolon - open - 1),
            peak.substr(semicolon + 16, peak.find(" bytes)") - semicolon - 16)) << peak;
}

// The other two limits, on a real scene's plan with made-up limits: a buffer
// over maxMemoryAllocationSize, and the heap, which must hold the larger
// phase, not the sum of both (the build's scratch is freed before the
// renderer's buffers are made).
TEST(DeviceMemoryLimits, AllocationSizeAndHeapAreChecked) {
  Scene scene = loadScene(HAIRVK_SCENES_DIR "/furball.json");
  const RenderScene renderScene = buildRenderScene(scene);
  GpuRendererSettings settings;
  settings.poolSize = 1u << 16;
  const vk::MemoryLimits unbounded{1ull << 40, 1ull << 40, 1ull << 40};
  const std::vector<vk::MemoryPhase> phases = gpuRendererMemoryPlan(renderScene, scene.integrator, settings, unbounded);
  const uint64_t peak = vk::peakBytes(phases);
  ASSERT_EQ(peak, std::max(phases[0].bytes(), phases[1].bytes()));
  const vk::MemoryLimits roomy{1ull << 40, 1ull << 40, peak};
  EXPECT_NO_THROW(vk::checkMemoryPlan(phases, roomy));
  EXPECT_LT(peak, phases[0].bytes() + phases[1].bytes());

  vk::MemoryLimits smallHeap = roomy;
  smallHeap.deviceLocalHeapBytes = peak - 1;
  const vk::MemoryPhase& largest = phases[0].bytes() == peak ? phases[0] : phases[1];
  try {
    vk::checkMemoryPlan(phases, smallHeap);
    FAIL() << "no error for a heap of " << peak - 1 << " bytes";
  } catch (const vk::VulkanError& error) {
    EXPECT_EQ(std::string(error.what()), largest.name + ": " + vk::formatBytes(peak) + " exceeds the device-local heap " +
                                             vk::formatBytes(peak - 1) + " by 1 B");
  }

  // The first of the largest buffers is the one named.
  const vk::PlannedBuffer* largestBuffer = &phases[0].buffers[0];
  for (const vk::MemoryPhase& phase : phases)
    for (const vk::PlannedBuffer& buffer : phase.buffers)
      if (buffer.bytes > largestBuffer->bytes) largestBuffer = &buffer;
  vk::MemoryLimits smallAllocations = roomy;
  smallAllocations.maxMemoryAllocationSize = largestBuffer->bytes;
  EXPECT_NO_THROW(vk::checkMemoryPlan(phases, smallAllocations));
  smallAllocations.maxMemoryAllocationSize -= 1;
  try {
    vk::checkMemoryPlan(phases, smallAllocations);
    FAIL() << "no error for maxMemoryAllocationSize " << smallAllocations.maxMemoryAllocationSize;
  } catch (const vk::VulkanError& error) {
    EXPECT_EQ(std::string(error.what()), largestBuffer->name + ": " + vk::formatBytes(largestBuffer->bytes) +
                                             " exceeds maxMemoryAllocationSize " +
                                             vk::formatBytes(largestBuffer->bytes - 1) + " by 1 B");
  }
}

}  // namespace
}  // namespace hairvk
