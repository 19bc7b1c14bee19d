#include "render/render_measure.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "render/gpu_renderer.h"
#include "render/render_scene.h"

namespace hairvk {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

const char* engineName(Engine engine) {
  switch (engine) {
    case Engine::Gpu: return "gpu";
    case Engine::CpuFloat: return "cpu-float";
    case Engine::CpuDouble: return "cpu-double";
  }
  return "";
}

Measured measureRender(const Scene& scene, Engine engine, uint32_t spp, uint32_t seed, vk::Context* context) {
  const auto start = std::chrono::steady_clock::now();
  GpuRendererSettings settings;
  settings.seed = seed;
  // The host memory plan counts the GPU renderer's downloads.
  Scene planned = scene;
  if (engine == Engine::Gpu) planned.gpuPathPool = settings.poolSize;
  const RenderScene renderScene = buildRenderScene(planned);
  if (engine == Engine::Gpu) {
    GpuRenderer renderer(*context, renderScene, scene.camera, scene.integrator, settings);
    const double setup = secondsSince(start);
    const double sampling = timeSampling(renderer, spp);
    return {renderer.film(), sampling, setup};
  }
  const double setup = secondsSince(start);
  CpuRenderOptions options;
  options.spp = spp;
  options.seed = seed;
  options.precision = engine == Engine::CpuDouble ? Precision::Double : Precision::Float;
  CpuRender cpu = renderCpu(renderScene, scene.camera, scene.integrator, options);
  return {std::move(cpu.film), cpu.stats.seconds, setup};
}

double relativeMse(const Film& image, const Film& reference) {
  double sum = 0;
  for (size_t i = 0; i < reference.sum.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double r = reference.sum[i][c] / reference.samplesPerPixel;
      const double x = image.sum[i][c] / image.samplesPerPixel;
      sum += (x - r) * (x - r) / (r * r + kRelMseEpsilon);
    }
  return sum / double(3 * reference.sum.size());
}

double referenceNoise(const Film& reference) {
  const double n = reference.samplesPerPixel;
  double sum = 0;
  for (size_t i = 0; i < reference.sum.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double mean = reference.sum[i][c] / n;
      const double variance = std::max(0.0, reference.sumSquares[i][c] / n - mean * mean) * n / (n - 1);
      sum += variance / n / (mean * mean + kRelMseEpsilon);
    }
  return sum / double(3 * reference.sum.size());
}

double rmseOver(const RgbImage& image, const RgbImage& reference, const std::vector<bool>& mask) {
  double sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < reference.pixels.size(); ++i) {
    if (!mask[i]) continue;
    const glm::dvec3 d = glm::dvec3(image.pixels[i]) - glm::dvec3(reference.pixels[i]);
    sum += glm::dot(d, d);
    count += 3;
  }
  return count > 0 ? std::sqrt(sum / double(count)) : 0.0;
}

double seedNoiseRmse(const std::vector<RgbImage>& renders, const std::vector<bool>& mask) {
  if (renders.size() < 2) throw std::invalid_argument("seedNoiseRmse: needs at least 2 renders");
  for (const RgbImage& r : renders)
    if (r.pixels.size() != mask.size())
      throw std::invalid_argument("seedNoiseRmse: a render of " + std::to_string(r.pixels.size()) + " pixels for a mask of " +
                                  std::to_string(mask.size()));
  const double n = double(renders.size());
  double sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    glm::dvec3 mean(0);
    for (const RgbImage& r : renders) mean += glm::dvec3(r.pixels[i]) / n;
    glm::dvec3 squares(0);
    for (const RgbImage& r : renders) squares += (glm::dvec3(r.pixels[i]) - mean) * (glm::dvec3(r.pixels[i]) - mean);
    sum += (squares.x + squares.y + squares.z) / (n - 1);
    count += 3;
  }
  return count > 0 ? std::sqrt(sum / double(count)) : 0.0;
}

}  // namespace hairvk
