// hairvk bench render: each scene rendered on a Vulkan device by the GPU
// wavefront renderer and on the CPU reference, as one table of paths and
// rays per second and the device's time per kernel; with --time-to-error,
// instead, each renderer's noise over the hair pixels (from renders with
// several seeds) times the square root of its sampling time, beside
// Blender Cycles rendering the same scene in the same run when it is
// installed (docs/performance.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cmd/commands.h"
#include "errors.h"
#include "io/input_file.h"
#include "render/cpu_renderer.h"
#include "render/cycles_peer.h"
#include "render/gpu_renderer.h"
#include "io/image_io.h"
#include "render/render_measure.h"
#include "render/render_metadata.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "io/scene_hash.h"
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
  std::error_code error;
  if (!fs::is_directory(dir, error))
    throw InputError("bench render: scenes directory '" + dir.string() + "' does not exist" +
                     (error ? " (" + error.message() + ")" : std::string()) +
                     "; run from the repository root or pass --scenes DIR or --scene PATH");
  std::vector<fs::path> scenes;
  for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error))
    if (it->is_regular_file(error) && it->path().extension() == ".json") scenes.push_back(it->path());
  if (error) throw InputError("bench render: scenes directory '" + dir.string() + "': " + error.message());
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
// any warming of caches favours the general one. Then specialised with the
// first-hit AOVs (alpha, depth, normal, tangent) and without them again:
// what the AOVs cost, and that without them the kernels cost what they did
// before (the first and last specialised runs, the same kernels).
struct SpecializationRow {
  std::string scene;
  double generalSeconds;
  double specializedSeconds;
  double aovSeconds;
  double specializedAgainSeconds;
};

void printSpecializationTable(const std::vector<SpecializationRow>& rows) {
  std::printf("\nspecialisation (GPU): sampling seconds (after a warm-up sample, without the BVH build and "
              "pipelines) with the general kernels, with kernels specialised to the scene, specialised with the "
              "first-hit AOVs (alpha, depth, normal, tangent: render --aovs) and specialised without them again\n\n"
              "| %-16s | %9s | %11s | %8s | %9s | %13s | %9s |\n"
              "|------------------|-----------|-------------|----------|-----------|---------------|-----------|\n",
              "scene", "general", "specialised", "speed-up", "with AOVs", "without again", "AOV cost");
  for (const SpecializationRow& r : rows)
    std::printf("| %-16s | %9.3f | %11.3f | %7.3fx | %9.3f | %13.3f | %8.3fx |\n", r.scene.c_str(), r.generalSeconds,
                r.specializedSeconds, r.generalSeconds / r.specializedSeconds, r.aovSeconds, r.specializedAgainSeconds,
                2 * r.aovSeconds / (r.specializedSeconds + r.specializedAgainSeconds));
}

// One renderer on one scene: its renders with each seed, measured alike.
struct TimeToErrorRow {
  std::string scene;
  std::string renderer;
  uint32_t spp;
  uint32_t width, height;
  size_t seeds;
  double samplingSeconds;  // mean per render
  double setupSeconds;     // mean per render
  size_t hairPixels;
  double noise;                      // seedNoiseRmse over the hair pixels
  std::optional<double> rmseVsReference;  // hairvk's first seed against its reference, with --reference-spp
};

double timeToError(const TimeToErrorRow& r) { return r.noise * std::sqrt(r.samplingSeconds); }

// The CPU double reference at `referenceSpp` (seed 0x5EF0, as tradeoff's),
// read from `cacheDir` when an earlier run left it there (the file name
// holds the scene, resolution and spp; its pixelFilter attribute must be
// the scene's filter), else rendered and, with a `cacheDir`, written there
// (its path added to `written`).
RgbImage timeToErrorReference(const Scene& scene, const std::string& name, uint32_t referenceSpp,
                              const std::string& cacheDir, const std::string& commandLine,
                              std::vector<std::string>& written) {
  const std::string cached = cacheDir.empty() ? "" : cacheDir + "/" + name + "_" + std::to_string(scene.camera.width) +
                                                        "x" + std::to_string(scene.camera.height) + "_" +
                                                        std::to_string(referenceSpp) + "spp.exr";
  if (!cached.empty() && regularFileProblem(cached) != "no such file") {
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
    ImageMetadata metadata = renderMetadata(scene, referenceSpp, 0x5EF0u, reference.seconds, commandLine);
    metadata.sceneHash = sceneHash(scene);
    writeImage(cached, image, metadata);
    written.push_back(cached);
  }
  return image;
}

void printTimeToErrorTable(const std::vector<TimeToErrorRow>& rows, uint32_t referenceSpp) {
  std::printf("time to error: noise over the hair pixels from renders with different seeds%s\n\n",
              referenceSpp ? (", and hairvk's RMSE against its CPU double reference at " + std::to_string(referenceSpp) +
                              " spp").c_str()
                           : "");
  std::printf("| %-14s | %-9s | %9s | %5s | %5s | %10s | %7s | %16s | %11s | %10s | %14s | %13s | %15s | %11s |\n",
              "scene", "renderer", "size", "spp", "seeds", "sampling s", "setup s", "camera samples/s", "hair pixels",
              "noise RMSE", "noise x sqrt(s)", "noise / Cycles", "time to error / Cycles", "RMSE vs ref");
  std::printf("|----------------|-----------|-----------|-------|-------|------------|---------|------------------|"
              "-------------|------------|-----------------|----------------|------------------------|-------------|\n");
  for (const TimeToErrorRow& r : rows) {
    const auto cycles = std::find_if(rows.begin(), rows.end(), [&](const TimeToErrorRow& other) {
      return other.scene == r.scene && other.renderer == "cycles";
    });
    char ratios[2][32] = {"-", "-"}, reference[32] = "-", size[32];
    if (cycles != rows.end() && r.renderer != "cycles") {
      std::snprintf(ratios[0], 32, "%.3fx", r.noise / cycles->noise);
      std::snprintf(ratios[1], 32, "%.3fx", timeToError(r) / timeToError(*cycles));
    }
    if (r.rmseVsReference) std::snprintf(reference, 32, "%.4f", *r.rmseVsReference);
    std::snprintf(size, 32, "%ux%u", r.width, r.height);
    const double samplesPerSecond = double(r.width) * r.height * r.spp / r.samplingSeconds;
    std::printf("| %-14s | %-9s | %9s | %5u | %5zu | %10.3f | %7.2f | %14.3f M | %11zu | %10.4f | %15.4f | %14s | %22s | %11s |\n",
                r.scene.c_str(), r.renderer.c_str(), size, r.spp, r.seeds, r.samplingSeconds, r.setupSeconds,
                samplesPerSecond * 1e-6, r.hairPixels, r.noise, timeToError(r), ratios[0], ratios[1], reference);
  }
  std::printf("\nsampling s, setup s: the mean per render, wall clock. hairvk: sampling alone (GPU: timeSampling, after "
              "a warm-up sample); setup, the records, BVH and on the GPU its upload and pipelines. Cycles (Blender, "
              "tools/cycles_render.py, all cores): from its first sample to its last, as its log times them; setup, "
              "the rest of its render (scene sync, BVH), without Blender's start.\ncamera samples/s: width x height x "
              "spp over sampling s.\nhair pixels: those whose camera ray through the pixel centre meets hair first "
              "(hairvk's geometry, the same mask for every renderer).\nnoise RMSE: the root of the per-pixel variance "
              "across the seeds' renders, over the hair pixels' RGB channels: one render's noise, bias left out, "
              "measured the same way for both renderers.\nnoise x sqrt(s): time to error, the same at any spp for an "
              "unbiased renderer; / Cycles <= 1 meets the target.\n");
}

// Which Blender renders the Cycles rows: `--cycles auto` (the default) the
// one on PATH if any, `off` none, anything else the executable it names.
std::optional<std::string> cyclesBlender(const BenchRenderArgs& args) {
  const std::string& choice = args.cycles;
  if (choice == "off") return std::nullopt;
  if (choice == "auto") {
    std::optional<std::string> blender = blenderOnPath();
    if (!blender) std::fprintf(stderr, "bench render: blender is not on PATH: no Cycles rows (apt-get install blender)\n");
    return blender;
  }
  if (!regularFileProblem(choice).empty())
    throw InputError("bench render: --cycles = '" + choice + "' is neither auto, off nor a Blender executable (" +
                     regularFileProblem(choice) + ")");
  return choice;
}

int runTimeToError(const BenchRenderArgs& args, const std::vector<fs::path>& scenePaths) {
  const Resolution resolution = args.resolution.value_or(Resolution{256, 256});
  const uint32_t spp = args.spp.value_or(16);
  const uint32_t seedCount = args.seeds;
  const uint32_t referenceSpp = args.referenceSpp.value_or(0);
  const std::string& cacheDir = args.referenceDir;
  if (!cacheDir.empty()) {
    std::error_code error;
    fs::create_directories(cacheDir, error);
    if (!fs::is_directory(cacheDir, error))
      throw InputError("bench render: --reference-dir: " + cacheDir + " is not a directory that can be made" +
                       (error ? " (" + error.message() + ")" : ""));
  }
  const std::optional<std::string> blender = cyclesBlender(args);
  vk::ContextOptions contextOptions;
  contextOptions.deviceSelector = args.device.vulkanSelector;
  vk::Context context(contextOptions);
  std::vector<TimeToErrorRow> rows;
  std::vector<std::string> written;
  for (const fs::path& path : scenePaths) {
    Scene scene = loadScene(path.string());
    scene.hostMemoryLimit = args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit);
    scene.gpuPathPool = GpuRendererSettings{}.poolSize;
    scene.camera.width = resolution.width;
    scene.camera.height = resolution.height;
    const std::string name = path.stem().string();
    std::vector<uint32_t> seeds;
    for (uint32_t k = 0; k < seedCount; ++k) seeds.push_back(scene.film.seed + k);
    const std::vector<bool> hair = pixelsSeeingHairFirst(buildRenderScene(scene), scene.camera);
    const size_t hairPixels = size_t(std::count(hair.begin(), hair.end(), true));
    const std::optional<RgbImage> reference =
        referenceSpp
            ? std::optional(timeToErrorReference(scene, name, referenceSpp, cacheDir, args.commandLine, written))
            : std::nullopt;
    for (Engine engine : {Engine::Gpu, Engine::CpuFloat}) {
      TimeToErrorRow row{name, engineName(engine), spp, resolution.width, resolution.height, seeds.size(), 0, 0,
                         hairPixels, 0, std::nullopt};
      std::vector<RgbImage> renders;
      for (uint32_t seed : seeds) {
        std::fprintf(stderr, "bench render: %s: %s, %u spp, seed %u\n", name.c_str(), engineName(engine), spp, seed);
        const Measured measured = measureRender(scene, engine, spp, seed, &context);
        row.samplingSeconds += measured.seconds / double(seeds.size());
        row.setupSeconds += measured.setupSeconds / double(seeds.size());
        renders.push_back(measured.film.mean());
      }
      row.noise = seedNoiseRmse(renders, hair);
      if (reference) row.rmseVsReference = rmseOver(renders.front(), *reference, hair);
      rows.push_back(std::move(row));
    }
    if (blender) {
      std::fprintf(stderr, "bench render: %s: Cycles, %u spp, %u seeds\n", name.c_str(), spp, seedCount);
      const CyclesRenders cycles = renderInCycles(scene, spp, seeds, *blender, args.cyclesScript);
      rows.push_back({name, "cycles", spp, resolution.width, resolution.height, seeds.size(), cycles.samplingSeconds,
                      cycles.renderSeconds - cycles.samplingSeconds, hairPixels, seedNoiseRmse(cycles.images, hair),
                      std::nullopt});
    }
  }
  printTimeToErrorTable(rows, referenceSpp);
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
    scene.hostMemoryLimit = args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit);
    scene.gpuPathPool = GpuRendererSettings{}.poolSize;
    scene.camera.width = resolution.width;
    scene.camera.height = resolution.height;
    const RenderScene renderScene = buildRenderScene(scene);
    const std::string name = path.stem().string();

    GpuRenderOptions gpuOptions;
    gpuOptions.spp = spp;
    gpuOptions.settings.seed = scene.film.seed;
    GpuRender gpu = renderGpu(context, renderScene, scene.camera, scene.integrator, gpuOptions);
    rows.push_back({name, context.deviceInfo().name, gpu.stats, std::move(gpu.kernelMilliseconds), gpu.peakDeviceBytes});
    auto samplingSeconds = [&](bool specialize, AovSet aovs) {
      GpuRendererSettings settings = gpuOptions.settings;
      settings.specialize = specialize;
      settings.aovs = aovs;
      GpuRenderer renderer(context, renderScene, scene.camera, scene.integrator, settings);
      return timeSampling(renderer, spp);
    };
    const double specialized = samplingSeconds(true, {});
    const double general = samplingSeconds(false, {});
    const double withAovs = samplingSeconds(true, parseAovList("alpha,depth,normal,tangent", "bench render"));
    specializationRows.push_back({name, general, specialized, withAovs, samplingSeconds(true, {})});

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
