// Measuring renders against a reference, for the commands that weigh speed
// against error (hairvk tradeoff, hairvk bench render --time-to-error): one
// render on a chosen engine with its sampling time apart from its setup,
// and the error measures.
#pragma once

#include <cstdint>
#include <vector>

#include "render/cpu_renderer.h"
#include "io/scene.h"
#include "vk/context.h"

namespace hairvk {

enum class Engine { Gpu, CpuFloat, CpuDouble };

// "gpu", "cpu-float", "cpu-double".
const char* engineName(Engine engine);

// seconds: sampling alone (timeSampling on the GPU); setupSeconds: the
// scene's records and BVH, and on the GPU its upload, BVH build and
// pipelines. Compiling takes seconds per set of specialization constants on
// lavapipe and would hide what a setting costs per sample at small sizes.
struct Measured {
  Film film;
  double seconds;
  double setupSeconds;
};

// `context` is used (and needed) only for Engine::Gpu.
Measured measureRender(const Scene& scene, Engine engine, uint32_t spp, uint32_t seed, vk::Context* context);

// Relative MSE (x - r)^2 / (r^2 + kRelMseEpsilon) over pixel channels: the
// epsilon keeps dark pixels from dominating (as in the denoising
// literature's relMSE).
inline constexpr double kRelMseEpsilon = 1e-2;
double relativeMse(const Film& image, const Film& reference);

// The reference's own expected relative MSE: its per-pixel variance of the
// mean in the same measure, the floor under every error measured with it.
double referenceNoise(const Film& reference);

// Root mean squared error over the RGB channels of the pixels that `mask`
// selects (row-major, as the images), of the mean images.
double rmseOver(const RgbImage& image, const RgbImage& reference, const std::vector<bool>& mask);

// The noise of one render, from renders of one scene that differ only in
// their seeds: the root of the per-pixel unbiased variance across them
// (n - 1 in the denominator), averaged over the RGB channels of the pixels
// `mask` selects. No reference is needed, so a renderer whose mean differs
// (another renderer's physics) is measured the same way; bias is left out.
// Throws std::invalid_argument for fewer than 2 renders or unequal sizes.
double seedNoiseRmse(const std::vector<RgbImage>& renders, const std::vector<bool>& mask);

}  // namespace hairvk
