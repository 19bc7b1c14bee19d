// hairvk render: a scene file to an image on the CPU reference renderer or
// the GPU wavefront renderer.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>

#include "cmd/commands.h"
#include "errors.h"
#include "io/output_file.h"
#include "render/render_metadata.h"
#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "io/image_io.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "io/scene_hash.h"

namespace hairvk {

namespace {

std::atomic<bool> gStopRequested{false};
std::atomic<int> gStopSignal{0};

extern "C" void requestStop(int signal) {
  gStopSignal.store(signal);
  gStopRequested.store(true);
}

// SIGINT and SIGTERM set gStopRequested while this lives.
class StopOnSignal {
 public:
  StopOnSignal() {
    gStopRequested.store(false);
    gStopSignal.store(0);
    struct sigaction action {};
    action.sa_handler = requestStop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previousInt_);
    sigaction(SIGTERM, &action, &previousTerm_);
  }
  ~StopOnSignal() {
    sigaction(SIGINT, &previousInt_, nullptr);
    sigaction(SIGTERM, &previousTerm_, nullptr);
  }

 private:
  struct sigaction previousInt_ {};
  struct sigaction previousTerm_ {};
};

// The line a pass ends with on a terminal: redrawn in place (\r, then clear
// to the end of the line) so a long render shows one line, not thousands.
void printProgressLine(uint32_t samplesDone, uint32_t spp, uint64_t pixels, double seconds) {
  constexpr int kBarWidth = 10;
  const int filled = int(uint64_t(kBarWidth) * samplesDone / spp);
  const double samplesPerSecond = double(samplesDone) * double(pixels) / seconds;
  const double etaSeconds = seconds / samplesDone * (spp - samplesDone);
  std::fprintf(stderr, "\rrender: [%s%s] %u/%u spp, %.2f Msamples/s, ETA %.1f s\033[K",
               std::string(filled, '#').c_str(), std::string(kBarWidth - filled, '.').c_str(), samplesDone, spp,
               samplesPerSecond * 1e-6, etaSeconds);
}

// A render stopped by SIGINT or SIGTERM exits as the shell reports a
// process the signal ended, 128 + its number (130, 143), after writing the
// samples done, so a scheduler does not count a preempted job as finished.
int exitStatusForSignal(int signal) { return 128 + signal; }

// The samples a resumed render starts from: a checkpoint's film and spp
// (none when not resuming).
struct ResumedSamples {
  Film film;
  uint32_t spp = 0;
  double renderSeconds = 0;
  std::string sceneHash;  // the checkpoint's hairvk:sceneHash
};

// Pixel i of the checkpoint's samples and the film's new ones, weighted by
// their counts.
glm::vec3 combinedPixel(const ResumedSamples& resumed, const Film& film, size_t i) {
  if (resumed.spp == 0)
    return film.samplesPerPixel > 0 ? glm::vec3(film.sum[i] / double(film.samplesPerPixel)) : glm::vec3(0);
  const double spp = double(resumed.spp) + film.samplesPerPixel;
  return glm::vec3((resumed.film.sum[i] + film.sum[i]) / spp);
}

// The image of the checkpoint's samples and the film's new ones, with the
// film's AOVs.
RgbImage combinedImage(const ResumedSamples& resumed, const Film& film) {
  if (resumed.spp == 0) return film.image();
  Film total = resumed.film;
  total.add(film);
  return total.image();
}

// Why the image of `resumed` and `film` must not be written: its first pixel
// that is not finite ("" if none). The scene's values are checked against
// the float renderer's range (kMaxEmission), so this is the last guard:
// never an image with NaN or inf. Checked after every pass, without a copy
// of the image.
std::string nonFinitePixel(const ResumedSamples& resumed, const Film& film) {
  for (size_t i = 0; i < film.sum.size(); ++i) {
    const glm::vec3 p = combinedPixel(resumed, film, i);
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) continue;
    return "render: pixel (" + std::to_string(i % film.width) + ", " + std::to_string(i / film.width) +
           ") is not finite after " + std::to_string(resumed.spp + film.samplesPerPixel) +
           " samples per pixel; nothing written (a value of the scene or of --resume's image beyond the float "
           "renderer's range)";
  }
  return "";
}

// Reads --resume's checkpoint and makes the render continue it: its size and
// seed (a --res or --seed that differs is an error), sample indices from its
// spp on, up to `targetSpp` in all.
ResumedSamples resumeFrom(const std::string& path, const RenderArgs& args, Scene& scene) {
  ExrFile checkpoint = readExr(path, ExrChannels::ColourAndAovs);
  // An spp of -1 read as none ("not written by hairvk render?").
  if (!checkpoint.metadataProblem.empty())
    throw InputError(path + ": " + checkpoint.metadataProblem + "; cannot resume it");
  const ImageMetadata& m = checkpoint.metadata;
  if (m.spp == 0) throw InputError(path + ": no spp attribute (not written by hairvk render?); cannot resume it");
  const Resolution size{checkpoint.image.width, checkpoint.image.height};
  const Resolution asked = args.resolution.value_or(size);
  if (asked.width != size.width || asked.height != size.height)
    throw InputError("render: --res " + std::to_string(asked.width) + "x" + std::to_string(asked.height) + " differs from " +
                     path + "'s " + std::to_string(size.width) + "x" + std::to_string(size.height));
  if (args.seed && *args.seed != m.seed)
    throw InputError("render: --seed differs from " + path + "'s seed " + std::to_string(m.seed) +
                     "; a resumed render continues the checkpoint's samples with its seed");
  if (scene.film.spp <= m.spp)
    throw InputError("render: " + path + " already holds " + std::to_string(m.spp) + " spp; --spp (" +
                     std::to_string(scene.film.spp) + ") is the total to reach and must be larger");
  const AovSet checkpointAovs = parseAovList(m.aovs, path + ": hairvk:aovs");
  if (checkpointAovs != scene.film.aovs)
    throw InputError("render: " + path + " holds the AOVs \"" + m.aovs + "\" but this render asks for \"" +
                     aovListText(scene.film.aovs) + "\" (--aovs or the scene's film.aovs); a resumed render " +
                     "continues the checkpoint's passes, so ask for the same ones");
  scene.camera.width = size.width;
  scene.camera.height = size.height;
  scene.film.seed = m.seed;
  return ResumedSamples{filmFromImage(checkpoint.image, m.spp, checkpointAovs, path), m.spp, m.renderSeconds,
                        m.sceneHash};
}

}  // namespace

int runCommand(const RenderArgs& args) {
  const std::string& scenePath = args.scene;
  const Precision precision = args.precision;
  const unsigned threads = args.threads.value_or(0);
  const uint32_t poolSize = args.pool.value_or(GpuRendererSettings{}.poolSize);
  const double checkpointSeconds = args.checkpointSeconds;
  const double timeLimitSeconds = args.timeLimitSeconds;
  // Before the scene is read, as the other options are checked.
  std::optional<AovSet> aovsAsked;
  if (args.aovs) aovsAsked = parseAovList(*args.aovs, "render: --aovs");
  if (args.output) imageFormatOf(*args.output);
  // Not imageFormatOf, whose message is about outputs.
  if (args.resume && std::filesystem::path(*args.resume).extension() != ".exr")
    throw InputError("render: --resume " + *args.resume +
                     ": expected a checkpoint .exr that hairvk render wrote (a PNG holds no spp and clamps)");

  Scene scene = loadScene(scenePath);
  scene.hostMemoryLimit = args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit);
  if (!args.device.cpu) scene.gpuPathPool = poolSize;
  scene.film.spp = args.spp.value_or(scene.film.spp);
  if (aovsAsked) scene.film.aovs = *aovsAsked;
  ResumedSamples resumed;
  if (args.resume) {
    resumed = resumeFrom(*args.resume, args, scene);
  } else {
    const Resolution resolution = args.resolution.value_or(Resolution{scene.camera.width, scene.camera.height});
    scene.camera.width = resolution.width;
    scene.camera.height = resolution.height;
    scene.film.seed = args.seed.value_or(scene.film.seed);
  }
  const std::string output = args.output.value_or(scene.film.output);
  if (imageFormatOf(output) == ImageFormat::Png && !scene.film.aovs.empty())
    throw InputError("render: " + output + ": PNG holds only the colour, not the AOVs \"" +
                     aovListText(scene.film.aovs) + "\" asked for by " +
                     (aovsAsked ? "--aovs" : "the scene's film.aovs") +
                     "; write an .exr (they become its layers) or pass --aovs none");
  // Before hours of rendering go into it.
  checkOutput(output, filesReadBy(scene));
  // New samples to add: the rest of --spp after the checkpoint's.
  const uint32_t newSpp = scene.film.spp - resumed.spp;

  const RenderScene renderScene = buildRenderScene(scene);
  // After the loaders, which name what is wrong with a file.
  const std::string hash = sceneHash(scene);
  if (resumed.spp > 0 && resumed.sceneHash != hash)
    throw InputError("render: " + *args.resume + " is a render of another scene (hairvk:sceneHash " +
                     (resumed.sceneHash.empty() ? std::string("missing") : resumed.sceneHash) + ", this scene's " +
                     hash + "); cannot resume it");
  for (const std::string& warning : scene.warnings) std::fprintf(stderr, "hairvk: warning: %s\n", warning.c_str());
  const bool tty = ::isatty(STDERR_FILENO);
  auto metadataFor = [&](const Film& film, double seconds) {
    ImageMetadata metadata = renderMetadata(scene, resumed.spp + film.samplesPerPixel, scene.film.seed,
                                            resumed.renderSeconds + seconds, args.commandLine);
    metadata.sceneHash = hash;
    metadata.aovs = aovListText(scene.film.aovs);
    return metadata;
  };
  double lastCheckpointSeconds = 0;
  bool timeLimitReached = false;
  std::string nonFinite;  // why the film may not be written; stops the render
  auto onPass = [&](const Film& film, const RenderStats& stats) {
    const uint32_t done = resumed.spp + film.samplesPerPixel;
    if (tty)
      printProgressLine(done, scene.film.spp, uint64_t(scene.camera.width) * scene.camera.height, stats.seconds);
    else
      std::fprintf(stderr, "render: pass %u/%u, %.2f s\n", done, scene.film.spp, stats.seconds);
    std::fflush(stderr);
    nonFinite = nonFinitePixel(resumed, film);
    if (!nonFinite.empty()) return false;
    if (checkpointSeconds > 0 && stats.seconds - lastCheckpointSeconds >= checkpointSeconds &&
        done < scene.film.spp) {
      writeImage(output, combinedImage(resumed, film), metadataFor(film, stats.seconds));
      lastCheckpointSeconds = stats.seconds;
    }
    timeLimitReached = timeLimitSeconds > 0 && stats.seconds >= timeLimitSeconds;
    return !timeLimitReached;
  };
  std::optional<vk::Context> context;
  Film film;
  RenderStats stats;
  vk::StageTimings kernelMilliseconds;
  uint64_t peakDeviceBytes = 0, plannedPeakDeviceBytes = 0;
  double longestDispatchMs = 0;
  uint32_t largestChunkPaths = 0;
  std::string modelReads;  // GPU only: how the kernels read the BVH
  std::optional<std::string> deviceFailure;  // the Vulkan error that ended a GPU render part way
  {
    StopOnSignal stopOnSignal;
    if (args.device.cpu) {
      CpuRenderOptions renderOptions;
      renderOptions.spp = newSpp;
      renderOptions.seed = scene.film.seed;
      renderOptions.firstSample = resumed.spp;
      renderOptions.aovs = scene.film.aovs;
      renderOptions.precision = precision;
      renderOptions.threads = threads;
      renderOptions.stop = &gStopRequested;
      renderOptions.onPass = onPass;
      CpuRender render = renderCpu(renderScene, scene.camera, scene.integrator, renderOptions);
      film = std::move(render.film);
      stats = render.stats;
    } else {
      context.emplace(vk::ContextOptions{.deviceSelector = args.device.vulkanSelector});
      GpuRenderOptions renderOptions;
      renderOptions.spp = newSpp;
      renderOptions.settings.seed = scene.film.seed;
      renderOptions.settings.firstSample = resumed.spp;
      renderOptions.settings.poolSize = poolSize;
      renderOptions.settings.aovs = scene.film.aovs;
      renderOptions.stop = &gStopRequested;
      renderOptions.onPass = onPass;
      GpuRender render;
      try {
        render = renderGpu(*context, renderScene, scene.camera, scene.integrator, renderOptions);
      } catch (const GpuRenderFailure& failure) {
        render = failure.finished;
        deviceFailure = failure.what();
      }
      film = std::move(render.film);
      stats = render.stats;
      kernelMilliseconds = std::move(render.kernelMilliseconds);
      peakDeviceBytes = render.peakDeviceBytes;
      plannedPeakDeviceBytes = render.plannedPeakDeviceBytes;
      longestDispatchMs = render.longestDispatchMs;
      largestChunkPaths = render.largestChunkPaths;
      modelReads = std::string(render.modelArrays == vk::ModelArrays::ByAddress ? "model arrays by address"
                                                                                 : "model arrays bound") +
                   ", nodes read as " + vk::modelReadsName(render.modelReads);
    }
  }
  if (tty) std::fputc('\n', stderr);
  if (!nonFinite.empty()) throw InputError(nonFinite);
  const uint32_t sppDone = resumed.spp + film.samplesPerPixel;
  if (deviceFailure && film.samplesPerPixel == 0)
    throw vk::VulkanError(*deviceFailure + "; no pass had finished, nothing written");
  const int stopSignal = gStopSignal.load();
  if (timeLimitReached && sppDone < scene.film.spp)
    std::fprintf(stderr, "render: reached --time-limit %g s after %u of %u samples per pixel\n", timeLimitSeconds,
                 sppDone, scene.film.spp);
  else if (!deviceFailure && sppDone < scene.film.spp)
    std::fprintf(stderr, "render: stopped by a signal after %u of %u samples per pixel (%s; exit status %d)\n",
                 sppDone, scene.film.spp, strsignal(stopSignal), exitStatusForSignal(stopSignal));
  if (film.samplesPerPixel == 0) {
    std::fprintf(stderr, "hairvk: error: render: stopped before the first pass; nothing written\n");
    return stopSignal ? exitStatusForSignal(stopSignal) : 2;
  }
  // Validation messages make the run a failure, which must not replace a good output.
  const int status = context ? exitStatusAfterValidation(*context, 0) : 0;
  if (status != 0) return status;

  if (const std::string problem = nonFinitePixel(resumed, film); !problem.empty()) throw InputError(problem);
  writeImage(output, combinedImage(resumed, film), metadataFor(film, stats.seconds));
  if (deviceFailure)
    throw vk::VulkanError(*deviceFailure + "; wrote the " + std::to_string(sppDone) + " of " +
                          std::to_string(scene.film.spp) + " samples per pixel finished to " + output);

  if (args.stats) {
    std::printf("device          %s\n", context ? context->deviceInfo().name.c_str() : "cpu");
    std::printf("resolution      %ux%u\n", film.width, film.height);
    std::printf("spp             %u\n", sppDone);
    std::printf("segments        %zu\n", renderScene.geometry.hairCurves.segmentCount());
    std::printf("render seconds  %.3f\n", stats.seconds);
    std::printf("paths           %llu\n", (unsigned long long)stats.paths);
    std::printf("rays            %llu (%.3f M/s)\n", (unsigned long long)stats.rays, stats.rays / stats.seconds * 1e-6);
    std::printf("shadow rays     %llu (%.3f M/s)\n", (unsigned long long)stats.shadowRays,
                stats.shadowRays / stats.seconds * 1e-6);
    std::printf("rays per path   %.2f\n", double(stats.rays) / double(stats.paths));
    for (const auto& [kernel, ms] : kernelMilliseconds) std::printf("kernel %-12s %.3f ms\n", kernel.c_str(), ms);
    if (context) {
      std::printf("peak device memory %s (%llu bytes; planned %llu bytes)\n", vk::formatBytes(peakDeviceBytes).c_str(),
                  (unsigned long long)peakDeviceBytes, (unsigned long long)plannedPeakDeviceBytes);
      std::printf("longest dispatch %.3f ms (at most %u paths a dispatch; --pool bounds it)\n", longestDispatchMs,
                  largestChunkPaths);
      std::printf("model reads     %s\n", modelReads.c_str());
    }
  }
  std::fprintf(stderr, "render: wrote %s (%u spp)\n", output.c_str(), sppDone);
  return sppDone < scene.film.spp && stopSignal ? exitStatusForSignal(stopSignal) : 0;
}

}  // namespace hairvk
