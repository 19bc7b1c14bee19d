// The GPU wavefront renderer: the shared per-bounce math of the CPU
// reference (shaders/render/path_shade.glsl) in float, one bounce per dispatch
// round over a fixed pool of paths (shaders/render_*.comp), the hair BVH
// built on the device (buildLbvhOnGpu).
//
// Work is cut into chunks of (pixel, sample) pairs that fit the pool:
// all pixels and several whole samples when the image is small, else a
// range of pixels and one sample (for the preview's advance, a range of
// the coarse-to-fine order of shaders/pass_order.glsl, which spreads it over
// the image). A chunk runs generate, then per round
// extend -> shade -> connect over queues compacted with atomic counters and
// sized by dispatchIndirect, until a round leaves no path, then accumulate.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "render/film.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "vk/context.h"
#include "vk/kernel.h"
#include "vk/memory_plan.h"

namespace hairvk {

struct GpuRendererSettings {
  uint32_t seed = 1;
  // Sample index of the film's first sample: a resumed render continues its
  // checkpoint's samples (0 .. firstSample-1) with new ones.
  uint32_t firstSample = 0;
  // Paths in flight; fixes the pool's memory (about 200 bytes a path),
  // whatever the resolution and spp.
  uint32_t poolSize = 1u << 18;
  // Test hook: one of the RENDER_FAULT_* bugs of shaders/shared_math.glsl
  // (f32::RENDER_FAULT_DROP_TRT, ...) compiled into the render kernels as
  // a specialization constant; 0 = none, which folds away.
  uint32_t fault = 0;
  // Kernels specialised to what the scene holds (primitive kinds, the one
  // material or light type, tilt, absorption); false runs the general
  // kernels, which handle any scene (for the tests and the benchmark).
  bool specialize = true;
  // The passes the film sums beside the colour (Film::aovs). Only with
  // first-hit AOVs (AovSet::needsPrimaryHit) do the kernels do that work
  // and the renderer hold its buffers (a specialization constant).
  AovSet aovs;
  // How the kernels reach the model arrays (shaders/kernels/model_arrays.glsl);
  // empty: as the model needs (lbvhModelArrays). Tests compare the two.
  std::optional<vk::ModelArrays> modelArrays;
  // How the extension and shadow kernels read the BVH's nodes; empty: as
  // the device suits (lbvhModelReads). Tests compare the two.
  std::optional<vk::ModelReads> modelReads;
};

// A scene held on the device (BVH, records, kernels, path pool) rendering
// into a film on the host. Batch renders add whole samples (addSamples);
// the interactive preview advances by bounded steps (advance) and restarts
// whenever the camera or the shading changes.
class GpuRenderer {
 public:
  GpuRenderer(vk::Context& ctx, const RenderScene& scene, const CameraDesc& camera, const IntegratorDesc& integrator,
              const GpuRendererSettings& settings = {});
  ~GpuRenderer();
  GpuRenderer(const GpuRenderer&) = delete;
  GpuRenderer& operator=(const GpuRenderer&) = delete;

  // Each of these restarts the film at 0 samples.
  void setCamera(const CameraDesc& camera);  // the resolution may change
  // Replaces the shading records (materials, lights, spheres, hair
  // absorption, the environment map), which must be for the geometry the
  // renderer was made with (buildRenderShading on it); throws
  // std::invalid_argument when the hair's segment count differs. The
  // geometry on the device (BVH, curves, triangles) stays as it is.
  void updateShading(const RenderShading& shading);
  void restart();

  // Adds `samples` samples to every pixel. When it throws, the film holds
  // the whole samples (passes) finished before the failure.
  void addSamples(uint32_t samples);
  // Traces the next chunk of the current pass, then more while fewer than
  // `pathBudget` paths were traced; a pass is one sample of every pixel.
  void advance(uint64_t pathBudget);

  // Passes completed in samplesPerPixel; passPixelsDone() pixels, spread
  // over the image (shaders/pass_order.glsl), also hold the sample of the
  // pass in progress: pixelSamples says which.
  const Film& film() const;
  // The film moved out, for the renderer's last use (renderGpu's result):
  // a copy held a second film beside the renderer's (found by the host
  // memory plan's measured-peak test: 95.5 MiB at 1024 x 1024 against 91.5
  // planned). The renderer is left with an empty film.
  Film takeFilm();
  uint32_t passPixelsDone() const;
  uint32_t pixelSamples(size_t pixel) const;
  // Per pixel, the mean of the samples it holds (0 for none).
  RgbImage meanImage() const;

  const RenderStats& stats() const;
  // Device time per kernel since the last restart (empty without timestamps).
  const vk::StageTimings& kernelMilliseconds() const;
  // The longest single dispatch since the last restart (0 without
  // timestamps). A dispatch covers at most one chunk, the pool's paths, so
  // the pool size bounds it (real GPUs reset work that runs too long).
  double longestDispatchMs() const;
  // The most paths one chunk, so one dispatch, has covered since the last
  // restart: at most the pool, however large the frame and spp.
  uint32_t largestChunkPaths() const;
  // Samples of every pixel one chunk holds: several when the whole image
  // fits the pool, else 1 (the image takes several chunks per sample).
  uint32_t samplesPerChunk() const;
  // The most device memory its buffers take at once, by its plan
  // (gpuRendererMemoryPlan) made exact by the built BVH's wide-node count.
  uint64_t plannedPeakDeviceBytes() const;
  // How its kernels read the model arrays and the BVH's nodes.
  vk::ModelArrays modelArrays() const;
  vk::ModelReads modelReads() const;
  // The tree its kernels traverse, downloaded: RenderGeometry::hostBvh,
  // the CPU renderer's, byte for byte.
  Bvh downloadBvh() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

struct GpuRenderOptions {
  uint32_t spp = 1;
  GpuRendererSettings settings;
  // Checked between passes of whole samples: when set, the render stops
  // with the samples done.
  const std::atomic<bool>* stop = nullptr;
  // After each pass, with the film so far; returning false stops the render
  // there (a time limit).
  std::function<bool(const Film& film, const RenderStats&)> onPass;
};

struct GpuRender {
  Film film;
  RenderStats stats;
  // Device time per kernel, summed over the render (empty without timestamps).
  vk::StageTimings kernelMilliseconds;
  // The most device memory held at once during the render (BVH build,
  // scene, pool, staging), from the context's buffer accounting.
  uint64_t peakDeviceBytes = 0;
  uint64_t plannedPeakDeviceBytes = 0;  // as GpuRenderer::plannedPeakDeviceBytes
  double longestDispatchMs = 0;  // as GpuRenderer::longestDispatchMs
  uint32_t largestChunkPaths = 0;  // as GpuRenderer::largestChunkPaths
  vk::ModelArrays modelArrays = vk::ModelArrays::Bound;  // as GpuRenderer::modelArrays
  vk::ModelReads modelReads = vk::ModelReads::Storage;   // as GpuRenderer::modelReads
};

// The device buffers a GpuRenderer makes for `scene`, by the phases in which
// they are alive together: building the BVH (the BVH and the build's
// scratch, lbvhBuildBuffers), then rendering (the BVH, the scene's records,
// the path pool). The sizes are those the renderer allocates with, and it
// checks them against the device (vk::checkMemoryPlan) before allocating
// any. Made before the BVH is built, it counts the most references (split
// references: kSplitLeafPieces a segment) and wide nodes the build could make
// (lbvhBuildBuffers), an upper bound; `limits` decide whether the model
// arrays are planned by address (lbvhModelArrays; the build itself chooses
// them for the references it counts). Not in it: the staging
// buffers of uploads and downloads, which only devices whose device-local
// memory is not mappable use, one at a time.
// The host memory the GPU renderer's downloads take at most, for the host
// memory plan: addSamples holds a whole pass of chunk sums (the sums and
// squared deviations, and with first-hit AOVs their sums, 16 bytes each a
// pixel) before the film takes it, a device whose memory the host cannot
// map downloads each chunk's buffer through a host staging buffer of its
// size, one at a time; and a byte a pixel marks the pass in progress.
uint64_t gpuRendererDownloadHostBytes(uint64_t pixels, AovSet aovs, uint32_t poolSize);

std::vector<vk::MemoryPhase> gpuRendererMemoryPlan(const RenderScene& scene, const IntegratorDesc& integrator,
                                                   const GpuRendererSettings& settings,
                                                   const vk::MemoryLimits& limits);

// A Vulkan failure (device lost, out of memory, ...) that ended renderGpu
// after the renderer was made: the error's message, and the render of the
// passes finished before it (0 samples per pixel when none had).
struct GpuRenderFailure : vk::VulkanError {
  GpuRenderFailure(const vk::VulkanError& cause, GpuRender finishedPasses)
      : vk::VulkanError(cause), finished(std::move(finishedPasses)) {}
  GpuRender finished;
};

// Throws GpuRenderFailure when a pass fails, vk::VulkanError when the
// renderer cannot be made.
GpuRender renderGpu(vk::Context& ctx, const RenderScene& scene, const CameraDesc& camera,
                    const IntegratorDesc& integrator, const GpuRenderOptions& options);

// Seconds `renderer` takes to add `samples` samples, after one warm-up
// sample (lavapipe finishes compiling a pipeline at its first dispatch)
// and a restart: the sampling cost alone, for comparing settings. Leaves
// the film with `samples` samples.
double timeSampling(GpuRenderer& renderer, uint32_t samples);

}  // namespace hairvk
