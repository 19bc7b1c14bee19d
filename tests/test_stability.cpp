// Numerical stability at the extremes (docs/stability.md): scenes and hair
// at the edges of their ranges, each rendered in float on the GPU and in
// double on the CPU from the same records. Every pixel must be finite and
// >= 0 on both, and the images must agree within their noise
// (test::compareImages: family-wise false-alarm rate 1e-4 per case over all
// pixel channels, plus the summed difference at 1e-4). Where float cannot
// agree (hair far from the origin), the case is a documented limit: finite,
// and the error of the image mean under the bound docs/stability.md gives.
//
// CI renders each case at 16x16 (the dense model at 100k segments); with
// HAIRVK_STABILITY_FULL set the same cases run at the benchmark's sizes
// (64x64, the dense model at 1M segments): tools/stability_report.sh.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <string>
#include <vector>

#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "bsdf_float_error_bound.h"
#include "shading/bsdf_probe.h"
#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "render_test_support.h"
#include "vk_test_fixture.h"

namespace hairvk {
namespace {

const bool kFullSize = std::getenv("HAIRVK_STABILITY_FULL") != nullptr;
const uint32_t kResolution = kFullSize ? 64 : 16;

// A stability case: the scene description (camera, integrator) and the
// records both renderers read.
struct CaseScene {
  Scene scene;
  RenderScene render;
};

// Camera, a sun (the 0.53 degree cone) and a dim environment, one hair
// material "hair" of moderate absorption; no objects. The sun is 8.6
// degrees off the normal plane of the sheets' strands (along y), on the
// camera's side, so their R and TRT lobes reflect it towards the camera
// even at beta_m = 0.01.
Scene baseScene(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double vfovDeg) {
  Scene scene;
  scene.camera.eye = eye;
  scene.camera.target = target;
  scene.camera.up = up;
  scene.camera.vfovDeg = vfovDeg;
  scene.camera.width = scene.camera.height = kResolution;
  LightDesc sun;
  sun.type = LightType::Directional;
  sun.direction = glm::normalize(glm::dvec3(0.5, 0.15, 0.85));
  sun.irradiance = glm::dvec3(3);
  sun.angularDiameterDeg = 0.53;
  LightDesc sky;
  sky.type = LightType::Environment;
  sky.radiance = glm::dvec3(0.2);
  scene.lights = {sun, sky};
  MaterialDesc hair;
  hair.name = "hair";
  hair.sigmaA = glm::dvec3(0.3, 0.5, 0.9);
  scene.materials = {hair};
  return scene;
}

ObjectDesc generatedHair(HairGenerator generator, uint32_t strands, uint32_t pointsPerStrand, float length) {
  ObjectDesc hair;
  hair.type = ObjectType::Hair;
  hair.where = "objects[0]";
  hair.generator = generator;
  hair.generatorParams.strandCount = strands;
  hair.generatorParams.pointsPerStrand = pointsPerStrand;
  hair.generatorParams.length = length;
  hair.generatorParams.seed = 3;
  return hair;
}

CaseScene fromObjects(Scene scene) {
  RenderScene render = buildRenderScene(scene);
  return {std::move(scene), std::move(render)};
}

// A hand-made model the generators cannot make, as buildRenderScene lays
// out hair: one shading record per segment, material 0.
CaseScene withHandMadeHair(Scene scene, const HairModel& model, CurveMode mode) {
  RenderScene render = buildRenderScene(scene);
  render.geometry.hairCurves = makeHairCurves(model, mode);
  render.shading.hairShading.assign(model.segmentCount(), HairShadingRecord{glm::vec3(scene.materials[0].sigmaA), 0});
  return {std::move(scene), std::move(render)};
}

// The straight sheet (x in [-0.5, 0.5], falling 1 along -y) seen face on
// under the sun, with its hair material changed by `edit`.
template <typename Edit>
CaseScene sheet(Edit edit) {
  Scene scene = baseScene({0, -0.5, 2.2}, {0, -0.5, 0}, {0, 1, 0}, 28);
  edit(scene.materials[0]);
  scene.objects = {generatedHair(HairGenerator::Straight, 1500, 8, 1)};
  return fromObjects(std::move(scene));
}

CaseScene nearlySpecularSun() {
  return sheet([](MaterialDesc& m) { m.betaM = m.betaN = 0.01; });
}
CaseScene roughest() {
  return sheet([](MaterialDesc& m) { m.betaM = m.betaN = 1; });
}
CaseScene etaNearOne() {
  return sheet([](MaterialDesc& m) { m.eta = 1.01; });
}
CaseScene etaHigh() {
  return sheet([](MaterialDesc& m) { m.eta = 2.5; });
}
CaseScene blackHair() {
  return sheet([](MaterialDesc& m) { m.sigmaA = glm::dvec3(1e3); });
}

// A bundle of 20 x 20 strands falling 10 along -y from y = 0, swaying
// gently (so cubic curves differ from linear ones; slope under 0.5
// degrees), seen by a camera above looking down the bundle: every ray is
// within ~1.4 degrees of the strands (theta_o beyond 88 degrees).
CaseScene grazing(CurveMode mode) {
  HairModel model;
  uint32_t state = 12345;
  auto uniform = [&state] {  // [0, 1), a fixed LCG so the model is the same everywhere
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) * (1.0f / 16777216.0f);
  };
  constexpr int kSide = 20, kPoints = 12;
  constexpr float kLength = 10;
  for (int i = 0; i < kSide; ++i) {
    for (int k = 0; k < kSide; ++k) {
      model.strandFirstPoint.push_back(uint32_t(model.points.size()));
      const float x = 0.6f * ((i + uniform()) / kSide - 0.5f), z = 0.6f * ((k + uniform()) / kSide - 0.5f);
      const float phase = 6.2831853f * uniform();
      for (int p = 0; p < kPoints; ++p) {
        const float y = -kLength * float(p) / float(kPoints - 1);
        model.points.push_back(glm::vec3(x + 0.003f * std::sin(phase + 3 * y), y, z));
        model.radii.push_back(0.004f);
      }
    }
  }
  model.strandFirstPoint.push_back(uint32_t(model.points.size()));
  Scene scene = baseScene({0, 10, 0}, {0.1, -10, 0.06}, {0, 0, 1}, 2);
  return withHandMadeHair(std::move(scene), model, mode);
}

// One straight fibre of radius 1 seen side on through a camera so narrow
// that its rays are nearly parallel and every hair hit has h in
// [0.997, 1].
CaseScene silhouette() {
  HairModel model;
  model.points = {glm::vec3(-20, 0, 0), glm::vec3(20, 0, 0)};
  model.radii = {1.0f, 1.0f};
  model.strandFirstPoint = {0, 2};
  const double distance = 30, halfHeight = 0.002;
  Scene scene = baseScene({0, 0.999, distance}, {0, 0.999, 0}, {0, 1, 0},
                          glm::degrees(2 * std::atan(halfHeight / distance)));
  return withHandMadeHair(std::move(scene), model, CurveMode::Linear);
}

// The sheet, radius 1e-3, moved `offset` along x with the camera. Float's
// spacing is 2^-10 ~ 1e-3, the fibre radius, at 1e4 and 2^-7 (8 radii) at
// 1e5: float hit positions start bounce and shadow rays up to half a
// spacing off the fibre. At 1e4 that biases the image by ~1%, a documented
// limit (docs/stability.md); at 1e5 no bias is found.
CaseScene farFromOrigin(double offset) {
  const glm::dvec3 shift(offset, 0, 0);
  Scene scene = baseScene(shift + glm::dvec3(0, -0.5, 1), shift + glm::dvec3(0, -0.5, 0), {0, 1, 0}, 30);
  ObjectDesc hair = generatedHair(HairGenerator::Straight, 2000, 8, 1);
  hair.transform = glm::translate(glm::dmat4(1), shift);
  hair.radiusOverride = 1e-3;
  scene.objects = {hair};
  return fromObjects(std::move(scene));
}

// 20000 strands of radius 1e-5 seen from 0.6 through a 4 degree camera, so
// a pixel covers ~50 fibres, ~40% of it.
CaseScene thinRadius() {
  Scene scene = baseScene({0, -0.5, 0.6}, {0, -0.5, 0}, {0, 1, 0}, 4);
  ObjectDesc hair = generatedHair(HairGenerator::Straight, 20000, 4, 1);
  hair.radiusOverride = 1e-5;
  scene.objects = {hair};
  return fromObjects(std::move(scene));
}

// Curly hair without randomness: helices of radius 0.01 with 3 turns over
// length 0.5, whose curvature radius (R^2 + c^2) / R is 0.070, as fibres of
// radius 0.07: each turn touches the next, and the 0.005-long segments lie
// deep inside their neighbours.
CaseScene curvatureRadius(CurveMode mode) {
  Scene scene = baseScene({0, -0.25, 2.4}, {0, -0.25, 0}, {0, 1, 0}, 30);
  ObjectDesc hair = generatedHair(HairGenerator::Curly, 60, 97, 0.5);
  hair.generatorParams.randomness = 0;
  hair.radiusOverride = 0.07;
  hair.curveMode = mode;
  scene.objects = {hair};
  return fromObjects(std::move(scene));
}

// The fur ball at 100k segments (1M at full size), so the BVH is deep.
CaseScene denseModel() {
  Scene scene = baseScene({0, 0.6, 4.2}, {0, 0, 0}, {0, 1, 0}, 40);
  scene.objects = {kFullSize ? generatedHair(HairGenerator::FurBall, 62500, 17, 0.5)
                             : generatedHair(HairGenerator::FurBall, 12500, 9, 0.5)};
  return fromObjects(std::move(scene));
}

// sigma_a = 0 in the white furnace (scenes/furnace.json), with its hair
// material changed by `edit`: no energy may be lost or gained.
template <typename Edit>
CaseScene whiteFurnace(Edit edit) {
  Scene scene = test::whiteFurnaceScene(HAIRVK_SCENES_DIR "/furnace.json", false, {});
  scene.camera.width = scene.camera.height = kResolution;
  edit(scene.materials[0]);
  return fromObjects(std::move(scene));
}

CaseScene whiteFurnaceAsShipped() {
  return whiteFurnace([](MaterialDesc&) {});
}
// Nearly specular under uniform light: BSDF sampling alone carries the
// estimate with little noise, so any float loss in Mp, Np or their
// sampling at beta = 0.01 shows.
CaseScene nearlySpecularFurnace() {
  return whiteFurnace([](MaterialDesc& m) { m.betaM = m.betaN = 0.01; });
}

struct StabilityCase {
  const char* name;
  CaseScene (*build)();
  uint32_t spp;
  bool whiteFurnace = false;
  // > 0: a documented limit (docs/stability.md), where float cannot agree
  // with double; the bound on |relative error of the image mean|.
  double knownLimitMeanError = 0;
};

size_t nonFiniteOrNegative(const Film& film) {
  size_t bad = 0;
  for (size_t i = 0; i < film.sum.size(); ++i)
    for (int c = 0; c < 3; ++c)
      bad += !(std::isfinite(film.sum[i][c]) && film.sum[i][c] >= 0 && std::isfinite(film.sumSquares[i][c]));
  return bad;
}

double imageMean(const Film& film) {
  double sum = 0;
  for (const glm::dvec3& s : film.sum) sum += s.x + s.y + s.z;
  return sum / (3.0 * double(film.sum.size()) * film.samplesPerPixel);
}

void PrintTo(const StabilityCase& c, std::ostream* out) { *out << c.name; }

class Stability : public test::VulkanTest, public ::testing::WithParamInterface<StabilityCase> {};

TEST_P(Stability, FloatGpuAgreesWithDoubleCpu) {
  const StabilityCase& c = GetParam();
  const CaseScene s = c.build();
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
  };
  GpuRenderOptions gpuOptions;
  gpuOptions.spp = c.spp;
  gpuOptions.settings.seed = 7;
  // Bounds each submission's work (paths are fixed by pixel and sample, so
  // the pool changes only the summation order): at full size on lavapipe a
  // slow case (hair at 1e6, docs/stability.md) outlasted the 60 s fence wait.
  gpuOptions.settings.poolSize = 1u << 16;
  const Clock::time_point gpuStart = Clock::now();
  const Film gpu = renderGpu(ctx(), s.render, s.scene.camera, s.scene.integrator, gpuOptions).film;
  const double gpuSeconds = seconds(gpuStart);
  CpuRenderOptions cpuOptions;
  cpuOptions.spp = c.spp;
  cpuOptions.seed = 8;
  cpuOptions.precision = Precision::Double;
  const Clock::time_point cpuStart = Clock::now();
  const Film cpu = renderCpu(s.render, s.scene.camera, s.scene.integrator, cpuOptions).film;
  const double cpuSeconds = seconds(cpuStart);
  ASSERT_EQ(gpu.samplesPerPixel, c.spp);

  const size_t gpuBad = nonFiniteOrNegative(gpu), cpuBad = nonFiniteOrNegative(cpu);
  EXPECT_EQ(gpuBad, 0u) << "GPU pixel channels not finite or negative";
  EXPECT_EQ(cpuBad, 0u) << "CPU pixel channels not finite or negative";
  const test::ImageComparison comparison = test::compareImages(gpu, cpu);
  ASSERT_GT(comparison.noisyChannels, gpu.sum.size()) << "the hair should cover much of the image";
  // The relative error of the image mean, and the smallest one the summed
  // test would detect (its limit times the standard error of the sum).
  const double cpuMean = imageMean(cpu);
  const double meanError = (imageMean(gpu) - cpuMean) / cpuMean;
  if (c.knownLimitMeanError > 0)
    EXPECT_LE(std::abs(meanError), c.knownLimitMeanError) << comparison;
  else
    EXPECT_TRUE(comparison.agrees()) << comparison;
  if (c.whiteFurnace) {
    test::expectFurnaceConverges(gpu);
    test::expectFurnaceConverges(cpu);
  }
  const double channels = 3.0 * double(cpu.sum.size());
  std::printf("| %s | %ux%u x %u | %zu | %.2f (%.2f) | %.2f (%.2f) | %+.1e | %.1e | %zu / %zu | %.1f | %.1f |\n",
              c.name, gpu.width, gpu.height, c.spp, s.render.shading.hairShading.size(), comparison.largestZ,
              comparison.zLimit, comparison.summedZ, comparison.summedZLimit, meanError,
              comparison.summedZLimit * comparison.summedStandardError / (cpuMean * channels), gpuBad, cpuBad,
              gpuSeconds, cpuSeconds);
}

CaseScene grazingLinear() { return grazing(CurveMode::Linear); }
CaseScene grazingCatmullRom() { return grazing(CurveMode::CatmullRom); }
CaseScene farFromOrigin1e4() { return farFromOrigin(1e4); }
CaseScene farFromOrigin1e5() { return farFromOrigin(1e5); }
CaseScene curvatureRadiusLinear() { return curvatureRadius(CurveMode::Linear); }
CaseScene curvatureRadiusCatmullRom() { return curvatureRadius(CurveMode::CatmullRom); }

INSTANTIATE_TEST_SUITE_P(Cases, Stability,
                         ::testing::Values(StabilityCase{"NearlySpecularSun", nearlySpecularSun, 256},
                                           StabilityCase{"NearlySpecularFurnace", nearlySpecularFurnace, 64, true},
                                           StabilityCase{"Roughest", roughest, 128},
                                           StabilityCase{"GrazingLinear", grazingLinear, 128},
                                           StabilityCase{"GrazingCatmullRom", grazingCatmullRom, 128},
                                           StabilityCase{"Silhouette", silhouette, 128},
                                           StabilityCase{"FarFromOrigin", farFromOrigin1e4, 128, false, 0.05},
                                           StabilityCase{"FarFromOrigin1e5", farFromOrigin1e5, 128},
                                           StabilityCase{"ThinRadius", thinRadius, 128},
                                           StabilityCase{"CurvatureRadiusLinear", curvatureRadiusLinear, 128},
                                           StabilityCase{"CurvatureRadiusCatmullRom", curvatureRadiusCatmullRom, 128},
                                           StabilityCase{"EtaNearOne", etaNearOne, 128},
                                           StabilityCase{"EtaHigh", etaHigh, 128},
                                           StabilityCase{"WhiteFurnace", whiteFurnaceAsShipped, 64, true},
                                           StabilityCase{"BlackHair", blackHair, 128},
                                           StabilityCase{"DenseModel", denseModel, 64}),
                         [](const auto& info) { return std::string(info.param.name); });

// The hair BSDF along the fibre (issue 16): wo and wi at 1e-3 to 1e-7 rad
// from the tangent (+-x), at h = +-1, eta 1.001 to 2.5, beta_m and beta_n
// 0.01 to 1, sigma_a 0 and 0.5, tilt 2 degrees and -5. There cos theta is
// tiny while sin theta rounds to +-1, F -> 1 and the residual lobe's Mp
// reaches 1e3-1e4, so a float 1 - sin^2 or 1 - F turns an exact 4.6e-12
// into 2.84. Every query (exact floats; azimuths from a seeded generator,
// seed 16) must agree with the double reference within floatErrorBound
// (tests/bsdf_float_error_bound.h), in the CPU's float build of the shared
// math and in the GPU kernel.
std::vector<BsdfQuery> nearTangentQueries() {
  std::mt19937 random(16);
  std::uniform_real_distribution<double> azimuth(0, 2 * 3.14159265358979323846);
  const auto nearTangent = [&](double offset, double along) {
    const double phi = azimuth(random);
    return glm::dvec3(glm::vec3(along * std::cos(offset), std::sin(offset) * std::cos(phi),
                                std::sin(offset) * std::sin(phi)));
  };
  std::vector<BsdfQuery> queries;
  const double degree = 3.14159265358979323846 / 180;
  for (double h : {-1.0, 1.0})
    for (double eta : {1.001, 1.55, 2.5})
      for (double betaM : {0.01, 0.1, 1.0})
        for (double betaN : {0.01, 0.3, 1.0})
          for (double sigmaA : {0.0, 0.5})
            for (double alpha : {2 * degree, -5 * degree})
              for (double offsetO : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7})
                for (double offsetI : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7})
                  for (double alongO : {-1.0, 1.0})
                    for (double alongI : {-1.0, 1.0}) {
                      BsdfQuery q;
                      q.h = h;
                      q.eta = double(float(eta));
                      q.betaM = double(float(betaM));
                      q.betaN = double(float(betaN));
                      q.alpha = double(float(alpha));
                      q.sigmaA = glm::dvec3(double(float(sigmaA)));
                      q.wo = nearTangent(offsetO, alongO);
                      q.wi = nearTangent(offsetI, alongI);
                      queries.push_back(q);
                    }
  return queries;
}

// The number of queries whose f or pdf is outside the bound; prints the first few.
size_t outsideTheFloatBound(const std::vector<BsdfQuery>& queries, const std::vector<BsdfResult>& floats,
                            const std::vector<BsdfResult>& doubles, const char* label) {
  size_t outside = 0;
  double worstRatio = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    const test::ErrorBound bound = test::floatErrorBound(queries[i], 0);
    double ratio = std::abs(floats[i].pdf - doubles[i].pdf) / bound.pdf;
    for (int k = 0; k < 3; ++k) ratio = std::max(ratio, std::abs(floats[i].f[k] - doubles[i].f[k]) / bound.f[k]);
    worstRatio = std::max(worstRatio, ratio);
    if (!(ratio <= 1) && outside++ < 5) {
      const BsdfQuery& q = queries[i];
      std::printf("%s outside the bound: h=%g eta=%.9g beta_m=%.9g beta_n=%.9g alpha=%.9g sigma_a=%g wo=(%.9g, %.9g, %.9g) "
                  "wi=(%.9g, %.9g, %.9g): f %.6g (double %.6g, bound %.3g), pdf %.6g (double %.6g, bound %.3g)\n",
                  label, q.h, q.eta, q.betaM, q.betaN, q.alpha, q.sigmaA.x, q.wo.x, q.wo.y, q.wo.z, q.wi.x, q.wi.y,
                  q.wi.z, floats[i].f.x, doubles[i].f.x, bound.f.x, floats[i].pdf, doubles[i].pdf, bound.pdf);
    }
  }
  std::printf("%s: %zu queries along the fibre, %zu outside the bound, worst error / bound %.3g\n", label,
              queries.size(), outside, worstRatio);
  return outside;
}

TEST(BsdfNearTangent, CpuFloatAgreesWithDoubleWithinTheFloatErrorBound) {
  const std::vector<BsdfQuery> queries = nearTangentQueries();
  const std::vector<BsdfResult> doubles = probeBsdfCpu(queries, ProbeMode::Evaluate, Precision::Double);
  const std::vector<BsdfResult> floats = probeBsdfCpu(queries, ProbeMode::Evaluate, Precision::Float);
  EXPECT_EQ(outsideTheFloatBound(queries, floats, doubles, "CPU float"), 0u);
}

using BsdfNearTangentGpu = test::VulkanTest;

TEST_F(BsdfNearTangentGpu, GpuAgreesWithDoubleWithinTheFloatErrorBound) {
  const std::vector<BsdfQuery> queries = nearTangentQueries();
  const std::vector<BsdfResult> doubles = probeBsdfCpu(queries, ProbeMode::Evaluate, Precision::Double);
  const std::vector<BsdfResult> gpu = probeBsdfGpu(ctx(), queries, ProbeMode::Evaluate);
  EXPECT_EQ(outsideTheFloatBound(queries, gpu, doubles, "GPU"), 0u);
}

// The example of issue 16, exactly: h = -1, beta_m 0.01, beta_n 1, alpha 2
// degrees, eta 2.5, sigma_a 0, wo and wi about 8e-5 and 6e-5 rad from the
// tangent. The double reference gives f = 4.586e-12 and pdf 7.11e-17 (only
// R reaches wi; F = 1 exactly at h = -1); float gave 2.84 and 4.4e-5.
TEST(BsdfNearTangent, IssueExampleIsRightInFloat) {
  BsdfQuery q;
  q.h = -1;
  q.betaM = double(0.01f);
  q.betaN = 1;
  q.alpha = double(float(2 * 3.14159265358979323846 / 180));
  q.eta = 2.5;
  q.wo = glm::dvec3(glm::vec3(-1, -7.84e-5f, -2.67e-5f));
  q.wi = glm::dvec3(glm::vec3(1, -5.91e-5f, -1.55e-5f));
  const std::vector<BsdfQuery> queries = {q};
  const BsdfResult exact = probeBsdfCpu(queries, ProbeMode::Evaluate, Precision::Double)[0];
  const BsdfResult single = probeBsdfCpu(queries, ProbeMode::Evaluate, Precision::Float)[0];
  EXPECT_NEAR(exact.f.x, 4.586e-12, 1e-15);
  EXPECT_NEAR(single.f.x / exact.f.x, 1, 1e-3);
  EXPECT_NEAR(single.pdf / exact.pdf, 1, 1e-3);
}

}  // namespace
}  // namespace hairvk
