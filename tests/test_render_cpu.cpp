// The CPU renderer alone: the fibre frame against a cylinder, the light
// strategies and segment splitting agree, light and environment-map
// sampling are consistent (image files: test_outputs.cpp). The furnace and
// finite-pixel checks every engine passes are in test_render_engines.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "render/cpu_renderer.h"
#include "math/render_math.h"
#include "io/image_io.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "render_test_support.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;

// The white furnace (test::expectFurnaceConverges) with each sampler and
// pixel filter other than the defaults test_render_engines.cpp renders with:
// no filter or sampler may bias the image.
struct FurnaceSamplingCase {
  const char* name;
  PixelSampling sampling;
};

class WhiteFurnaceSampling : public ::testing::TestWithParam<FurnaceSamplingCase> {};

TEST_P(WhiteFurnaceSampling, EveryPixelConvergesToTheEnvironment) {
  Scene scene = test::whiteFurnaceScene(HAIRVK_SCENES_DIR "/furnace.json", false, test::freshTestDirectory());
  scene.camera.sampling = GetParam().sampling;
  const RenderScene renderScene = buildRenderScene(scene);
  CpuRenderOptions options;
  options.spp = 96;
  options.seed = 12345;
  options.precision = Precision::Float;
  const Film film = renderCpu(renderScene, scene.camera, scene.integrator, options).film;
  ASSERT_EQ(film.samplesPerPixel, options.spp);
  test::expectFurnaceConverges(film);
}

INSTANTIATE_TEST_SUITE_P(
    Samplings, WhiteFurnaceSampling,
    ::testing::Values(FurnaceSamplingCase{"FloatBoxFilter", {SamplerKind::Sobol, PixelFilterKind::Box, 1.0}},
                      FurnaceSamplingCase{"FloatGaussianFilter", {SamplerKind::Sobol, PixelFilterKind::Gaussian, 3.0}},
                      FurnaceSamplingCase{"FloatIndependentSampler",
                                          {SamplerKind::Independent, PixelFilterKind::BlackmanHarris, 1.5}}),
    [](const auto& info) { return std::string(info.param.name); });

// Russian roulette from the first scattering event against none at all, on
// the blond hair (absorbing, so paths do end early): the two images agree
// within their noise (test::compareImages, family-wise false-alarm rate
// 1e-4 per pixel family and for the summed difference), 96 spp each,
// different seeds.
TEST(RussianRoulette, FromTheFirstBounceLeavesTheImageUnbiased) {
  Scene scene = loadScene(HAIRVK_SCENES_DIR "/straight_blond.json");
  scene.camera.width = scene.camera.height = 16;
  CpuRenderOptions options;
  options.spp = 96;
  options.precision = Precision::Float;
  scene.integrator.rouletteStartDepth = 0;
  options.seed = 21;
  const Film early = renderCpu(buildRenderScene(scene), scene.camera, scene.integrator, options).film;
  scene.integrator.rouletteStartDepth = 1024;
  options.seed = 22;
  const Film never = renderCpu(buildRenderScene(scene), scene.camera, scene.integrator, options).film;
  const test::ImageComparison c = test::compareImages(early, never);
  EXPECT_TRUE(c.agrees()) << c;
  EXPECT_GT(c.noisyChannels, 16u * 16u);
}

// The fibre frame against the geometry of a cylinder: a ray down -z passing
// a fibre along x at y = +r/2 meets the surface where the normal is
// (0, 1/2, sqrt(3)/2); the centre of the R lobe (alpha = 0, smooth) must be
// the mirror direction about that normal, (0, sqrt(3)/2, 1/2). The same for
// the fibre as a straight cubic curve (a two-point Catmull-Rom strand), whose
// hits must follow the linear segment's offset convention.
class FibreFrame : public ::testing::TestWithParam<CurveMode> {};

TEST_P(FibreFrame, ReflectionLobeMirrorsTheCylinder) {
  HairModel model;
  model.points = {glm::vec3(-1, 0, 0), glm::vec3(1, 0, 0)};
  model.radii = {0.1f, 0.1f};
  model.strandFirstPoint = {0, 2};
  RenderScene scene;
  scene.geometry.hairCurves = makeHairCurves(model, GetParam());
  scene.shading.hairShading = {HairShadingRecord{glm::vec3(0.5f), 0}};
  MaterialRecord material{};
  material.type = f64::MATERIAL_HAIR;
  material.eta = 1.55f;
  material.betaM = material.betaN = material.betaR = 0.05f;
  scene.shading.materials = {material};
  const RenderSceneView view = scene.view();

  const glm::dvec3 dir(0, 0, -1);
  const f64::SurfaceHit hit = f64::sceneClosestHit(view, glm::dvec3(0.3, 0.05, 5), dir, 1e30, f64::PRIMITIVE_NONE);
  ASSERT_EQ(hit.kind, f64::SURFACE_HAIR);
  EXPECT_NEAR(hit.h, 0.5, 1e-6);
  EXPECT_NEAR(hit.position.z, 0.1 * std::sqrt(0.75), 1e-6);
  f64::RenderSettings settings{};
  settings.hairExplicitLobes = f64::HAIR_DEFAULT_EXPLICIT_LOBES;
  const f64::SurfaceBsdf bsdf = f64::surfaceBsdfAt(f64::sceneMaterialAt(view, 0), hit, -dir, settings);
  const glm::dvec3 woLocal = f64::frameToLocal(bsdf.frame, -dir);
  const f64::BsdfDraw draw = f64::surfaceBsdfSample(bsdf, woLocal, glm::dvec4(0, 0.5, 0.25, 0.5));
  const glm::dvec3 wi = f64::frameToWorld(bsdf.frame, draw.wiLocal);
  EXPECT_GT(glm::dot(wi, glm::dvec3(0, std::sqrt(0.75), 0.5)), 0.995) << wi.x << " " << wi.y << " " << wi.z;
}

INSTANTIATE_TEST_SUITE_P(CurveModes, FibreFrame, ::testing::Values(CurveMode::Linear, CurveMode::CatmullRom),
                         [](const auto& info) { return info.param == CurveMode::Linear ? "Linear" : "CatmullRom"; });

// Each way of reaching a light is unbiased on its own where no light is a
// delta: the furball (environment + sphere light) renders the same with
// MIS, light sampling alone and BSDF sampling alone. Only the image-wide
// test of compareImages applies here (the summed difference over all pixel
// channels against its standard error, false-alarm rate 1e-4): alone, each
// strategy has samples too heavy-tailed for per-pixel z-tests (measured at
// 16x16: light sampling alone gives one pixel a mean of 0.067 at 192 spp
// and 0.246, standard deviation 1.73, at 2048 spp, where MIS gives 0.25 with
// 0.09). Per-pixel agreement of each strategy between CPU and GPU is
// GpuMatchesCpuPerKnob's.
TEST(LightStrategies, AgreeWithoutDeltaLights) {
  Scene scene = loadScene(HAIRVK_SCENES_DIR "/furball.json");
  scene.camera.width = scene.camera.height = 16;
  auto render = [&](LightStrategy strategy, uint32_t seed) {
    scene.integrator.lightStrategy = strategy;
    CpuRenderOptions options;
    options.spp = 192;
    options.seed = seed;
    return renderCpu(buildRenderScene(scene), scene.camera, scene.integrator, options).film;
  };
  const Film mis = render(LightStrategy::Mis, 1);
  for (LightStrategy strategy : {LightStrategy::LightOnly, LightStrategy::BsdfOnly}) {
    const test::ImageComparison c = test::compareImages(render(strategy, 2), mis);
    EXPECT_GT(c.noisyChannels, mis.sum.size());
    EXPECT_LE(std::abs(c.summedZ), c.summedZLimit) << "strategy " << int(strategy) << ": " << c;
  }
}

// Splitting long segments leaves the hair's solid as it was (a cone-sphere
// cut anywhere is the union of its parts): the furball renders the same
// with its segments (about 9 radii long) cut into pieces of 2 radii.
TEST(SegmentSplitting, RendersTheSameImage) {
  Scene scene = loadScene(HAIRVK_SCENES_DIR "/furball.json");
  scene.camera.width = scene.camera.height = 16;
  CpuRenderOptions options;
  options.spp = 128;
  options.seed = 1;
  const Film whole = renderCpu(buildRenderScene(scene), scene.camera, scene.integrator, options).film;
  for (ObjectDesc& o : scene.objects) o.maxSegmentLengthRadii = 2;
  const RenderScene splitScene = buildRenderScene(scene);
  options.seed = 2;
  const Film split = renderCpu(splitScene, scene.camera, scene.integrator, options).film;
  const test::ImageComparison c = test::compareImages(split, whole);
  EXPECT_GT(c.noisyChannels, whole.sum.size());
  EXPECT_TRUE(c.agrees()) << c;
}

// Light sampling: every sample's pdf is the one lightPdf gives its
// direction, a sphere's sample lands on the sphere, and the estimate of the
// irradiance of a directional light's cone at normal incidence is its E.
TEST(LightSampling, PdfsAgreeAndTheSunDeliversItsIrradiance) {
  LightDesc sun;
  sun.type = LightType::Directional;
  sun.direction = glm::normalize(glm::dvec3(0.3, 1, 0.2));
  sun.irradiance = glm::dvec3(2);
  sun.angularDiameterDeg = 0.53;
  const LightRecord sunRecord = directionalLightRecord(sun);
  f64::Light sphere;
  sphere.type = f64::LIGHT_SPHERE;
  sphere.radiance = glm::dvec3(1);
  sphere.center = glm::dvec3(1, 2, 3);
  sphere.radius = 0.5;
  const RenderSceneView sunView{{}, nullptr, 0, nullptr, 0, nullptr, 1, &sunRecord, nullptr};
  const f64::Light sunLight = f64::sceneLightAt(sunView, 0);
  const glm::dvec3 p(0.1, -0.2, 0.3);
  const int n = 4096;
  glm::dvec3 irradiance(0);
  for (int i = 0; i < n; ++i) {
    const glm::dvec2 u = glm::dvec2(f64::uniform4(glm::uvec4(i, 0, 0, 9)));
    const f64::LightSample s = f64::sampleLight(sunLight, p, u);
    ASSERT_NEAR(f64::lightPdf(sunLight, p, s.wi) / s.pdf, 1, 1e-9);
    irradiance += s.radiance * glm::dot(s.wi, glm::dvec3(sunRecord.direction)) / s.pdf;
    const f64::LightSample t = f64::sampleLight(sphere, p, u);
    ASSERT_NEAR(f64::lightPdf(sphere, p, t.wi) / t.pdf, 1, 1e-9);
    ASSERT_NEAR(glm::length(p + t.distance * t.wi - sphere.center), sphere.radius, 1e-9);
  }
  // float radiance and direction records: 1e-5 relative.
  EXPECT_NEAR(irradiance.x / n, 2, 2e-4);
  EXPECT_EQ(f64::lightPdf(sphere, sphere.center, glm::dvec3(0, 0, 1)), 0) << "no sampling from inside";
}

// The environment map's sampling: each sample's pdf is the one
// environmentMapPdf gives its direction and its radiance the texel there;
// the pdf integrates to 1 over the sphere; and sampled estimates of the
// map's total power match the exact sum over texels.
TEST(EnvironmentMapSampling, PdfIsConsistentAndNormalised) {
  RgbImage image{16, 8, {}};
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x)
      image.pixels.push_back(y == 2 ? glm::vec3(0) : glm::vec3(0.1f + x * (y + 1) * 0.05f, 0.5f, x == 3 ? 20.0f : 0.2f));
  const EnvironmentMap map = buildEnvironmentMap(image);
  ASSERT_EQ(map.width, 16u);
  RenderSceneView view{};
  view.environmentWidth = map.width;
  view.environmentHeight = map.height;
  view.environmentTexels = map.texels.data();
  view.environmentRowCdf = map.rowCdf.data();
  view.environmentColumnCdf = map.columnCdf.data();
  f64::Light light;
  light.type = f64::LIGHT_ENVIRONMENT_MAP;
  light.radiance = glm::dvec3(1);
  light.mapRotation = glm::dvec4(0, 0, 0, 1);

  double exactPower = 0;  // sum of green * the texel's solid angle
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x)
      exactPower += image.pixels[y * image.width + x].y * (2 * M_PI / image.width) *
                    (std::cos(y * M_PI / image.height) - std::cos((y + 1) * M_PI / image.height));
  const int n = 200000;
  double estimatedPower = 0, pdfIntegral = 0;
  for (int i = 0; i < n; ++i) {
    const glm::dvec4 u(f64::uniform4(glm::uvec4(i, 1, 2, 3)));
    const f64::LightSample s = f64::sampleEnvironmentMap(view, light, glm::dvec3(u));
    ASSERT_GT(s.pdf, 0);
    ASSERT_NEAR(f64::environmentMapPdf(view, light, s.wi) / s.pdf, 1, 1e-6) << i;
    ASSERT_EQ(f64::sceneLightRadianceAtInfinity(view, light, s.wi), s.radiance) << i;
    estimatedPower += s.radiance.y / s.pdf / n;
    pdfIntegral += f64::environmentMapPdf(view, light, f64::sampleUniformSphere(glm::dvec2(u.w, u.x))) * 4 * M_PI / n;
  }
  EXPECT_NEAR(pdfIntegral, 1, 0.02);
  EXPECT_NEAR(estimatedPower / exactPower, 1, 0.01);
}

}  // namespace
}  // namespace hairvk
