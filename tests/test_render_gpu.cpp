// The GPU wavefront renderer alone: a GPU image agrees with the CPU
// reference within their noise, specialised kernels with the general ones,
// memory follows the pool, chunks, bounded steps and shading and camera
// changes. The furnace and finite-pixel checks every engine passes are in
// test_render_engines.cpp.
#include <gtest/gtest.h>

#include <cstring>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>

#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "math/render_math.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "render_test_support.h"
#include "vk_test_fixture.h"

namespace hairvk {
namespace {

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
// as they reach the CPU: GPU and CPU images agree for each light strategy,
// for pMax at both ends, for each sampler and pixel filter, for lights
// chosen by power (the others choose uniformly) and for the sky sampled by
// next-event estimation (the others leave it to BSDF sampling). straight_blond has a sun (delta: BSDF sampling
// alone loses it on both sides alike) and a sky.
struct IntegratorKnobs {
  const char* name;
  LightStrategy strategy;
  uint32_t hairLobes;
  PixelSampling sampling = {};
  LightSelection lightSelection = LightSelection::Uniform;
  bool sampleConstantEnvironment = false;
};

class GpuMatchesCpuPerKnob : public test::VulkanTest, public ::testing::WithParamInterface<IntegratorKnobs> {};

TEST_P(GpuMatchesCpuPerKnob, ImageAgreesWithinTheNoise) {
  Scene scene = loadScene(HAIRVK_SCENES_DIR "/straight_blond.json");
  scene.camera.width = scene.camera.height = 16;
  scene.integrator.lightStrategy = GetParam().strategy;
  scene.integrator.hairExplicitLobes = GetParam().hairLobes;
  scene.camera.sampling = GetParam().sampling;
  scene.integrator.lightSelection = GetParam().lightSelection;
  scene.integrator.sampleConstantEnvironment = GetParam().sampleConstantEnvironment;
  expectGpuMatchesCpu(ctx(), scene, 128, 17, 18);
}

INSTANTIATE_TEST_SUITE_P(Knobs, GpuMatchesCpuPerKnob,
                         ::testing::Values(IntegratorKnobs{"LightOnly", LightStrategy::LightOnly, 3},
                                           IntegratorKnobs{"BsdfOnly", LightStrategy::BsdfOnly, 3},
                                           IntegratorKnobs{"OneLobe", LightStrategy::Mis, 1},
                                           IntegratorKnobs{"FourLobes", LightStrategy::Mis, 4},
                                           IntegratorKnobs{"IndependentSampler", LightStrategy::Mis, 3,
                                                           {SamplerKind::Independent, PixelFilterKind::BlackmanHarris, 1.5}},
                                           IntegratorKnobs{"BoxFilter", LightStrategy::Mis, 3,
                                                           {SamplerKind::Sobol, PixelFilterKind::Box, 1.0}},
                                           IntegratorKnobs{"GaussianFilter", LightStrategy::Mis, 3,
                                                           {SamplerKind::Sobol, PixelFilterKind::Gaussian, 2.5}},
                                           IntegratorKnobs{"PowerLightSelection", LightStrategy::Mis, 3, {},
                                                           LightSelection::Power},
                                           IntegratorKnobs{"SampledConstantEnvironment", LightStrategy::Mis, 3, {},
                                                           LightSelection::Uniform, true}),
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
  ASSERT_GT(comparison.noisyChannels, renderScene.shading.hairShading.empty() ? 0u : 256u);
  EXPECT_TRUE(comparison.agrees()) << comparison;
}

INSTANTIATE_TEST_SUITE_P(Scenes, SpecializedMatchesGeneral,
                         ::testing::Values("straight_blond", "furball", "furnace", "curly_dark"),
                         [](const auto& info) { return std::string(info.param); });

class GpuRendererTest : public test::VulkanTest {
 protected:
  static Scene smallScene(const char* name, uint32_t size) {
    Scene scene = loadScene(std::string(HAIRVK_SCENES_DIR "/") + name + ".json");
    scene.camera.width = scene.camera.height = size;
    return scene;
  }
};

// The GPU renderer builds its BVH on the device: a render (what `hairvk
// render --device gpu` runs) never builds the host BVH the CPU renderer
// reads.
TEST_F(GpuRendererTest, RendersWithoutBuildingAHostBvh) {
  const Scene scene = smallScene("furball", 8);
  const RenderSceneBuildCounts before = renderSceneBuildCounts();
  GpuRenderOptions options;
  options.spp = 1;
  const Film film = renderGpu(ctx(), buildRenderScene(scene), scene.camera, scene.integrator, options).film;
  EXPECT_EQ(film.samplesPerPixel, 1u);
  EXPECT_EQ(renderSceneBuildCounts().geometry, before.geometry + 1);
  EXPECT_EQ(renderSceneBuildCounts().hostBvh, before.hostBvh);
}

// Both renderers traverse one tree, over split references: on straight hair
// of long diagonal segments (straight_blond's strands as 2 segments of 0.5,
// 125-250 radii, turned 45 degrees off the axes) the GPU renderer's, built
// on the device, has more leaves than segments and is the CPU renderer's
// byte for byte.
TEST_F(GpuRendererTest, TraversesTheCpuRenderersSplitTree) {
  Scene scene = smallScene("straight_blond", 8);
  scene.objects[0].generatorParams.pointsPerStrand = 3;
  scene.objects[0].transform = glm::rotate(glm::dmat4(1), glm::radians(45.0), glm::normalize(glm::dvec3(1, 0, 1)));
  const RenderScene renderScene = buildRenderScene(scene);
  const GpuRenderer renderer(ctx(), renderScene, scene.camera, scene.integrator);
  const Bvh gpu = renderer.downloadBvh();
  const Bvh& cpu = renderScene.geometry.hostBvh();
  EXPECT_GT(bvhLeafCount(cpu), renderScene.geometry.hairCurves.segmentCount());
  ASSERT_EQ(gpu.nodes.size(), cpu.nodes.size());
  EXPECT_EQ(std::memcmp(gpu.nodes.data(), cpu.nodes.data(), cpu.nodes.size() * sizeof(BvhNodeRecord)), 0);
}

// principled_hair reaches the kernels as it reaches the CPU: lobe R's own
// roughness (coat) in the material records, and the records of their own
// that random roughness gives strands.
TEST_F(GpuRendererTest, PrincipledHairWithCoatAndRandomRoughnessMatchesCpu) {
  Scene scene = loadScene(std::string(HAIRVK_SCENES_DIR "/") + "straight_blond.json");
  scene.camera.width = scene.camera.height = 16;
  PrincipledHair principled;
  principled.parametrization = HairParametrization::Melanin;
  principled.melanin = 0.3;
  principled.coat = 0.7;
  principled.randomRoughness = 0.8;
  principled.randomColor = 0.5;
  const ChiangHair middle = chiangFromPrincipled(principled, 0.5);
  for (MaterialDesc& m : scene.materials) {
    if (m.type != MaterialType::Hair) continue;
    m.principled = principled;
    m.betaM = middle.betaM;
    m.betaN = middle.betaN;
    m.alphaDeg = middle.alphaDeg;
    m.sigmaA = middle.sigmaA;
  }
  ASSERT_GT(buildRenderScene(scene).shading.materials.size(), scene.materials.size() + 10);
  expectGpuMatchesCpu(ctx(), scene, 256, 7, 8);
}

// Peak device memory follows the path pool, not the image or the spp: the
// same pool at 8x8 x 1 spp and 48x48 x 4 spp peaks alike (up to the
// staging copies of one chunk's sums, which devices without mappable device
// memory make; none on lavapipe), a 4x pool higher by at least the pool's
// own growth. The pools are large enough that rendering, not the BVH
// build, is the peak (checked on the plan made before the build, which
// counts 4 references a segment: 16,384 paths were too few for that).
TEST_F(GpuRendererTest, PeakMemoryIsSetByThePoolNotByResolutionOrSpp) {
  constexpr uint32_t kPool = 65536, kBiggerPool = 4 * kPool;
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

// Two films bit for bit the same, a quarter of their pixels lit at least
// (so that the comparison means something).
void expectSameLitFilms(const Film& a, const Film& b, const char* name) {
  ASSERT_EQ(a.sum.size(), b.sum.size()) << name;
  size_t differing = 0, lit = 0;
  for (size_t i = 0; i < a.sum.size(); ++i) {
    differing += a.sum[i] != b.sum[i] || a.sumSquares[i] != b.sumSquares[i];
    lit += a.sum[i] != glm::dvec3(0);
  }
  EXPECT_EQ(differing, 0u) << name;
  EXPECT_GT(lit, a.sum.size() / 4) << name << ": too few pixels see anything for the comparison to mean much";
}

// The extension and shadow kernels read the BVH's nodes as texels or from
// a storage buffer (vk::ModelReads): the same math on the same nodes, so
// the films are bit for bit the same, linear and cubic hair.
TEST_F(GpuRendererTest, ModelReadsTexelAndStorageRenderTheSameFilm) {
  for (const char* name : {"furball", "curly_dark"}) {
    const Scene scene = smallScene(name, 24);
    const RenderScene renderScene = buildRenderScene(scene);
    auto render = [&](vk::ModelReads reads) {
      GpuRenderOptions options;
      options.spp = 2;
      options.settings.modelArrays = vk::ModelArrays::Bound;
      options.settings.modelReads = reads;
      return renderGpu(ctx(), renderScene, scene.camera, scene.integrator, options);
    };
    const GpuRender storage = render(vk::ModelReads::Storage), texel = render(vk::ModelReads::Texel);
    EXPECT_EQ(storage.modelReads, vk::ModelReads::Storage);
    EXPECT_EQ(texel.modelReads, vk::ModelReads::Texel);
    expectSameLitFilms(storage.film, texel.film, name);
  }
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
    expectSameLitFilms(bound, byAddress, name);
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

// The pass order of the preview's chunks (shaders/pass_order.glsl): a
// bijection of the pixels, whose first grid(s) positions are the s-grid
// (the pixels with x and y multiples of s) for every power of two s.
TEST(PassOrder, CoarseToFineVisitsEveryPixelOnceAndEachGridFirst) {
  for (const glm::uvec2 size : {glm::uvec2(1, 1), glm::uvec2(1, 7), glm::uvec2(9, 1), glm::uvec2(5, 3),
                                glm::uvec2(16, 16), glm::uvec2(33, 17), glm::uvec2(640, 480), glm::uvec2(16384, 3)}) {
    const uint32_t pixels = size.x * size.y;
    std::vector<uint32_t> position(pixels, UINT32_MAX);
    for (uint32_t p = 0; p < pixels; ++p) {
      const uint32_t pixel = f32::passPixel(p, size, f32::PASS_ORDER_COARSE_TO_FINE);
      ASSERT_LT(pixel, pixels) << size.x << "x" << size.y << " position " << p;
      ASSERT_EQ(position[pixel], UINT32_MAX) << size.x << "x" << size.y << ": pixel " << pixel << " twice";
      position[pixel] = p;
      ASSERT_EQ(f32::passPixel(p, size, f32::PASS_ORDER_ROW_MAJOR), p);
    }
    for (uint32_t s = 1; s <= 16384; s *= 2) {
      const uint32_t grid = f32::passGridPixels(size, s);
      for (uint32_t pixel = 0; pixel < pixels; ++pixel) {
        const bool inGrid = (pixel % size.x) % s == 0 && (pixel / size.x) % s == 0;
        ASSERT_EQ(position[pixel] < grid, inGrid) << size.x << "x" << size.y << " s " << s << " pixel " << pixel;
      }
    }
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
  // The first chunk reaches the whole 2-grid (64 pixels) of the coarse-to-fine
  // order, and its pixels alone show in the mean image.
  const RgbImage partial = stepped.meanImage();
  size_t reached = 0;
  for (size_t i = 0; i < partial.pixels.size(); ++i) {
    reached += stepped.pixelSamples(i);
    if (i % 2 == 0 && (i / 16) % 2 == 0) {
      EXPECT_EQ(stepped.pixelSamples(i), 1u) << "pixel " << i;
    }
    if (stepped.pixelSamples(i) == 0) {
      EXPECT_EQ(partial.pixels[i], glm::vec3(0)) << "pixel " << i;
    }
  }
  EXPECT_EQ(reached, 100u);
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
  renderer.updateShading(white.shading);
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
  EXPECT_THROW(renderer.updateShading(buildRenderScene(other).shading), std::invalid_argument);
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
  renderer.updateShading(changed.shading);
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
