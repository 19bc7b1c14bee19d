// The GPU wavefront renderer: the white furnace converges as on the CPU, a
// GPU image agrees with the CPU reference within their noise, and every
// scene in scenes/ renders without NaN or Inf.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "render/render_scene.h"
#include "render/scene.h"
#include "render_test_support.h"
#include "vk_test_fixture.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;

// The furnace test of test_render_cpu.cpp (test::expectFurnaceConverges) at
// fewer samples (lavapipe traces ~0.1 M rays/s), with a pool much smaller
// than a pass's paths, so one pass spans several chunks.
class GpuWhiteFurnace : public test::VulkanTest, public ::testing::WithParamInterface<bool> {};

TEST_P(GpuWhiteFurnace, EveryPixelConvergesToTheEnvironment) {
  const Scene scene = test::whiteFurnaceScene(HAIRVK_SCENES_DIR "/furnace.json", GetParam(), test::freshTestDirectory());
  GpuRenderOptions options;
  options.spp = 96;
  options.seed = 12345;
  options.poolSize = 5000;
  const Film film = renderGpu(ctx(), buildRenderScene(scene), scene.camera, scene.integrator, options).film;
  ASSERT_EQ(film.samplesPerPixel, options.spp);
  test::expectFurnaceConverges(film);
}

INSTANTIATE_TEST_SUITE_P(Environments, GpuWhiteFurnace, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "EnvironmentMap" : "Constant"; });

// GPU and CPU images of one scene at equal spp with different seeds agree
// within their noise (test::compareImages).
class GpuMatchesCpu : public test::VulkanTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(GpuMatchesCpu, ImageAgreesWithinTheNoise) {
  Scene scene = loadScene(std::string(HAIRVK_SCENES_DIR "/") + GetParam() + ".json");
  scene.camera.width = scene.camera.height = 16;
  const RenderScene renderScene = buildRenderScene(scene);
  constexpr uint32_t kSpp = 256;
  GpuRenderOptions gpuOptions;
  gpuOptions.spp = kSpp;
  gpuOptions.seed = 7;
  const Film gpu = renderGpu(ctx(), renderScene, scene.camera, scene.integrator, gpuOptions).film;
  CpuRenderOptions cpuOptions;
  cpuOptions.spp = kSpp;
  cpuOptions.seed = 8;
  const Film cpu = renderCpu(renderScene, scene.camera, scene.integrator, cpuOptions).film;
  ASSERT_EQ(gpu.samplesPerPixel, kSpp);

  const test::ImageComparison comparison = test::compareImages(gpu, cpu);
  ASSERT_GT(comparison.noisyChannels, gpu.sum.size()) << "the hair should cover much of the image";
  EXPECT_TRUE(comparison.agrees()) << comparison;
  std::printf("gpu vs cpu: %zu noisy pixel channels, largest |z| %.2f (limit %.2f), summed z %.2f\n",
              comparison.noisyChannels, comparison.largestZ, comparison.zLimit, comparison.summedZ);
}

// Every scene in scenes/: a sun, an environment and a diffuse floor
// (triangles); a sphere light and a diffuse sphere; deep paths in white
// hair (furnace); dark hair as cubic curves under a sphere light with
// Russian roulette.
INSTANTIATE_TEST_SUITE_P(Scenes, GpuMatchesCpu,
                         ::testing::Values("straight_blond", "furball", "furnace", "curly_dark"),
                         [](const auto& info) { return std::string(info.param); });

// Every scene of scenes/ at 16x16, 2 spp: all pixels finite and >= 0.
class GpuRenderer : public test::VulkanTest {};

TEST_F(GpuRenderer, EveryShippedSceneIsFinite) {
  size_t scenes = 0;
  for (const auto& entry : fs::directory_iterator(HAIRVK_SCENES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    ++scenes;
    Scene scene = loadScene(entry.path().string());
    scene.camera.width = scene.camera.height = 16;
    GpuRenderOptions options;
    options.spp = 2;
    options.seed = 3;
    const Film film = renderGpu(ctx(), buildRenderScene(scene), scene.camera, scene.integrator, options).film;
    size_t bad = 0;
    for (size_t i = 0; i < film.sum.size(); ++i)
      for (int c = 0; c < 3; ++c)
        bad += !(std::isfinite(film.sum[i][c]) && film.sum[i][c] >= 0 && std::isfinite(film.sumSquares[i][c]));
    EXPECT_EQ(bad, 0u) << entry.path();
  }
  EXPECT_GE(scenes, 4u);
}

}  // namespace
}  // namespace hairvk
