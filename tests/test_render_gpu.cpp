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

// GPU and CPU images of one scene at equal spp with different seeds, so
// their pixel means are independent estimates of the same value: per pixel
// and channel, (mean_gpu - mean_cpu) / sqrt(s_gpu^2 / N + s_cpu^2 / N) is
// close to standard normal, and must stay within z for a family-wise
// false-alarm rate of 1e-4 over all pixels and channels (Bonferroni). Pixels
// where both samples' variances are 0 (environment only) must agree to
// float rounding. The sum over all pixels is tested the same way, which
// resolves a bias far smaller than one pixel's noise.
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

  const size_t pixels = gpu.sum.size();
  const double z = test::twoSidedNormalQuantile(1e-4 / double(3 * pixels));
  double worst = 0, differenceSum = 0, varianceSum = 0;
  size_t noisy = 0;
  for (size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) {
      const test::PixelEstimate g = test::pixelEstimate(gpu, i, c), r = test::pixelEstimate(cpu, i, c);
      const double variance = (g.variance + r.variance) / kSpp;
      if (variance == 0) {
        EXPECT_NEAR(g.mean, r.mean, 1e-5 * std::max(1.0, std::abs(r.mean))) << "pixel " << i << " channel " << c;
        continue;
      }
      ++noisy;
      const double score = std::abs(g.mean - r.mean) / std::sqrt(variance);
      worst = std::max(worst, score);
      EXPECT_LE(score, z) << "pixel " << i << " channel " << c << ": gpu " << g.mean << ", cpu " << r.mean;
      differenceSum += g.mean - r.mean;
      varianceSum += variance;
    }
  }
  ASSERT_GT(noisy, pixels) << "the hair should cover much of the image";
  EXPECT_LE(std::abs(differenceSum), test::twoSidedNormalQuantile(1e-4) * std::sqrt(varianceSum))
      << "summed difference " << differenceSum << " +- " << std::sqrt(varianceSum);
  std::printf("gpu vs cpu: %zu noisy pixel channels, largest |z| %.2f (limit %.2f), summed z %.2f\n", noisy, worst, z,
              differenceSum / std::sqrt(varianceSum));
}

// A sun, an environment and a diffuse floor (triangles); a sphere light
// and a diffuse sphere.
INSTANTIATE_TEST_SUITE_P(Scenes, GpuMatchesCpu, ::testing::Values("straight_blond", "furball"),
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
