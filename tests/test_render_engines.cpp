// The checks every renderer must pass, as one suite over the engine (the
// CPU reference in float and in double, the GPU wavefront renderer): the
// white furnace converges to the environment in every pixel, under a
// constant environment and under an EXR map, and every scene in scenes/
// (and scenes/showcase/ with fewer strands) renders without NaN, Inf or
// negative values. Checks of one engine alone
// stay in test_render_cpu.cpp and test_render_gpu.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

#include "math/precision.h"
#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "render/host_memory_plan.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "render_test_support.h"
#include "vk/context.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;

struct Engine {
  const char* name;
  bool gpu;
  Precision precision;  // the CPU's; the GPU runs float
  // Samples per pixel of the furnace under the constant environment and
  // under the map: lavapipe traces ~0.1 M rays/s, the CPU's double ~1/3 of
  // its float.
  uint32_t furnaceSpp;
  uint32_t furnaceMapSpp;
};

// gtest names the parameter in test listings by this, not by its bytes.
void PrintTo(const Engine& engine, std::ostream* out) { *out << engine.name; }

// The GPU gets a Vulkan context with the validation layer on, and fails if
// the layer reported anything; the CPU engines need no device.
class RenderEngine : public ::testing::TestWithParam<Engine> {
 protected:
  void SetUp() override {
    if (GetParam().gpu) context_ = std::make_unique<vk::Context>(vk::ContextOptions{.validation = true});
  }

  void TearDown() override {
    if (context_) {
      EXPECT_EQ(context_->validationMessageCount(), 0u)
          << "the validation layer reported problems (stderr lines 'hairvk: validation: ...')";
    }
  }

  // `spp` samples of `scene` from `seed`; `gpuPoolSize` paths in the GPU's
  // pool (0: its default).
  Film render(const Scene& scene, uint32_t spp, uint32_t seed, uint32_t gpuPoolSize = 0) {
    const RenderScene renderScene = buildRenderScene(scene);
    if (GetParam().gpu) {
      GpuRenderOptions options;
      options.spp = spp;
      options.settings.seed = seed;
      if (gpuPoolSize > 0) options.settings.poolSize = gpuPoolSize;
      return renderGpu(*context_, renderScene, scene.camera, scene.integrator, options).film;
    }
    CpuRenderOptions options;
    options.spp = spp;
    options.seed = seed;
    options.precision = GetParam().precision;
    return renderCpu(renderScene, scene.camera, scene.integrator, options).film;
  }

 private:
  std::unique_ptr<vk::Context> context_;
};

// The white furnace (test::expectFurnaceConverges), seed 12345. On the GPU
// with a pool of 5000 paths, far fewer than the render's (24x24 pixels times
// the spp), so it runs in many chunks.
TEST_P(RenderEngine, WhiteFurnaceConvergesToTheConstantEnvironment) {
  const Scene scene = test::whiteFurnaceScene(HAIRVK_SCENES_DIR "/furnace.json", false, test::freshTestDirectory());
  const Film film = render(scene, GetParam().furnaceSpp, 12345, 5000);
  ASSERT_EQ(film.samplesPerPixel, GetParam().furnaceSpp);
  test::expectFurnaceConverges(film);
}

// The furnace with its constant environment left to BSDF sampling (the
// default, which furnace.json overrides): white hair's sampling weight f |cos| / pdf is 1 at every
// bounce and every path ends on the environment, so every sample is 1 and
// so is every pixel, to rounding (float: 1e-4 over up to 64 bounces). A
// light sample of the environment, or an MIS weight below 1 on it, would
// add noise or lose energy.
TEST_P(RenderEngine, WhiteFurnaceLeftToBsdfSamplingIsExactInEveryPixel) {
  Scene scene = loadScene(HAIRVK_SCENES_DIR "/furnace.json");
  scene.camera.width = scene.camera.height = 24;
  scene.integrator.sampleConstantEnvironment = false;
  const std::vector<bool> hair = pixelsSeeingHairFirst(buildRenderScene(scene), scene.camera);
  ASSERT_GT(size_t(std::count(hair.begin(), hair.end(), true)), hair.size() / 4) << "the fur ball should cover much of the image";
  const Film film = render(scene, 8, 12345);
  const double tolerance = GetParam().precision == Precision::Double && !GetParam().gpu ? 1e-9 : 1e-4;
  for (size_t i = 0; i < film.sum.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const test::PixelEstimate e = test::pixelEstimate(film, i, c);
      EXPECT_NEAR(e.mean, 1, tolerance) << "pixel " << i << " channel " << c;
      EXPECT_LE(std::sqrt(e.variance), tolerance) << "pixel " << i << " channel " << c;
    }
  }
}

// The same white environment as a constant 8x4 EXR map, importance-sampled.
TEST_P(RenderEngine, WhiteFurnaceConvergesToTheEnvironmentMap) {
  const Scene scene = test::whiteFurnaceScene(HAIRVK_SCENES_DIR "/furnace.json", true, test::freshTestDirectory());
  const Film film = render(scene, GetParam().furnaceMapSpp, 12345, 5000);
  ASSERT_EQ(film.samplesPerPixel, GetParam().furnaceMapSpp);
  test::expectFurnaceConverges(film);
}

// Every scene of scenes/ at 16x16, 2 spp, seed 3: all pixels' sums finite
// and >= 0, their sums of squares finite.
TEST_P(RenderEngine, EveryShippedSceneIsFinite) {
  size_t scenes = 0;
  for (const auto& entry : fs::directory_iterator(HAIRVK_SCENES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    ++scenes;
    Scene scene = loadScene(entry.path().string());
    scene.camera.width = scene.camera.height = 16;
    const Film film = render(scene, 2, 3);
    size_t bad = 0;
    for (size_t i = 0; i < film.sum.size(); ++i)
      for (int c = 0; c < 3; ++c)
        bad += !(std::isfinite(film.sum[i][c]) && film.sum[i][c] >= 0 && std::isfinite(film.sumSquares[i][c]));
    EXPECT_EQ(bad, 0u) << entry.path();
  }
  EXPECT_GE(scenes, 4u);
}

// The showcase scenes of scenes/showcase/ (too large for the sweep above:
// 9,000 to 40,000 strands each) load at full size within the host memory
// plan's default limit, and render at 16x16, 2 spp, seed 3 with each
// groom's strands cut to 1/100 (its clump guides kept): the same scalp,
// fields and code, every pixel finite and >= 0, and some light reaching
// the camera. A scene that fails to load, plan, grow or render fails here.
TEST_P(RenderEngine, EveryShowcaseSceneWithFewerStrandsIsFinite) {
  constexpr uint32_t kStrandDivisor = 100;
  size_t scenes = 0;
  for (const auto& entry : fs::directory_iterator(HAIRVK_SCENES_DIR "/showcase")) {
    if (entry.path().extension() != ".json") continue;
    ++scenes;
    Scene scene = loadScene(entry.path().string());
    EXPECT_NO_THROW(checkHostMemoryPlan(planHostMemory(scene), scene.hostMemoryLimit)) << entry.path();
    size_t grooms = 0;
    for (ObjectDesc& object : scene.objects) {
      if (object.type != ObjectType::Hair || object.generator != HairGenerator::Groom || !object.file.empty()) continue;
      ++grooms;
      GroomParams& groom = object.groom;
      groom.strandCount = std::max(groom.strandCount / kStrandDivisor, std::max(groom.clumpCount, 1u));
    }
    EXPECT_GE(grooms, 1u) << entry.path();
    scene.camera.width = scene.camera.height = 16;
    const Film film = render(scene, 2, 3);
    size_t bad = 0;
    double sum = 0;
    for (size_t i = 0; i < film.sum.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        bad += !(std::isfinite(film.sum[i][c]) && film.sum[i][c] >= 0 && std::isfinite(film.sumSquares[i][c]));
        sum += film.sum[i][c];
      }
    EXPECT_EQ(bad, 0u) << entry.path();
    EXPECT_GT(sum, 0) << entry.path() << " is black";
  }
  EXPECT_GE(scenes, 4u);
}

INSTANTIATE_TEST_SUITE_P(Engines, RenderEngine,
                         ::testing::Values(Engine{"CpuFloat", false, Precision::Float, 256, 96},
                                           Engine{"CpuDouble", false, Precision::Double, 96, 96},
                                           Engine{"Gpu", true, Precision::Float, 96, 96}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace hairvk
