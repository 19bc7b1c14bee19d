// The GPU wavefront renderer: the white furnace converges as on the CPU, a
// GPU image agrees with the CPU reference within their noise, and every
// scene in scenes/ renders without NaN or Inf.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <tuple>

#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "render/render_scene.h"
#include "io/scene.h"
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
  options.settings.seed = 12345;
  options.settings.poolSize = 5000;
  const Film film = renderGpu(ctx(), buildRenderScene(scene), scene.camera, scene.integrator, options).film;
  ASSERT_EQ(film.samplesPerPixel, options.spp);
  test::expectFurnaceConverges(film);
}

INSTANTIATE_TEST_SUITE_P(Environments, GpuWhiteFurnace, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "EnvironmentMap" : "Constant"; });

// GPU and CPU images of one scene at equal spp with different seeds agree
// within their noise (test::compareImages).
void expectGpuMatchesCpu(vk::Context& ctx, const Scene& scene, uint32_t spp, uint32_t gpuSeed, uint32_t cpuSeed) {
  const RenderScene renderScene = buildRenderScene(scene);
  GpuRenderOptions gpuOptions;
  gpuOptions.spp = spp;
  gpuOptions.settings.seed = gpuSeed;
  const Film gpu = renderGpu(ctx, renderScene, scene.camera, scene.integrator, gpuOptions).film;
  CpuRenderOptions cpuOptions;
  cpuOptions.spp = spp;
  cpuOptions.seed = cpuSeed;
  const Film cpu = renderCpu(renderScene, scene.camera, scene.integrator, cpuOptions).film;
  ASSERT_EQ(gpu.samplesPerPixel, spp);

  const test::ImageComparison comparison = test::compareImages(gpu, cpu);
  ASSERT_GT(comparison.noisyChannels, gpu.sum.size()) << "the hair should cover much of the image";
  EXPECT_TRUE(comparison.agrees()) << comparison;
  std::printf("gpu vs cpu: %zu noisy pixel channels, largest |z| %.2f (limit %.2f), summed z %.2f\n",
              comparison.noisyChannels, comparison.largestZ, comparison.zLimit, comparison.summedZ);
}

class GpuMatchesCpu : public test::VulkanTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(GpuMatchesCpu, ImageAgreesWithinTheNoise) {
  Scene scene = loadScene(std::string(HAIRVK_SCENES_DIR "/") + GetParam() + ".json");
  scene.camera.width = scene.camera.height = 16;
  expectGpuMatchesCpu(ctx(), scene, 256, 7, 8);
}

// Every scene in scenes/: a sun, an environment and a diffuse floor
// (triangles); a sphere light and a diffuse sphere; deep paths in white
// hair (furnace); dark hair as cubic curves under a sphere light with
// Russian roulette.
INSTANTIATE_TEST_SUITE_P(Scenes, GpuMatchesCpu,
                         ::testing::Values("straight_blond", "furball", "furnace", "curly_dark"),
                         [](const auto& info) { return std::string(info.param); });

// The integrator's knobs reach the kernels (as specialization constants)
// as they reach the CPU: GPU and CPU images agree for each light strategy
// and for pMax at both ends. straight_blond has a sun (delta: BSDF sampling
// alone loses it on both sides alike) and a sky.
struct IntegratorKnobs {
  const char* name;
  LightStrategy strategy;
  uint32_t hairLobes;
};

class GpuMatchesCpuPerKnob : public test::VulkanTest, public ::testing::WithParamInterface<IntegratorKnobs> {};

TEST_P(GpuMatchesCpuPerKnob, ImageAgreesWithinTheNoise) {
  Scene scene = loadScene(HAIRVK_SCENES_DIR "/straight_blond.json");
  scene.camera.width = scene.camera.height = 16;
  scene.integrator.lightStrategy = GetParam().strategy;
  scene.integrator.hairExplicitLobes = GetParam().hairLobes;
  expectGpuMatchesCpu(ctx(), scene, 128, 17, 18);
}

INSTANTIATE_TEST_SUITE_P(Knobs, GpuMatchesCpuPerKnob,
                         ::testing::Values(IntegratorKnobs{"LightOnly", LightStrategy::LightOnly, 3},
                                           IntegratorKnobs{"BsdfOnly", LightStrategy::BsdfOnly, 3},
                                           IntegratorKnobs{"OneLobe", LightStrategy::Mis, 1},
                                           IntegratorKnobs{"FourLobes", LightStrategy::Mis, 4}),
                         [](const auto& info) { return std::string(info.param.name); });

// Kernels specialised to each scene (GpuRendererSettings::specialize: no
// code for absent primitive kinds, the sole material and light types as
// constants, no tilt or absorption where none is) render what the general
// kernels render: images of every shipped scene agree within their noise.
class SpecializedMatchesGeneral : public test::VulkanTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(SpecializedMatchesGeneral, ImageAgreesWithinTheNoise) {
  Scene scene = loadScene(std::string(HAIRVK_SCENES_DIR "/") + GetParam() + ".json");
  scene.camera.width = scene.camera.height = 16;
  const RenderScene renderScene = buildRenderScene(scene);
  auto render = [&](bool specialize, uint32_t seed) {
    GpuRenderOptions options;
    options.spp = 64;
    options.settings.seed = seed;
    options.settings.specialize = specialize;
    return renderGpu(ctx(), renderScene, scene.camera, scene.integrator, options).film;
  };
  const test::ImageComparison comparison = test::compareImages(render(true, 21), render(false, 22));
  ASSERT_GT(comparison.noisyChannels, renderScene.hairShading.empty() ? 0u : 256u);
  EXPECT_TRUE(comparison.agrees()) << comparison;
}

INSTANTIATE_TEST_SUITE_P(Scenes, SpecializedMatchesGeneral,
                         ::testing::Values("straight_blond", "furball", "furnace", "curly_dark"),
                         [](const auto& info) { return std::string(info.param); });

// Every scene of scenes/ at 16x16, 2 spp: all pixels finite and >= 0.
class GpuRendererTest : public test::VulkanTest {
 protected:
  static Scene smallScene(const char* name, uint32_t size) {
    Scene scene = loadScene(std::string(HAIRVK_SCENES_DIR "/") + name + ".json");
    scene.camera.width = scene.camera.height = size;
    return scene;
  }
};

TEST_F(GpuRendererTest, EveryShippedSceneIsFinite) {
  size_t scenes = 0;
  for (const auto& entry : fs::directory_iterator(HAIRVK_SCENES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    ++scenes;
    Scene scene = loadScene(entry.path().string());
    scene.camera.width = scene.camera.height = 16;
    GpuRenderOptions options;
    options.spp = 2;
    options.settings.seed = 3;
    const Film film = renderGpu(ctx(), buildRenderScene(scene), scene.camera, scene.integrator, options).film;
    size_t bad = 0;
    for (size_t i = 0; i < film.sum.size(); ++i)
      for (int c = 0; c < 3; ++c)
        bad += !(std::isfinite(film.sum[i][c]) && film.sum[i][c] >= 0 && std::isfinite(film.sumSquares[i][c]));
    EXPECT_EQ(bad, 0u) << entry.path();
  }
  EXPECT_GE(scenes, 4u);
}

// Peak device memory follows the path pool, not the image or the spp: the
// same pool at 8x8 x 1 spp and 48x48 x 4 spp peaks alike (up to the
// staging copies of one chunk's sums, which devices without mappable device
// memory make; none on lavapipe), a 4x pool higher by at least the pool's
// own growth. The pools are large enough that rendering, not the BVH
// build, is the peak (checked on the plan).
TEST_F(GpuRendererTest, PeakMemoryIsSetByThePoolNotByResolutionOrSpp) {
  constexpr uint32_t kPool = 16384, kBiggerPool = 4 * kPool;
  auto peak = [&](uint32_t size, uint32_t spp, uint32_t pool) {
    const Scene scene = smallScene("furball", size);
    GpuRenderOptions options;
    options.spp = spp;
    options.settings.poolSize = pool;
    const RenderScene renderScene = buildRenderScene(scene);
    const std::vector<vk::MemoryPhase> phases =
        gpuRendererMemoryPlan(renderScene, scene.integrator, options.settings, vk::memoryLimitsOf(ctx()));
    EXPECT_GT(phases[1].bytes(), phases[0].bytes()) << "the BVH build peaks at pool " << pool;
    return renderGpu(ctx(), renderScene, scene.camera, scene.integrator, options).peakDeviceBytes;
  };
  const uint64_t small = peak(8, 1, kPool);
  const uint64_t large = peak(48, 4, kPool);
  const uint64_t biggerPool = peak(8, 1, kBiggerPool);
  EXPECT_GT(small, 0u);
  // The film's pixels never reach the device: only the chunk (<= pool) does.
  EXPECT_GE(large, small);
  EXPECT_LE(large - small, uint64_t(kPool) * 2 * 16);
  // About 250 bytes a path (the pool's buffers and the chunk sums).
  EXPECT_GE(biggerPool - small, uint64_t(kBiggerPool - kPool) * 200);
}

// The kernels built to read the model arrays by address
// (shaders/kernels/model_arrays.glsl) run the same math on the same data as those
// that bind them: the films are bit for bit the same, for linear (furball)
// and cubic (curly_dark) hair, a BVH built each way.
TEST_F(GpuRendererTest, ModelArraysByAddressRenderTheSameFilm) {
  if (!ctx().hasBufferDeviceAddress()) GTEST_SKIP() << "no bufferDeviceAddress on " << ctx().deviceInfo().name;
  for (const char* name : {"furball", "curly_dark"}) {
    const Scene scene = smallScene(name, 24);
    const RenderScene renderScene = buildRenderScene(scene);
    auto film = [&](vk::ModelArrays arrays) {
      GpuRenderOptions options;
      options.spp = 2;
      options.settings.modelArrays = arrays;
      return renderGpu(ctx(), renderScene, scene.camera, scene.integrator, options).film;
    };
    const Film bound = film(vk::ModelArrays::Bound), byAddress = film(vk::ModelArrays::ByAddress);
    ASSERT_EQ(bound.sum.size(), byAddress.sum.size());
    size_t differing = 0, lit = 0;
    for (size_t i = 0; i < bound.sum.size(); ++i) {
      differing += bound.sum[i] != byAddress.sum[i] || bound.sumSquares[i] != byAddress.sumSquares[i];
      lit += bound.sum[i] != glm::dvec3(0);
    }
    EXPECT_EQ(differing, 0u) << name;
    EXPECT_GT(lit, bound.sum.size() / 4) << name << ": too few pixels see anything for the comparison to mean much";
  }
}

// A frame larger than the pool is split into chunks, so no dispatch covers
// more than the pool's paths (the bound real GPUs' watchdogs need; its time
// is measured in docs/renderer.md), while a chunk fills at least half the
// pool when the frame's samples can; every pixel still gets every sample.
TEST_F(GpuRendererTest, LargeFramesAreSplitIntoDispatchesOfAtMostThePool) {
  for (const auto& [size, spp, pool] : {std::tuple{48u, 3u, 100u}, std::tuple{48u, 3u, 1000u},
                                         std::tuple{16u, 5u, 300u}, std::tuple{16u, 2u, 1u << 18}}) {
    const Scene scene = smallScene("furnace", size);
    GpuRenderOptions options;
    options.spp = spp;
    options.settings.poolSize = pool;
    const GpuRender render = renderGpu(ctx(), buildRenderScene(scene), scene.camera, scene.integrator, options);
    const uint32_t framePaths = size * size * spp;
    EXPECT_LE(render.largestChunkPaths, pool) << size << "x" << size << " x " << spp << " spp, pool " << pool;
    EXPECT_GE(render.largestChunkPaths, std::min(framePaths, pool / 2))
        << size << "x" << size << " x " << spp << " spp, pool " << pool;
    EXPECT_EQ(render.film.samplesPerPixel, spp);
    EXPECT_EQ(render.stats.paths, framePaths);
  }
}

// The preview's bounded steps (advance) trace the same chunks as whole
// passes (addSamples) when the image takes several chunks per pass, so the
// films are identical; a pass in progress is visible through meanImage.
TEST_F(GpuRendererTest, AdvanceInBoundedStepsMatchesWholePasses) {
  const Scene scene = smallScene("straight_blond", 16);
  const RenderScene renderScene = buildRenderScene(scene);
  GpuRendererSettings settings;
  settings.poolSize = 100;  // 256 pixels: chunks of 100, 100, 56
  GpuRenderer whole(ctx(), renderScene, scene.camera, scene.integrator, settings);
  whole.addSamples(2);
  GpuRenderer stepped(ctx(), renderScene, scene.camera, scene.integrator, settings);
  stepped.advance(1);
  EXPECT_EQ(stepped.film().samplesPerPixel, 0u);
  EXPECT_EQ(stepped.passPixelsDone(), 100u);
  const RgbImage partial = stepped.meanImage();
  EXPECT_EQ(partial.pixels[200], glm::vec3(0));  // not reached yet
  for (int step = 0; step < 5; ++step) stepped.advance(1);
  ASSERT_EQ(stepped.film().samplesPerPixel, 2u);
  EXPECT_EQ(stepped.passPixelsDone(), 0u);
  EXPECT_EQ(stepped.film().sum, whole.film().sum);
  EXPECT_EQ(stepped.film().sumSquares, whole.film().sumSquares);
  EXPECT_EQ(stepped.stats().paths, whole.stats().paths);
}

// What the preview's panel and camera do: a shading change (the hair made
// white) restarts the film and then renders exactly what a renderer made
// for the changed scene renders; a camera change to another resolution
// restarts at the new size; samples then accumulate again.
TEST_F(GpuRendererTest, ShadingAndCameraChangesRestartTheFilm) {
  Scene scene = smallScene("furball", 12);
  GpuRenderer renderer(ctx(), buildRenderScene(scene), scene.camera, scene.integrator);
  renderer.addSamples(4);
  const Film ginger = renderer.film();
  for (MaterialDesc& m : scene.materials)
    if (m.type == MaterialType::Hair) m.sigmaA = glm::dvec3(0);
  const RenderScene white = buildRenderScene(scene);
  renderer.updateShading(white);
  EXPECT_EQ(renderer.film().samplesPerPixel, 0u);
  EXPECT_EQ(renderer.stats().paths, 0u);
  renderer.addSamples(4);
  GpuRenderer fresh(ctx(), white, scene.camera, scene.integrator);
  fresh.addSamples(4);
  EXPECT_EQ(renderer.film().sum, fresh.film().sum);
  EXPECT_NE(renderer.film().sum, ginger.sum);

  CameraDesc camera = scene.camera;
  camera.width = 20;
  camera.height = 10;
  renderer.setCamera(camera);
  EXPECT_EQ(renderer.film().samplesPerPixel, 0u);
  renderer.advance(1);
  EXPECT_EQ(renderer.film().width, 20u);
  EXPECT_EQ(renderer.film().sum.size(), 200u);
  EXPECT_GE(renderer.film().samplesPerPixel, 1u);

  Scene other = smallScene("curly_dark", 12);
  EXPECT_THROW(renderer.updateShading(buildRenderScene(other)), std::invalid_argument);
}

// A shading change that gives the scene a feature its kernels were
// specialised without (tilt, absorption) rebuilds them: the white furnace
// given tilted, absorbing hair renders as a renderer made for that scene.
TEST_F(GpuRendererTest, ShadingChangeRespecialisesTheKernels) {
  Scene scene = smallScene("furnace", 12);
  GpuRenderer renderer(ctx(), buildRenderScene(scene), scene.camera, scene.integrator);
  for (MaterialDesc& m : scene.materials) {
    m.sigmaA = glm::dvec3(0.5, 1, 2);
    m.alphaDeg = 3;
  }
  const RenderScene changed = buildRenderScene(scene);
  renderer.updateShading(changed);
  renderer.addSamples(4);
  GpuRendererSettings general;
  general.specialize = false;
  GpuRenderer reference(ctx(), changed, scene.camera, scene.integrator, general);
  reference.addSamples(4);
  const test::ImageComparison c = test::compareImages(renderer.film(), reference.film());
  EXPECT_EQ(c.largestZ, 0) << "the same seed and features: the same image";
}

}  // namespace
}  // namespace hairvk
