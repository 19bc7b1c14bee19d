// hairvk bench render: each scene rendered on a Vulkan device by the GPU
// wavefront renderer and on the CPU reference, as one table of paths and
// rays per second and the device's time per kernel; with --time-to-error,
// instead, each renderer's error over the hair pixels against a high-spp
// reference times the square root of its sampling time, beside Cycles'
// figures (docs/performance.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cmd/commands.h"
#include "errors.h"
#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "io/image_io.h"
#include "render/render_measure.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "vk/context.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;

// The wavefront renderer's kernels, in the order a chunk runs them.
const char* const kKernels[] = {"generate", "extend", "shade", "connect", "accumulate"};

struct BenchRow {
  std::string scene;
  std::string renderer;
  RenderStats stats;
  vk::StageTimings kernelMilliseconds;  // empty on the CPU and without timestamps
  uint64_t memoryBytes;
};

// The scene files a run benchmarks: --scene alone, else every .json in
// --scenes (default ./scenes, so the binary needs no path to its sources).
std::vector<fs::path> benchScenes(const BenchRenderArgs& args) {
  if (args.scene) return {*args.scene};
  const fs::path dir = args.scenes;
  if (!fs::is_directory(dir))
    throw InputError("bench render: scenes directory '" + dir.string() +
                     "' does not exist; run from the repository root or pass --scenes DIR or --scene PATH");
  std::vector<fs::path> scenes;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().extension() == ".json") scenes.push_back(entry.path());
  if (scenes.empty()) throw InputError("bench render: no .json scene in '" + dir.string() + "'");
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

std::string perSecond(uint64_t count, double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f M/s", double(count) / seconds * 1e-6);
  return text;
}

// A kernel's device time summed over the render, or n/a when it was not timed.
std::string kernelTime(const vk::StageTimings& timings, const std::string& kernel) {
  double ms = 0;
  bool timed = false;
  for (const auto& [name, stageMs] : timings)
    if (name == kernel) {
      ms += stageMs;
      timed = true;
    }
  if (!timed) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f ms", ms);
  return text;
}

void printTable(const std::vector<BenchRow>& rows, Resolution resolution, uint32_t spp) {
  std::printf("render throughput, %ux%u, %u spp\n\n", resolution.width, resolution.height, spp);
  int sceneWidth = 5;
  int rendererWidth = 13;  // "CPU reference"
  for (const BenchRow& r : rows) {
    sceneWidth = std::max(sceneWidth, int(r.scene.size()));
    rendererWidth = std::max(rendererWidth, int(r.renderer.size()));
  }
  std::printf("| %-*s | %-*s | %12s | %12s | %12s | %12s |", sceneWidth, "scene", rendererWidth, "renderer", "paths",
              "camera rays", "extension", "shadow rays");
  for (const char* kernel : kKernels) std::printf(" %10s |", kernel);
  std::printf(" %11s |\n|%s|%s|", "peak memory", std::string(sceneWidth + 2, '-').c_str(),
              std::string(rendererWidth + 2, '-').c_str());
  for (int column = 0; column < 4; ++column) std::printf("--------------|");
  for (size_t column = 0; column < std::size(kKernels); ++column) std::printf("------------|");
  std::printf("-------------|\n");
  for (const BenchRow& r : rows) {
    const RenderStats& s = r.stats;
    // Every path starts with one camera ray; the closest-hit rays after it extend the path.
    std::printf("| %-*s | %-*s | %12s | %12s | %12s | %12s |", sceneWidth, r.scene.c_str(), rendererWidth,
                r.renderer.c_str(), perSecond(s.paths, s.seconds).c_str(), perSecond(s.paths, s.seconds).c_str(),
                perSecond(s.rays - s.paths, s.seconds).c_str(), perSecond(s.shadowRays, s.seconds).c_str());
    for (const char* kernel : kKernels) std::printf(" %10s |", kernelTime(r.kernelMilliseconds, kernel).c_str());
    std::printf(" %11s |\n", vk::formatBytes(r.memoryBytes).c_str());
  }
  std::printf("\nper second: over each renderer's own render time, wall clock; the device's includes its BVH "
              "build, uploads and pipelines, the CPU's (float, all threads) starts with its BVH built.\ncamera rays: one per path; extension: the closest-hit rays after "
              "it; kernels: device time summed over the render (timestamps).\npeak memory: the device's most buffer "
              "memory held at once (BVH build, scene, path pool, staging); the CPU's, the scene records it reads.\n");
}

// The GPU's sampling time per scene (timeSampling) with kernels specialised
// to it and with the general kernels; the specialised run goes first, so
// any warming of caches favours the general one.
struct SpecializationRow {
  std::string scene;
  double generalSeconds;
  double specializedSeconds;
};

void printSpecializationTable(const std::vector<SpecializationRow>& rows) {
  std::printf("\nspecialisation (GPU): sampling seconds (after a warm-up sample, without the BVH build and "
              "pipelines) with the general kernels and with kernels specialised to the scene\n\n| %-16s | %9s | %11s | %8s |\n|------------------|-----------|-------------|----------|\n",
              "scene", "general", "specialised", "speed-up");
  for (const SpecializationRow& r : rows)
    std::printf("| %-16s | %9.3f | %11.3f | %7.3fx |\n", r.scene.c_str(), r.generalSeconds, r.specializedSeconds,
                r.generalSeconds / r.specializedSeconds);
}

// Blender 3.4 Cycles on the CPU (Principled Hair, Chiang; 32 bounces,
// 256x256) on the scenes of scenes/bench, as the performance issue reports
// them for this machine kind: camera samples per second, and RMSE over the
// hair pixels x sqrt(render seconds) against its own 1024-spp image.
struct PeerFigures {
  double samplesPerSecond;
  double timeToError;
};
const std::map<std::string, PeerFigures> kCyclesFigures{
    {"furball_peer", {0.22e6, 0.22}},
    {"straight_peer", {0.24e6, 0.24}},
};

struct TimeToErrorRow {
  std::string scene;
  Engine engine;
  uint32_t spp;
  Measured measured;
  double rmse;
  size_t hairPixels;
};

// The CPU double reference at `referenceSpp` (seed 0x5EF0, as tradeoff's),
// read from `cacheDir` when an earlier run left it there (the file name
// holds the scene, resolution and spp; its pixelFilter attribute must be
// the scene's filter), else rendered and, with a `cacheDir`, written there
// (its path added to `written`).
RgbImage timeToErrorReference(const Scene& scene, const std::string& name, uint32_t referenceSpp,
                              const std::string& cacheDir, std::vector<std::string>& written) {
  const std::string cached = cacheDir.empty() ? "" : cacheDir + "/" + name + "_" + std::to_string(scene.camera.width) +
                                                        "x" + std::to_string(scene.camera.height) + "_" +
                                                        std::to_string(referenceSpp) + "spp.exr";
  if (!cached.empty() && fs::exists(cached)) {
    ExrFile file = readExr(cached);
    const std::string filter = pixelFilterDescription(scene.camera.sampling);
    if (file.metadata.pixelFilter != filter)
      throw InputError("bench render: cached reference " + cached + " was rendered with pixel filter '" +
                       file.metadata.pixelFilter + "', not the scene's '" + filter + "'; delete it to render it again");
    if (file.image.width != scene.camera.width || file.image.height != scene.camera.height ||
        file.metadata.spp != referenceSpp)
      throw InputError("bench render: cached reference " + cached + " is not " + std::to_string(scene.camera.width) +
                       "x" + std::to_string(scene.camera.height) + " at " + std::to_string(referenceSpp) +
                       " spp; delete it to render it again");
    std::fprintf(stderr, "bench render: %s: reference from %s\n", name.c_str(), cached.c_str());
    return file.image;
  }
  std::fprintf(stderr, "bench render: %s: reference, CPU double, %u spp\n", name.c_str(), referenceSpp);
  const Measured reference = measureRender(scene, Engine::CpuDouble, referenceSpp, 0x5EF0u, nullptr);
  RgbImage image = reference.film.mean();
  if (!cached.empty()) {
    ImageMetadata metadata;
    metadata.spp = referenceSpp;
    metadata.seed = 0x5EF0u;
    metadata.renderSeconds = reference.seconds;
    metadata.scene = scene.path;
    metadata.sampler = samplerName(scene.camera.sampling.sampler);
    metadata.pixelFilter = pixelFilterDescription(scene.camera.sampling);
    writeImage(cached, image, metadata);
    written.push_back(cached);
  }
  return image;
}

void printTimeToErrorTable(const std::vector<TimeToErrorRow>& rows, Resolution resolution, uint32_t referenceSpp) {
  std::printf("time to error, %ux%u, reference CPU double at %u spp\n\n", resolution.width, resolution.height,
              referenceSpp);
  std::printf("| %-14s | %-9s | %5s | %10s | %7s | %16s | %9s | %11s | %11s | %10s | %14s | %9s | %11s |\n", "scene",
              "renderer", "spp", "sampling s", "setup s", "camera samples/s", "Cycles", "ours/Cycles", "hair pixels",
              "RMSE hair", "RMSE x sqrt(s)", "Cycles", "ours/Cycles");
  std::printf("|----------------|-----------|-------|------------|---------|------------------|-----------|"
              "-------------|-------------|------------|----------------|-----------|-------------|\n");
  for (const TimeToErrorRow& r : rows) {
    const double pixels = double(r.measured.film.width) * r.measured.film.height;
    const double samplesPerSecond = pixels * r.spp / r.measured.seconds;
    const double timeToError = r.rmse * std::sqrt(r.measured.seconds);
    const auto peer = kCyclesFigures.find(r.scene);
    char cycles[4][32] = {"-", "-", "-", "-"};
    if (peer != kCyclesFigures.end()) {
      std::snprintf(cycles[0], 32, "%.3f M", peer->second.samplesPerSecond * 1e-6);
      std::snprintf(cycles[1], 32, "%.3fx", samplesPerSecond / peer->second.samplesPerSecond);
      std::snprintf(cycles[2], 32, "%.3f", peer->second.timeToError);
      std::snprintf(cycles[3], 32, "%.3fx", timeToError / peer->second.timeToError);
    }
    std::printf("| %-14s | %-9s | %5u | %10.3f | %7.2f | %14.3f M | %9s | %11s | %11zu | %10.4f | %14.4f | %9s | %11s |\n",
                r.scene.c_str(), engineName(r.engine), r.spp, r.measured.seconds, r.measured.setupSeconds,
                samplesPerSecond * 1e-6, cycles[0], cycles[1], r.hairPixels, r.rmse, timeToError, cycles[2], cycles[3]);
  }
  std::printf("\nsampling s: sampling alone, wall clock (GPU: timeSampling, after a warm-up sample); setup s: records, "
              "BVH and on the GPU its upload and pipelines, not counted.\ncamera samples/s: width x height x spp over "
              "sampling s (ours/Cycles >= 1 is faster).\nhair pixels: those whose camera ray through the pixel centre "
              "meets hair first. RMSE hair: over their RGB channels, against the reference.\nRMSE x sqrt(s): "
              "time to error, the same at any spp for an unbiased renderer (ours/Cycles <= 1 meets the target); "
              "one seed, so a few percent of noise.\nCycles: Blender 3.4 on this machine kind (the performance "
              "issue), for the scenes of scenes/bench.\n");
}

int runTimeToError(const BenchRenderArgs& args, const std::vector<fs::path>& scenePaths) {
  const Resolution resolution = args.resolution.value_or(Resolution{256, 256});
  const uint32_t spp = args.spp.value_or(16);
  const uint32_t referenceSpp = args.referenceSpp;
  const std::string& cacheDir = args.referenceDir;
  if (!cacheDir.empty()) {
    std::error_code error;
    fs::create_directories(cacheDir, error);
    if (!fs::is_directory(cacheDir))
      throw InputError("bench render: --reference-dir: " + cacheDir + " is not a directory that can be made" +
                       (error ? " (" + error.message() + ")" : ""));
  }
  vk::ContextOptions contextOptions;
  contextOptions.deviceSelector = args.device.vulkanSelector;
  vk::Context context(contextOptions);
  std::vector<TimeToErrorRow> rows;
  std::vector<std::string> written;
  for (const fs::path& path : scenePaths) {
    Scene scene = loadScene(path.string());
    scene.camera.width = resolution.width;
    scene.camera.height = resolution.height;
    const std::string name = path.stem().string();
    const RgbImage reference = timeToErrorReference(scene, name, referenceSpp, cacheDir, written);
    const std::vector<bool> hair = pixelsSeeingHairFirst(buildRenderScene(scene), scene.camera);
    const size_t hairPixels = size_t(std::count(hair.begin(), hair.end(), true));
    for (Engine engine : {Engine::Gpu, Engine::CpuFloat}) {
      std::fprintf(stderr, "bench render: %s: %s, %u spp\n", name.c_str(), engineName(engine), spp);
      Measured measured = measureRender(scene, engine, spp, scene.film.seed, &context);
      const double rmse = rmseOver(measured.film.mean(), reference, hair);
      rows.push_back({name, engine, spp, std::move(measured), rmse, hairPixels});
    }
  }
  printTimeToErrorTable(rows, resolution, referenceSpp);
  if (!written.empty())
    std::fprintf(stderr, "bench render: wrote %zu reference(s) to %s\n", written.size(), cacheDir.c_str());
  return exitStatusAfterValidation(context, 0);
}

}  // namespace

int runCommand(const BenchRenderArgs& args) {
  const std::vector<fs::path> scenePaths = benchScenes(args);
  if (args.timeToError) return runTimeToError(args, scenePaths);
  const Resolution resolution = args.resolution.value_or(Resolution{128, 128});
  const uint32_t spp = args.spp.value_or(8);

  vk::ContextOptions contextOptions;
  contextOptions.deviceSelector = args.device.vulkanSelector;
  vk::Context context(contextOptions);
  std::vector<BenchRow> rows;
  std::vector<SpecializationRow> specializationRows;
  for (const fs::path& path : scenePaths) {
    Scene scene = loadScene(path.string());
    scene.camera.width = resolution.width;
    scene.camera.height = resolution.height;
    const RenderScene renderScene = buildRenderScene(scene);
    const std::string name = path.stem().string();

    GpuRenderOptions gpuOptions;
    gpuOptions.spp = spp;
    gpuOptions.settings.seed = scene.film.seed;
    GpuRender gpu = renderGpu(context, renderScene, scene.camera, scene.integrator, gpuOptions);
    rows.push_back({name, context.deviceInfo().name, gpu.stats, std::move(gpu.kernelMilliseconds), gpu.peakDeviceBytes});
    auto samplingSeconds = [&](bool specialize) {
      GpuRendererSettings settings = gpuOptions.settings;
      settings.specialize = specialize;
      GpuRenderer renderer(context, renderScene, scene.camera, scene.integrator, settings);
      return timeSampling(renderer, spp);
    };
    const double specialized = samplingSeconds(true);
    specializationRows.push_back({name, samplingSeconds(false), specialized});

    CpuRenderOptions cpuOptions;
    cpuOptions.spp = spp;
    cpuOptions.seed = scene.film.seed;
    const CpuRender cpu = renderCpu(renderScene, scene.camera, scene.integrator, cpuOptions);
    rows.push_back({name, "CPU reference", cpu.stats, {}, renderScene.recordBytes()});
  }
  printTable(rows, resolution, spp);
  printSpecializationTable(specializationRows);
  return exitStatusAfterValidation(context, 0);
}

}  // namespace hairvk
