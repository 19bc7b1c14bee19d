#include "render/cpu_renderer.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "math/render_math.h"

namespace hairvk {

namespace f32 {
#include "render/path_loop.inl"
}  // namespace f32
namespace f64 {
#include "render/path_loop.inl"
}  // namespace f64

namespace {

constexpr uint32_t kTileSize = 8;

struct PassCounters {
  uint64_t rays = 0;
  uint64_t shadowRays = 0;
};

// One sample for every pixel of the tiles this worker takes. Camera and
// Settings are f32:: or f64:: types; the calls find their precision's
// functions through them.
template <class Camera, class Settings>
PassCounters renderPassTiles(const RenderSceneView& view, const Camera& camera, const Settings& settings, Film& film,
                             uint32_t sampleIndex, std::atomic<uint32_t>& nextTile) {
  PassCounters counters;
  const uint32_t tilesX = (film.width + kTileSize - 1) / kTileSize;
  const uint32_t tilesY = (film.height + kTileSize - 1) / kTileSize;
  const glm::uvec2 resolution(film.width, film.height);
  for (uint32_t tile = nextTile++; tile < tilesX * tilesY; tile = nextTile++) {
    const uint32_t x0 = (tile % tilesX) * kTileSize, y0 = (tile / tilesX) * kTileSize;
    for (uint32_t y = y0; y < std::min(y0 + kTileSize, film.height); ++y) {
      for (uint32_t x = x0; x < std::min(x0 + kTileSize, film.width); ++x) {
        auto sample = tracePathSample(view, camera, settings, glm::uvec2(x, y), resolution, sampleIndex);
        const auto& primary = sample.primary;
        film.addSample(size_t(y) * film.width + x, glm::dvec3(sample.radiance), double(primary.coverage),
                       double(primary.depth), glm::dvec3(primary.normal), glm::dvec3(primary.tangent));
        counters.rays += sample.rays;
        counters.shadowRays += sample.shadowRays;
      }
    }
  }
  return counters;
}

}  // namespace

CpuRender renderCpu(const RenderScene& scene, const CameraDesc& camera, const IntegratorDesc& integrator,
                    const CpuRenderOptions& options) {
  CpuRender render;
  Film& film = render.film;
  film = Film::empty(camera.width, camera.height, options.aovs);
  const RenderSceneView view = scene.view();
  const f32::PinholeCamera camera32 = f32::cameraFor(camera);
  const f64::PinholeCamera camera64 = f64::cameraFor(camera);
  const f32::RenderSettings settings32 =
      f32::withPixelSampling(f32::settingsFor(integrator, options.seed), camera.sampling);
  const f64::RenderSettings settings64 =
      f64::withPixelSampling(f64::settingsFor(integrator, options.seed), camera.sampling);
  const unsigned threads = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  // The workers read the shared math's fault switch; 0 again when the
  // render ends, however it ends.
  glsl::RENDER_FAULT = options.fault;
  struct FaultReset {
    ~FaultReset() { glsl::RENDER_FAULT = 0u; }
  } faultReset;
  const auto start = std::chrono::steady_clock::now();

  for (uint32_t pass = 0; pass < options.spp; ++pass) {
    if (options.stop && options.stop->load()) break;
    std::atomic<uint32_t> nextTile{0};
    std::vector<PassCounters> counters(threads);
    std::vector<std::thread> workers;
    for (unsigned t = 0; t < threads; ++t) {
      workers.emplace_back([&, t] {
        counters[t] = options.precision == Precision::Float
                          ? renderPassTiles(view, camera32, settings32, film, options.firstSample + pass, nextTile)
                          : renderPassTiles(view, camera64, settings64, film, options.firstSample + pass, nextTile);
      });
    }
    for (std::thread& w : workers) w.join();
    for (const PassCounters& c : counters) {
      render.stats.rays += c.rays;
      render.stats.shadowRays += c.shadowRays;
    }
    ++film.samplesPerPixel;
    render.stats.paths += uint64_t(film.width) * film.height;
    render.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.onPass && !options.onPass(film, render.stats)) break;
  }
  return render;
}

std::vector<bool> pixelsSeeingHairFirst(const RenderScene& scene, const CameraDesc& camera) {
  const RenderSceneView view = scene.view();
  const f32::PinholeCamera pinhole = f32::cameraFor(camera);
  std::vector<bool> hair(size_t(camera.width) * camera.height);
  for (uint32_t y = 0; y < camera.height; ++y)
    for (uint32_t x = 0; x < camera.width; ++x) {
      const glm::vec2 film((float(x) + 0.5f) / float(camera.width), (float(y) + 0.5f) / float(camera.height));
      const f32::SurfaceHit hit = f32::sceneClosestHit(view, pinhole.eye, f32::pinholeCameraRay(pinhole, film),
                                                       f32::REAL_MAX, f32::PRIMITIVE_NONE);
      hair[size_t(y) * camera.width + x] = hit.kind == f32::SURFACE_HAIR;
    }
  return hair;
}

}  // namespace hairvk
