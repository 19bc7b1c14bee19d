// hairvk preview: a scene accumulating progressively in a window, on the GPU
// wavefront renderer of `hairvk render --device gpu`, with an orbit camera
// and a look-development panel.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "vk/loader.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "cmd/commands.h"
#include "errors.h"
#include "preview/look_dev.h"
#include "preview/orbit_camera.h"
#include "preview/panel.h"
#include "preview/pass_preview.h"
#include "preview/preview_window.h"
#include "render/render_metadata.h"
#include "render/gpu_renderer.h"
#include "io/image_io.h"
#include "io/output_file.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "io/scene_hash.h"

namespace hairvk {

namespace {

// The GPU work one frame aims at: short enough for the window to follow the
// mouse, long enough that presenting costs little of the frame.
constexpr double kFrameGpuSeconds = 0.06;

std::string stemOf(const std::string& path) {
  std::filesystem::path p(path);
  return p.replace_extension().string();
}

// Per pixel, the sample variance of its radiance (0 with fewer than two
// samples), from the film's sums with the pass in progress counted.
RgbImage sampleVariance(const GpuRenderer& renderer) {
  const Film& film = renderer.film();
  RgbImage variance{film.width, film.height, std::vector<glm::vec3>(film.sum.size())};
  for (size_t i = 0; i < film.sum.size(); ++i) {
    const double n = renderer.pixelSamples(i);
    if (n < 2) continue;
    variance.pixels[i] = glm::vec3(glm::max((film.sumSquares[i] - film.sum[i] * film.sum[i] / n) / (n - 1), 0.0));
  }
  return variance;
}

// What the window changed from the scene's files, for the scene hash: the
// view when it was moved, the panel's material and light when edited.
std::string previewEdits(bool viewEdited, const CameraDesc& view, bool lookEdited, const LookDev& look) {
  std::string edits;
  char text[512];
  if (viewEdited) {
    std::snprintf(text, sizeof text, "view eye %.17g %.17g %.17g target %.17g %.17g %.17g up %.17g %.17g %.17g\n",
                  view.eye.x, view.eye.y, view.eye.z, view.target.x, view.target.y, view.target.z, view.up.x,
                  view.up.y, view.up.z);
    edits += text;
  }
  if (lookEdited) {
    std::snprintf(text, sizeof text,
                  "look material %u absorption %d %.17g %.17g %.17g beta_m %.17g beta_n %.17g alpha %.17g eta %.17g "
                  "light %u intensity %.17g direction %.17g %.17g %.17g\n",
                  look.material, int(look.absorption), look.absorptionValues.x, look.absorptionValues.y,
                  look.absorptionValues.z, look.betaM, look.betaN, look.alphaDeg, look.eta, look.light,
                  look.lightIntensity, look.lightDirection.x, look.lightDirection.y, look.lightDirection.z);
    edits += text;
  }
  return edits;
}

// What a saved image is a render of: the scene's files at the image's size,
// and what the window changed.
struct PreviewState {
  CameraDesc view;  // the camera the film was rendered with
  std::string edits;
  std::string commandLine;
};

// OUT.exr and OUT.png (and OUT.variance.exr); the spp attribute counts the
// passes finished (pixels of a pass in progress hold one sample more). The
// images are what the window shows: in the first pass, the pixels not yet
// reached take their nearest reached neighbour's value (previewImage); the
// variance is of the samples each pixel holds. The scene hash is a render's
// of the same files and size when the window changed nothing.
// The files saveImages writes.
std::vector<std::string> savedFiles(const std::string& path, bool variance) {
  const std::string stem = stemOf(path);
  std::vector<std::string> files = {stem + ".exr", stem + ".png"};
  if (variance) files.push_back(stem + ".variance.exr");
  return files;
}

std::string saveImages(const std::string& path, const GpuRenderer& renderer, const Scene& scene,
                       const PreviewState& state, bool variance) {
  const std::string stem = stemOf(path);
  Scene rendered = scene;
  rendered.camera = state.view;
  ImageMetadata metadata = renderMetadata(rendered, renderer.film().samplesPerPixel, scene.film.seed,
                                          renderer.stats().seconds, state.commandLine);
  metadata.sceneHash = sceneHash(rendered, state.edits);
  const RgbImage image = previewImage(renderer);
  writeImage(stem + ".exr", image, metadata);
  writeImage(stem + ".png", image, metadata);
  if (variance) writeImage(stem + ".variance.exr", sampleVariance(renderer), metadata);
  return "saved " + stem + ".exr, " + stem + ".png" + (variance ? " and " + stem + ".variance.exr" : std::string()) +
         " at " + std::to_string(metadata.spp) + " spp";
}

// A chunk (the pool's paths) is the least a frame traces. On a CPU device
// (lavapipe) one chunk of the batch renderer's pool takes seconds; this
// many paths take tens of milliseconds, at no loss of samples per second
// (docs/preview.md).
constexpr uint32_t kCpuDevicePool = 2048;

// Paths per frame for kFrameGpuSeconds of device work, from the rate the
// frames so far achieved.
class FrameBudget {
 public:
  explicit FrameBudget(uint64_t firstBudget) : budget_(firstBudget) {}
  uint64_t paths() const { return budget_; }
  void record(uint64_t paths, double seconds) {
    if (paths == 0 || seconds <= 0) return;
    const double target = double(paths) / seconds * kFrameGpuSeconds;
    // At most halving or doubling per frame: one frame slowed by something
    // else (the system, the window) must not swing the budget.
    budget_ = uint64_t(std::clamp(target, double(budget_) / 2, double(budget_) * 2));
  }

 private:
  uint64_t budget_;
};

// Samples traced so far since the last restart: passes and the pass in progress.
uint64_t samplesTraced(const GpuRenderer& renderer) {
  const Film& film = renderer.film();
  return uint64_t(film.samplesPerPixel) * film.sum.size() + renderer.passPixelsDone();
}

}  // namespace

int runCommand(const PreviewArgs& args) {
  const std::string& scenePath = args.scene;
  const Resolution firstSize = args.firstSize;
  const uint32_t sppLimit = args.sppLimit;
  const uint64_t frameLimit = args.frameLimit;
  const bool saveVariance = args.saveVariance;

  Scene scene = loadScene(scenePath);
  scene.hostMemoryLimit = args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit);
  // Its pool needs the device, made after the scene: the largest it takes.
  scene.gpuPathPool = std::max(args.pool.value_or(0), GpuRendererSettings{}.poolSize);
  scene.film.seed = args.seed.value_or(scene.film.seed);
  const std::string savePath = args.save.value_or(scene.film.output);
  imageFormatOf(savePath);
  // Every file a save writes, before the window opens.
  for (const std::string& saved : savedFiles(savePath, saveVariance)) checkOutput(saved, filesReadBy(scene));
  LookDev lookDev = lookDevOf(scene);
  RenderScene renderScene = buildRenderScene(scene);

  WindowSystem windowSystem;
  const std::unique_ptr<vk::Context> context = windowSystem.createContext(args.device.vulkanSelector);
  vk::Context& ctx = *context;
  PreviewWindow window(ctx, firstSize.width, firstSize.height, "hairvk preview");
  OrbitCamera orbit(scene.camera);
  GpuRendererSettings settings;
  settings.seed = scene.film.seed;
  const bool cpuDevice = ctx.deviceInfo().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  settings.poolSize = args.pool.value_or(cpuDevice ? kCpuDevicePool : settings.poolSize);
  GpuRenderer renderer(ctx, renderScene, orbit.camera(window.width(), window.height()), scene.integrator, settings);
  bool viewEdited = false, lookEdited = false;
  // The scene's state when saved: the film's camera (its size may lag the
  // window's by a frame) and what the window changed.
  auto previewState = [&] {
    const CameraDesc view = orbit.camera(renderer.film().width, renderer.film().height);
    return PreviewState{view, previewEdits(viewEdited, view, lookEdited, lookDev), args.commandLine};
  };

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  FrameBudget budget(settings.poolSize);
  PanelStatus status;
  status.device = ctx.deviceInfo().name;
  uint64_t frames = 0, samplesInWindow = 0, framesInWindow = 0, samplesAll = 0;
  Clock::time_point windowStart = start;
  while (!glfwWindowShouldClose(window.handle())) {
    glfwPollEvents();
    window.beginFrame();
    bool cameraChanged = renderer.film().width != window.width() || renderer.film().height != window.height();

    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureMouse) {
      const double dx = io.MouseDelta.x, dy = io.MouseDelta.y;
      const bool moved = dx != 0 || dy != 0;
      if (moved && (ImGui::IsMouseDown(ImGuiMouseButton_Middle) ||
                    (ImGui::IsMouseDown(ImGuiMouseButton_Left) && io.KeyShift))) {
        orbit.pan(dx, dy, window.height());
        cameraChanged = viewEdited = true;
      } else if (moved && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        orbit.orbit(dx, dy, window.height());
        cameraChanged = viewEdited = true;
      }
      if (io.MouseWheel != 0) {
        orbit.dolly(io.MouseWheel);
        cameraChanged = viewEdited = true;
      }
    }
    if (!io.WantCaptureKeyboard) {
      if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) {
        orbit.reset();
        cameraChanged = true;
        viewEdited = false;
      }
      if (ImGui::IsKeyPressed(GLFW_KEY_S, false)) {
        try {
          status.message = saveImages(savePath, renderer, scene, previewState(), false);
        } catch (const std::exception& e) {  // shown in the panel; the session goes on
          status.message = std::string("not saved: ") + e.what();
        }
      }
      if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) glfwSetWindowShouldClose(window.handle(), GLFW_TRUE);
    }
    if (cameraChanged) renderer.setCamera(orbit.camera(window.width(), window.height()));

    status.spp = renderer.film().samplesPerPixel;
    const CameraDesc view = orbit.camera(window.width(), window.height());
    status.viewSinTheta = glm::dot(glm::normalize(view.eye - view.target), glm::normalize(view.up));
    if (drawPanel(scene, lookDev, status)) {
      try {
        applyLookDev(scene, renderScene, lookDev, renderer);
        lookEdited = true;
        status.message.clear();
      } catch (const InputError& e) {
        status.message = e.what();
      }
    }

    const uint64_t pixels = uint64_t(window.width()) * window.height();
    const uint64_t before = samplesTraced(renderer);
    const uint64_t wanted = sppLimit ? std::min(budget.paths(), sppLimit * pixels - before) : budget.paths();
    if (wanted > 0) {
      const Clock::time_point t0 = Clock::now();
      renderer.advance(wanted);
      budget.record(samplesTraced(renderer) - before, std::chrono::duration<double>(Clock::now() - t0).count());
    }
    const uint64_t traced = samplesTraced(renderer) - before;
    samplesInWindow += traced;
    samplesAll += traced;

    window.present(previewImage(renderer));
    ++frames;
    ++framesInWindow;
    const double windowSeconds = std::chrono::duration<double>(Clock::now() - windowStart).count();
    if (windowSeconds >= 0.5) {
      status.samplesPerSecond = double(samplesInWindow) / windowSeconds;
      status.framesPerSecond = double(framesInWindow) / windowSeconds;
      char title[160];
      std::snprintf(title, sizeof title, "hairvk preview - %u spp, %.2f Msamples/s, %.1f frames/s",
                    renderer.film().samplesPerPixel, status.samplesPerSecond * 1e-6, status.framesPerSecond);
      glfwSetWindowTitle(window.handle(), title);
      samplesInWindow = framesInWindow = 0;
      windowStart = Clock::now();
    }
    if ((frameLimit && frames >= frameLimit) || (sppLimit && renderer.film().samplesPerPixel >= sppLimit)) break;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::fprintf(stderr, "preview: %llu frames in %.2f s (%.1f frames/s), %ux%u, %u spp, %.3f Msamples/s\n",
               (unsigned long long)frames, seconds, double(frames) / seconds, window.width(), window.height(),
               renderer.film().samplesPerPixel, double(samplesAll) / seconds * 1e-6);
  // Validation messages make the run a failure, which must not replace a good output.
  const int exitStatus = exitStatusAfterValidation(ctx, 0);
  if (exitStatus == 0 && args.save && (frameLimit || sppLimit))
    std::fprintf(stderr, "preview: %s\n", saveImages(savePath, renderer, scene, previewState(), saveVariance).c_str());
  return exitStatus;
}

}  // namespace hairvk
