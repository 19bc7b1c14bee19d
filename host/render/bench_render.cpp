// hairvk bench render: each scene rendered on a Vulkan device by the GPU
// wavefront renderer and on the CPU reference, as one table of paths and
// rays per second and the device's time per kernel.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.h"
#include "commands.h"
#include "errors.h"
#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "render/render_scene.h"
#include "render/scene.h"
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
std::vector<fs::path> benchScenes(const Options& options) {
  if (options.has("--scene")) return {options.get("--scene", "")};
  const fs::path dir = options.get("--scenes", "scenes");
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

}  // namespace

int runBenchRenderCommand(const Args& args) {
  const Options options("bench render", args, {"--res", "--spp", "--device", "--scene", "--scenes"});
  const Resolution resolution = options.resolution("--res", {128, 128});
  const uint32_t spp = uint32_t(options.unsignedValue("--spp", 8, 1, 1u << 24));
  const std::vector<fs::path> scenePaths = benchScenes(options);

  vk::ContextOptions contextOptions;
  contextOptions.deviceSelector = options.get("--device", "");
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
