// The GPU renderer's device memory plan (gpuRendererMemoryPlan,
// vk::checkMemoryPlan; docs/renderer.md): its peak is the peak the context
// measures for every scene, and a buffer or phase over one of the device's
// limits is refused naming the buffer, the limit and the excess before
// anything is allocated.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/gpu_lbvh.h"
#include "render/gpu_renderer.h"
#include "render/render_scene.h"
#include "render/scene.h"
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
// is: the planned peak is the measured one to the byte (lavapipe rounds no
// buffer up).
TEST_F(DeviceMemoryPlan, PlannedPeakIsTheMeasuredPeakForEveryScene) {
  if (!deviceLocalMemoryIsMappable(ctx())) GTEST_SKIP() << "uploads here use staging buffers, which the plan omits";
  bool buildPhasePeaked = false, renderPhasePeaked = false;
  for (const fs::directory_entry& entry : fs::directory_iterator(HAIRVK_SCENES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    Scene scene = loadScene(entry.path().string());
    scene.camera.width = scene.camera.height = 8;
    const RenderScene renderScene = buildRenderScene(scene);
    for (uint32_t pool : {64u, 16384u}) {
      ASSERT_EQ(ctx().deviceBytesInUse(), 0u);
      GpuRenderOptions options;
      options.settings.poolSize = pool;
      const GpuRender render = renderGpu(ctx(), renderScene, scene.camera, scene.integrator, options);
      EXPECT_EQ(render.plannedPeakDeviceBytes, render.peakDeviceBytes) << entry.path() << ", pool " << pool;
      // Before the build the plan counts one wide node per binary node.
      const std::vector<vk::MemoryPhase> phases = gpuRendererMemoryPlan(renderScene, scene.integrator, options.settings);
      ASSERT_EQ(phases.size(), 2u);
      const uint64_t segments = renderScene.hairCurves.segmentCount();
      const uint64_t builtNodes = buildLbvh(curveView(renderScene.hairCurves)).nodes.size();
      const uint64_t mostNodes = segments < 2 ? segments : segments - 1;
      EXPECT_EQ(vk::peakBytes(phases), render.plannedPeakDeviceBytes + (mostNodes - builtNodes) * sizeof(BvhNodeRecord))
          << entry.path() << ", pool " << pool;
      (phases[0].bytes() > phases[1].bytes() ? buildPhasePeaked : renderPhasePeaked) = true;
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

// The BVH of a model whose planned nodes (before the build, at most one
// 64-byte wide node per segment) are 1.25x the real
// device's maxStorageBufferRange: planned without the model, refused naming
// the node buffer.
TEST_F(DeviceMemoryPlan, BvhNodesOverStorageBufferRangeAreRefused) {
  const vk::MemoryLimits limits = vk::memoryLimitsOf(ctx());
  const uint64_t nodeBytes = (limits.maxStorageBufferRange + limits.maxStorageBufferRange / 4) / 64 * 64;
  const LbvhBuildBuffers build = lbvhBuildBuffers(nodeBytes / 64 + 1, nodeBytes / 64 + 2);
  ASSERT_EQ(build.nodes.bytes, nodeBytes);
  std::vector<vk::PlannedBuffer> buffers = build.bvh();
  buffers.insert(buffers.end(), build.scratch.begin(), build.scratch.end());
  try {
    vk::checkMemoryPlan({{"device memory while building the BVH", buffers}}, limits);
    FAIL() << "no error for " << nodeBytes << " bytes of nodes";
  } catch (const vk::VulkanError& error) {
    EXPECT_EQ(std::string(error.what()), "bvh nodes: " + vk::formatBytes(nodeBytes) + " exceeds maxStorageBufferRange " +
                                             vk::formatBytes(limits.maxStorageBufferRange) + " by " +
                                             vk::formatBytes(nodeBytes - limits.maxStorageBufferRange));
  }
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
  const std::vector<vk::MemoryPhase> phases = gpuRendererMemoryPlan(renderScene, scene.integrator, settings);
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
