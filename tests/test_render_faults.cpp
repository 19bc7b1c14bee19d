// The statistical tests of the renderer are strong enough to catch real
// bugs: each RENDER_FAULT of shaders/shared_math.glsl, injected into one
// renderer, makes test::compareImages (the GPU-vs-CPU test of
// test_render_gpu.cpp) fail, while the healthy pair passes. And the error
// of an image falls like 1/sqrt(spp), on the CPU and on the GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "math/render_math.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "render_test_support.h"
#include "vk_test_fixture.h"

namespace hairvk {
namespace {

// A scene of scenes/ at a resolution small enough for lavapipe.
struct SmallScene {
  Scene scene;
  RenderScene render;
};

SmallScene smallScene(const char* name, uint32_t resolution) {
  SmallScene f{loadScene(std::string(HAIRVK_SCENES_DIR "/") + name + ".json"), {}};
  f.scene.camera.width = f.scene.camera.height = resolution;
  f.render = buildRenderScene(f.scene);
  return f;
}

// The fur ball: hair (R, TT and TRT all visible) lit by a sphere light and
// an environment, so every fault changes the image.
SmallScene furball() { return smallScene("furball", 16); }

// As GpuMatchesCpu. At 64 spp the weakest fault, NoFresnel (R and TRT
// lost, TT brighter: nearly cancelling in the sum), gave a summed z of only
// -3.3 against the limit of 3.9; 256 spp, 4x the samples, doubles every z.
// With the seeds below (GPU 7, CPU 8), at 256 spp:
//   healthy:               largest |z| 2.47, summed z   1.07 (pass)
//   GPU DropTrt:           largest |z| 4.56, summed z -11.16
//   GPU SpherePdfDoubled:  largest |z| 5.87, summed z -23.97
//   GPU NoFresnel:         largest |z| 4.72, summed z  -8.91
//   CPU SpherePdfDoubled:  largest |z| 5.03, summed z  25.70
// (per-pixel limit 5.28, summed limit 3.89): each fault is a bias spread
// over the image, which the summed test sees long before any one pixel.
constexpr uint32_t kFaultSpp = 256;

Film renderCpuFilm(const SmallScene& f, uint32_t spp, uint32_t seed, uint32_t fault) {
  CpuRenderOptions options;
  options.spp = spp;
  options.seed = seed;
  options.fault = fault;
  return renderCpu(f.render, f.scene.camera, f.scene.integrator, options).film;
}

Film renderGpuFilm(vk::Context& ctx, const SmallScene& f, uint32_t spp, uint32_t seed, uint32_t fault) {
  GpuRenderOptions options;
  options.spp = spp;
  options.settings.seed = seed;
  options.settings.fault = fault;
  return renderGpu(ctx, f.render, f.scene.camera, f.scene.integrator, options).film;
}

std::string faultName(uint32_t fault) {
  switch (fault) {
    case f32::RENDER_FAULT_DROP_TRT: return "DropTrt";
    case f32::RENDER_FAULT_SPHERE_PDF_DOUBLED: return "SpherePdfDoubled";
    case f32::RENDER_FAULT_NO_FRESNEL: return "NoFresnel";
  }
  return "None";
}

class RenderFaults : public test::VulkanTest, public ::testing::WithParamInterface<uint32_t> {};

TEST_F(RenderFaults, HealthyRenderersAgree) {
  const SmallScene f = furball();
  const test::ImageComparison c = test::compareImages(renderGpuFilm(ctx(), f, kFaultSpp, 7, f32::RENDER_FAULT_NONE),
                                                      renderCpuFilm(f, kFaultSpp, 8, f32::RENDER_FAULT_NONE));
  EXPECT_TRUE(c.agrees()) << c;
  std::cout << "healthy gpu vs cpu: " << c << "\n";
}

// The GPU with the fault against the healthy CPU reference.
TEST_P(RenderFaults, FaultyGpuDisagreesWithTheCpu) {
  const SmallScene f = furball();
  const test::ImageComparison c = test::compareImages(renderGpuFilm(ctx(), f, kFaultSpp, 7, GetParam()),
                                                      renderCpuFilm(f, kFaultSpp, 8, f32::RENDER_FAULT_NONE));
  EXPECT_FALSE(c.agrees()) << c;
  std::cout << "gpu with fault " << faultName(GetParam()) << " vs cpu: " << c << "\n";
}

INSTANTIATE_TEST_SUITE_P(Faults, RenderFaults,
                         ::testing::Values(f32::RENDER_FAULT_DROP_TRT, f32::RENDER_FAULT_SPHERE_PDF_DOUBLED,
                                           f32::RENDER_FAULT_NO_FRESNEL),
                         [](const auto& info) { return faultName(info.param); });

// The other direction: the CPU reference with a fault against the healthy GPU.
TEST_F(RenderFaults, FaultyCpuDisagreesWithTheGpu) {
  const SmallScene f = furball();
  const test::ImageComparison c =
      test::compareImages(renderGpuFilm(ctx(), f, kFaultSpp, 7, f32::RENDER_FAULT_NONE),
                          renderCpuFilm(f, kFaultSpp, 8, f32::RENDER_FAULT_SPHERE_PDF_DOUBLED));
  EXPECT_FALSE(c.agrees()) << c;
  EXPECT_EQ(f32::RENDER_FAULT, f32::RENDER_FAULT_NONE) << "renderCpu puts the switch back";
  std::cout << "gpu vs cpu with fault SpherePdfDoubled: " << c << "\n";
}

// Convergence: images of N, 2N and 4N spp against a 16N-spp reference
// (independent seeds). E[(mean_n - ref)^2] per pixel channel is
// s^2 / n + s^2 / 16N: the reference's own variance, estimated from its
// samples, is subtracted before the square root, leaving the error of the
// n-spp image alone, which falls like 1 / sqrt(n).
//
// The RMSE of one image is itself noisy, and heavy-tailed path radiance
// makes it noisier than a Gaussian count of pixels suggests: on the CPU
// with 12 other seed sets, curly_dark at 32x32 and N = 16 gave N/4N ratios
// of 2.02 +- 0.11 (1.85 to 2.21) and N/2N 1.42 +- 0.09 (1.18 to 1.53); at
// 16x16 or N = 4 the spread was 2-3x wider. The bounds, N/4N in [1.5, 2.7]
// and N/2N in [1.1, 1.8], sit ~4 of those deviations from the law's 2 and
// 1.41, and exclude 1/n^(1/4) (1.41, 1.19) and 1/n (4, 2).
struct ConvergenceErrors {
  double error[3];  // N, 2N, 4N spp
};

constexpr uint32_t kConvergenceN = 16;

template <class RenderFilm>
ConvergenceErrors convergenceErrors(RenderFilm renderFilm) {
  const Film reference = renderFilm(16 * kConvergenceN, 100);
  double referenceVariance = 0;
  const size_t channels = 3 * reference.sum.size();
  for (size_t i = 0; i < reference.sum.size(); ++i)
    for (int c = 0; c < 3; ++c) referenceVariance += test::pixelEstimate(reference, i, c).variance;
  referenceVariance /= double(reference.samplesPerPixel) * double(channels);
  ConvergenceErrors errors;
  for (int k = 0; k < 3; ++k) {
    const Film image = renderFilm(kConvergenceN << k, 1 + k);
    double squaredError = 0;
    for (size_t i = 0; i < image.sum.size(); ++i)
      for (int c = 0; c < 3; ++c)
        squaredError += std::pow(test::pixelEstimate(image, i, c).mean - test::pixelEstimate(reference, i, c).mean, 2);
    errors.error[k] = std::sqrt(std::max(squaredError / double(channels) - referenceVariance, 0.0));
  }
  return errors;
}

// Measured with these seeds (reference 100, images 1, 2, 3), CPU and GPU
// alike (they draw the same numbers): RMSE 0.00746, 0.00531, 0.00375;
// ratios 1.41 and 1.99.
void expectInverseSquareRootConvergence(const ConvergenceErrors& e, const char* renderer) {
  const double halving = e.error[0] / e.error[1], quartering = e.error[0] / e.error[2];
  std::printf("%s: rmse %.5f %.5f %.5f at %u, %u, %u spp; ratios N/2N %.3f (law 1.414), N/4N %.3f (law 2)\n",
              renderer, e.error[0], e.error[1], e.error[2], kConvergenceN, 2 * kConvergenceN, 4 * kConvergenceN,
              halving, quartering);
  EXPECT_GT(halving, 1.1);
  EXPECT_LT(halving, 1.8);
  EXPECT_GT(quartering, 1.5);
  EXPECT_LT(quartering, 2.7);
}

TEST(RenderConvergence, CpuErrorFallsLikeInverseSquareRootOfSpp) {
  const SmallScene f = smallScene("curly_dark", 32);
  expectInverseSquareRootConvergence(
      convergenceErrors([&](uint32_t spp, uint32_t seed) { return renderCpuFilm(f, spp, seed, 0); }), "cpu");
}

TEST_F(RenderFaults, GpuErrorFallsLikeInverseSquareRootOfSpp) {
  const SmallScene f = smallScene("curly_dark", 32);
  expectInverseSquareRootConvergence(
      convergenceErrors([&](uint32_t spp, uint32_t seed) { return renderGpuFilm(ctx(), f, spp, seed, 0); }), "gpu");
}

}  // namespace
}  // namespace hairvk
