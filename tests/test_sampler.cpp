// The samplers and pixel filters (shaders/common/rng.glsl, shaders/render/camera.glsl) and
// what they do to images: the Sobol sampler's pairs are stratified as
// claimed, its numbers are uniform and its dimensions independent, the
// filters are sampled by their own CDFs, lights are chosen uniformly or by
// power, and a
// uniformly lit plane at 1 spp keeps its exact mean with uncorrelated errors
// between neighbouring pixels for every sampler and filter.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "chi_square.h"
#include "render/cpu_renderer.h"
#include "math/render_math.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "render_test_support.h"

namespace hairvk {
namespace {

glm::dvec2 pairOf(const glm::dvec4& u, bool primary) {
  return primary ? glm::dvec2(u.y, u.z) : glm::dvec2(u.x, u.w);
}

// Every aligned block of 2^k samples of one pixel and dimension has exactly
// one point in each elementary interval [i 2^-a, (i+1) 2^-a) x [j 2^-(k-a),
// (j+1) 2^-(k-a)) of either pair, for every a: a (0, k, 2)-net. An exact
// property, so no tolerance; checked for k up to 12, two blocks, several
// pixels, dimensions (camera, light and BSDF of the first bounces) and seeds.
TEST(SobolSampler, EveryPairIsANetInEveryAlignedBlock) {
  for (uint32_t seed : {1u, 77u}) {
    for (uint32_t pixel : {0u, 1u, 4095u, 123457u}) {
      for (uint32_t dimension = 0; dimension < 9; ++dimension) {
        for (uint32_t k = 0; k <= 12; ++k) {
          for (uint32_t block : {0u, 3u}) {
            std::vector<glm::dvec4> points;
            for (uint32_t i = 0; i < (1u << k); ++i)
              points.push_back(f64::sample4(f64::SAMPLER_SOBOL, pixel, (block << k) + i, dimension, seed));
            for (bool primary : {true, false}) {
              for (uint32_t a = 0; a <= k; ++a) {
                std::vector<int> count(size_t(1) << k, 0);
                for (const glm::dvec4& u : points) {
                  const glm::dvec2 p = pairOf(u, primary);
                  const size_t cell = (size_t(p.x * double(1u << a)) << (k - a)) + size_t(p.y * double(1u << (k - a)));
                  ++count[cell];
                }
                for (size_t c = 0; c < count.size(); ++c)
                  ASSERT_EQ(count[c], 1) << "seed " << seed << " pixel " << pixel << " dimension " << dimension
                                         << " 2^" << k << " points, block " << block << ", pair "
                                         << (primary ? "(y, z)" : "(x, w)") << ", intervals 2^-" << a << " x 2^-"
                                         << k - a << ", cell " << c;
              }
            }
          }
        }
      }
    }
  }
}

// Chi-square of points in [0, 1)^2 on an n x n grid against uniform.
double uniformGridPValue(const std::vector<glm::dvec2>& points, int n) {
  std::vector<double> observed(size_t(n * n), 0), expected(size_t(n * n), double(points.size()) / (n * n));
  for (const glm::dvec2& p : points) observed[size_t(int(p.x * n) * n + int(p.y * n))] += 1;
  return test::chiSquareTest(observed, expected).pValue;
}

// Owen scrambling makes each number uniform: over 8192 pixels, a fixed
// sample's numbers in each component pair, and pairs taken from different
// dimensions (camera against light, light against BSDF) and from the two
// pairs of one draw, fill an 8 x 8 grid uniformly. Within one pixel, the
// first 4096 samples of two different dimensions are independent (so the
// shuffles differ: equal ones would put the points on a curve). Each
// chi-square at significance 1e-4 (seeded, so deterministic).
TEST(SobolSampler, NumbersAreUniformAndDimensionsIndependent) {
  const uint32_t seed = 5;
  for (uint32_t index : {0u, 1u, 6u}) {
    std::vector<glm::dvec2> primary, secondary, across, cameraLight, lightBsdf;
    for (uint32_t pixel = 0; pixel < 8192; ++pixel) {
      const glm::dvec4 camera = f64::sample4(f64::SAMPLER_SOBOL, pixel, index, 0, seed);
      const glm::dvec4 light = f64::sample4(f64::SAMPLER_SOBOL, pixel, index, 1, seed);
      const glm::dvec4 bsdf = f64::sample4(f64::SAMPLER_SOBOL, pixel, index, 2, seed);
      primary.push_back(pairOf(camera, true));
      secondary.push_back(pairOf(camera, false));
      across.emplace_back(camera.y, camera.x);
      cameraLight.emplace_back(camera.y, light.y);
      lightBsdf.emplace_back(light.z, bsdf.w);
    }
    for (const auto* points : {&primary, &secondary, &across, &cameraLight, &lightBsdf})
      EXPECT_GT(uniformGridPValue(*points, 8), 1e-4) << "sample " << index;
  }
  for (uint32_t pixel : {0u, 99u}) {
    std::vector<glm::dvec2> points;
    for (uint32_t i = 0; i < 4096; ++i)
      points.emplace_back(f64::sample4(f64::SAMPLER_SOBOL, pixel, i, 0, seed).y,
                          f64::sample4(f64::SAMPLER_SOBOL, pixel, i, 4, seed).y);
    EXPECT_GT(uniformGridPValue(points, 8), 1e-4) << "pixel " << pixel;
  }
}

// A different seed gives another scramble: the same pixel's samples differ.
TEST(SobolSampler, SeedsGiveDifferentPoints) {
  int equal = 0;
  for (uint32_t i = 0; i < 256; ++i)
    equal += f64::sample4(f64::SAMPLER_SOBOL, 7, i, 0, 1) == f64::sample4(f64::SAMPLER_SOBOL, 7, i, 0, 2);
  EXPECT_EQ(equal, 0);
}

// The filter shapes as Cycles defines them, over t in [0, 1] = their
// support, written here independently of the shader's CDF: the Gaussian's
// sigma is a sixth of its support (width / 4 of 1.5 x width).
double filterShape(uint32_t filter, double t) {
  if (filter == f64::PIXEL_FILTER_GAUSSIAN) return std::exp(-18 * (t - 0.5) * (t - 0.5));
  const double a = 2 * M_PI * t;
  return 0.35875 - 0.48829 * std::cos(a) + 0.14128 * std::cos(2 * a) - 0.01168 * std::cos(3 * a);
}

// samplePixelFilter1D inverts the filter's CDF: the CDF from Simpson
// quadrature of the shape (20000 intervals, error < 1e-12) at the sampled
// t equals u, to 1e-9 for Blackman-Harris (closed form) and 5e-7 for the
// Gaussian (erf approximated to 1.5e-7); float samples stay within 2e-6 of
// the double ones. The box is the identity.
TEST(PixelFilters, SamplingInvertsTheFilterCdf) {
  for (uint32_t filter : {f64::PIXEL_FILTER_GAUSSIAN, f64::PIXEL_FILTER_BLACKMAN_HARRIS}) {
    const int intervals = 20000;
    std::vector<double> cdf(intervals + 1, 0);
    for (int i = 0; i < intervals; ++i) {
      const double t0 = double(i) / intervals, t1 = double(i + 1) / intervals;
      cdf[i + 1] = cdf[i] + (t1 - t0) / 6 *
                                (filterShape(filter, t0) + 4 * filterShape(filter, 0.5 * (t0 + t1)) + filterShape(filter, t1));
    }
    const double total = cdf[intervals];
    auto cdfAt = [&](double t) {  // Simpson from the nearest node below, normalised
      const int i = std::min(intervals - 1, int(t * intervals));
      const double t0 = double(i) / intervals;
      const double piece = (t - t0) / 6 * (filterShape(filter, t0) + 4 * filterShape(filter, 0.5 * (t0 + t)) + filterShape(filter, t));
      return (cdf[i] + piece) / total;
    };
    const double tolerance = filter == f64::PIXEL_FILTER_GAUSSIAN ? 5e-7 : 1e-9;
    for (int j = 0; j <= 1000; ++j) {
      const double u = std::min(double(j) / 1000, 1 - 1.0 / 16777216);  // the largest u < 1 in float
      const double t = f64::samplePixelFilter1D(filter, u);
      ASSERT_GE(t, 0);
      ASSERT_LE(t, 1);
      EXPECT_NEAR(cdfAt(t), u, tolerance) << "filter " << filter << " u " << u;
      EXPECT_NEAR(double(f32::samplePixelFilter1D(filter, float(u))), t, 2e-6) << "filter " << filter << " u " << u;
    }
  }
  for (double u : {0.0, 0.25, 0.999})
    EXPECT_EQ(f64::samplePixelFilter1D(f64::PIXEL_FILTER_BOX, u), u);
  // Supports as Cycles' widths mean them: Blackman-Harris 1.5 reaches 1.5
  // px from the centre, the Gaussian 1.5 (sigma 0.375) 1.125 px, the box 1
  // 0.5 px.
  const glm::dvec2 offset = f64::samplePixelFilter(f64::PIXEL_FILTER_BLACKMAN_HARRIS, 1.5, glm::dvec2(0, 0.5));
  EXPECT_NEAR(offset.x, -1.5, 1e-6);
  EXPECT_NEAR(offset.y, 0, 1e-12);
  EXPECT_NEAR(f64::samplePixelFilter(f64::PIXEL_FILTER_GAUSSIAN, 1.5, glm::dvec2(0, 0.5)).x, -1.125, 1e-6);
  EXPECT_NEAR(f64::samplePixelFilter(f64::PIXEL_FILTER_BOX, 1.0, glm::dvec2(0, 0.5)).x, -0.5, 1e-12);
}

// A diffuse floor (reflectance 0.5) filling the view, under a delta sun
// and a constant sky: every pixel's exact value is rho (E cos / pi + L).
Scene litPlaneScene() {
  Scene scene = parseScene(R"({
    "camera": {"look_at": {"eye": [0, 1, 0], "target": [0, 0, 0], "up": [0, 0, -1]}, "vfov_deg": 40,
               "resolution": [64, 64]},
    "integrator": {"max_depth": 4},
    "lights": [
      {"type": "directional", "direction": [0.36, 0.8, 0.48], "irradiance": [2, 2, 2]},
      {"type": "environment", "radiance": [0.25, 0.25, 0.25]}
    ],
    "materials": {"floor": {"type": "diffuse", "reflectance": [0.5, 0.5, 0.5]}},
    "objects": [{"type": "mesh", "file": "floor.obj", "transform": {"scale": 100}, "material": "floor"}]
  })", HAIRVK_SCENES_DIR "/lit_plane.json");
  return scene;
}

// rho (E cos / pi + L) for the lit plane's sun, sky and floor.
double litPlaneExactValue() {
  const double cosine = 0.8 / std::sqrt(0.36 * 0.36 + 0.8 * 0.8 + 0.48 * 0.48);
  return 0.5 * (2 * cosine / M_PI + 0.25);
}

Film renderLitPlane(const Scene& scene, uint32_t spp) {
  CpuRenderOptions options;
  options.spp = spp;
  options.seed = 31;
  return renderCpu(buildRenderScene(scene), scene.camera, scene.integrator, options).film;
}

struct PlaneCase {
  const char* name;
  SamplerKind sampler;
  PixelFilterKind filter;
  double width;
};

class LitPlane : public ::testing::TestWithParam<PlaneCase> {};

// At 1 spp, 4096 pixels: the mean error over the image is within z(1e-4,
// two-sided) = 3.89 standard errors (from the spread of the pixels, which
// are independent) of 0, and the correlation of each pixel's error with its
// right and lower neighbour's is within 3.89 / sqrt(pairs) of 0 (a constant
// image: the filter adds no correlation). The sky's BSDF and light samples
// and the choice between the lights make the noise: the sky is
// light-sampled here (sampleConstantEnvironment), since left to BSDF
// sampling, as by default, the plane has none (the next test).
TEST_P(LitPlane, OneSampleMeanIsExactAndNeighboursUncorrelated) {
  Scene scene = litPlaneScene();
  scene.integrator.sampleConstantEnvironment = true;
  scene.camera.sampling = {GetParam().sampler, GetParam().filter, GetParam().width};
  const Film film = renderLitPlane(scene, 1);
  const double exact = litPlaneExactValue();
  const uint32_t w = film.width, h = film.height;
  std::vector<double> error(film.sum.size());
  double sum = 0, sumSquares = 0;
  for (size_t i = 0; i < error.size(); ++i) {
    error[i] = film.sum[i].y - exact;
    sum += error[i];
    sumSquares += error[i] * error[i];
  }
  const double n = double(error.size());
  const double mean = sum / n, variance = sumSquares / n - mean * mean;
  const double z = test::twoSidedNormalQuantile(1e-4);
  ASSERT_GT(variance, 0) << "the sky should make the pixels noisy";
  EXPECT_LE(std::abs(mean), z * std::sqrt(variance / n)) << "mean error " << mean << ", exact " << exact;
  for (int direction = 0; direction < 2; ++direction) {
    double product = 0;
    size_t pairs = 0;
    for (uint32_t y = 0; y + direction < h; ++y)
      for (uint32_t x = 0; x + 1 - direction < w; ++x) {
        const size_t a = size_t(y) * w + x, b = direction == 0 ? a + 1 : a + w;
        product += (error[a] - mean) * (error[b] - mean);
        ++pairs;
      }
    const double correlation = product / double(pairs) / variance;
    EXPECT_LE(std::abs(correlation), z / std::sqrt(double(pairs))) << (direction == 0 ? "right" : "lower")
                                                                    << " neighbour correlation " << correlation;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Samplings, LitPlane,
    ::testing::Values(PlaneCase{"SobolBlackmanHarris", SamplerKind::Sobol, PixelFilterKind::BlackmanHarris, 1.5},
                      PlaneCase{"SobolGaussian", SamplerKind::Sobol, PixelFilterKind::Gaussian, 2.0},
                      PlaneCase{"SobolBox", SamplerKind::Sobol, PixelFilterKind::Box, 1.0},
                      PlaneCase{"IndependentBlackmanHarris", SamplerKind::Independent, PixelFilterKind::BlackmanHarris, 1.5},
                      PlaneCase{"IndependentBox", SamplerKind::Independent, PixelFilterKind::Box, 1.0}),
    [](const auto& info) { return std::string(info.param.name); });

// By default the constant sky is left to BSDF sampling: cosine sampling
// makes its term exactly rho L, and the sun, the only light sampled, its
// exact rho E cos / pi, so every sample of every pixel is the exact value,
// to float rounding (1e-6). Light-sampling the sky instead, or a sky MIS
// weight below 1, would scatter the samples (the previous test's noise).
TEST(LitPlane, ConstantSkyLeftToBsdfSamplingMakesEverySampleExact) {
  const Film film = renderLitPlane(litPlaneScene(), 4);
  const double exact = litPlaneExactValue();
  for (size_t i = 0; i < film.sum.size(); ++i) {
    const test::PixelEstimate e = test::pixelEstimate(film, i, 1);
    EXPECT_NEAR(e.mean, exact, 1e-6) << "pixel " << i;
    EXPECT_LE(std::sqrt(e.variance), 1e-6) << "pixel " << i;
  }
}

// The lit plane's sun and sky and a sphere light, the sky (a constant
// environment) sampled by next-event estimation like the others.
Scene threeLightScene(LightSelection selection) {
  Scene scene = litPlaneScene();
  scene.integrator.lightSelection = selection;
  scene.integrator.sampleConstantEnvironment = true;
  LightDesc sphere;
  sphere.type = LightType::Sphere;
  sphere.center = glm::dvec3(0, 5, 0);
  sphere.radius = 0.5;
  sphere.radiance = glm::dvec3(3);
  scene.lights.push_back(sphere);
  return scene;
}

// "uniform" (the default) gives each light with power the same chance; the
// intervals tile [0, 1).
TEST(LightSelection, UniformGivesEveryLightTheSameProbability) {
  EXPECT_EQ(Scene().integrator.lightSelection, LightSelection::Uniform);
  const RenderScene render = buildRenderScene(threeLightScene(LightSelection::Uniform));
  ASSERT_EQ(render.shading.lights.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(render.shading.lights[i].selectionProbability, 1.0 / 3, 1e-7) << i;
    EXPECT_NEAR(render.shading.lights[i].selectionCdf, i / 3.0, 1e-7) << i;
  }
  const RenderSceneView view = render.view();
  EXPECT_EQ(f64::selectLight(view, 0.0), 0u);
  EXPECT_EQ(f64::selectLight(view, 0.5), 1u);
  EXPECT_EQ(f64::selectLight(view, 1 - 1e-12), 2u);
}

// By default a constant environment is left to BSDF sampling: never
// chosen, by either selection, while the other lights share [0, 1); light
// sampling alone (which has no other way to reach it) still samples it.
TEST(LightSelection, ConstantEnvironmentIsLeftToBsdfSamplingByDefault) {
  EXPECT_FALSE(Scene().integrator.sampleConstantEnvironment);
  for (LightSelection selection : {LightSelection::Uniform, LightSelection::Power}) {
    Scene scene = threeLightScene(selection);
    scene.integrator.sampleConstantEnvironment = false;
    const RenderScene render = buildRenderScene(scene);
    ASSERT_EQ(render.shading.lights.size(), 3u);
    EXPECT_EQ(render.shading.lights[1].selectionProbability, 0.0f) << lightSelectionName(selection);
    EXPECT_NEAR(render.shading.lights[0].selectionProbability + render.shading.lights[2].selectionProbability, 1, 1e-6);
    const RenderSceneView view = render.view();
    for (double u : {0.0, 0.25, 0.5, 0.75, 1 - 1e-12}) EXPECT_NE(f64::selectLight(view, u), 1u) << u;

    scene.integrator.lightStrategy = LightStrategy::LightOnly;
    EXPECT_GT(buildRenderScene(scene).shading.lights[1].selectionProbability, 0.0f) << lightSelectionName(selection);
  }
}

// "power": in proportion to the power the scene receives: a sun of
// irradiance E against a sky of radiance L over the same cross-section take
// E : 4 pi L, a sphere light 4 pi^2 r^2 L; the intervals tile [0, 1).
TEST(LightSelection, ProbabilitiesFollowPower) {
  const RenderScene render = buildRenderScene(threeLightScene(LightSelection::Power));
  ASSERT_EQ(render.shading.lights.size(), 3u);
  // The floor quad scaled by 100: a bounding sphere of radius 100 sqrt(2).
  const double crossSection = M_PI * 2 * 100 * 100;
  const double power[3] = {2 * crossSection, 4 * M_PI * 0.25 * crossSection, 4 * M_PI * M_PI * 0.25 * 3};
  const double total = power[0] + power[1] + power[2];
  double below = 0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(render.shading.lights[i].selectionProbability, power[i] / total, 1e-6 * power[i] / total + 1e-12) << i;
    EXPECT_NEAR(render.shading.lights[i].selectionCdf, below, 1e-6) << i;
    below += power[i] / total;
  }
  const RenderSceneView view = render.view();
  EXPECT_EQ(f64::selectLight(view, 0.0), 0u);
  EXPECT_EQ(f64::selectLight(view, std::nextafter(render.shading.lights[1].selectionCdf, 0.0)), 0u);
  EXPECT_EQ(f64::selectLight(view, render.shading.lights[1].selectionCdf), 1u);
  EXPECT_EQ(f64::selectLight(view, 1 - 1e-12), 2u);
}

// In either mode a light without power is never chosen; all without power
// share evenly.
class DarkLights : public ::testing::TestWithParam<LightSelection> {};

TEST_P(DarkLights, AreNeverChosen) {
  Scene scene = threeLightScene(GetParam());
  scene.lights[1].radiance = glm::dvec3(0);
  const RenderScene render = buildRenderScene(scene);
  EXPECT_GT(render.shading.lights[0].selectionProbability, 0.0f);
  EXPECT_EQ(render.shading.lights[1].selectionProbability, 0.0f);
  EXPECT_GT(render.shading.lights[2].selectionProbability, 0.0f);
  EXPECT_NEAR(render.shading.lights[0].selectionProbability + render.shading.lights[2].selectionProbability, 1.0, 1e-6);
  if (GetParam() == LightSelection::Uniform) {
    EXPECT_EQ(render.shading.lights[0].selectionProbability, 0.5f);
  }
  EXPECT_NE(f64::selectLight(render.view(), render.shading.lights[1].selectionCdf), 1u);
  scene.lights[2].radiance = glm::dvec3(0);
  const RenderScene sunOnly = buildRenderScene(scene);
  EXPECT_EQ(sunOnly.shading.lights[0].selectionProbability, 1.0f);
  EXPECT_EQ(f64::selectLight(sunOnly.view(), 1 - 1e-12), 0u);
  scene.lights[0].irradiance = glm::dvec3(0);
  const RenderScene dark = buildRenderScene(scene);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(dark.shading.lights[i].selectionProbability, 1.0f / 3) << i;
}

INSTANTIATE_TEST_SUITE_P(Selections, DarkLights, ::testing::Values(LightSelection::Uniform, LightSelection::Power),
                         [](const auto& info) { return std::string(lightSelectionName(info.param)); });

}  // namespace
}  // namespace hairvk
