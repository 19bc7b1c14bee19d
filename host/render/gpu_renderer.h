// The GPU wavefront renderer: the shared per-bounce math of the CPU
// reference (shaders/path_shade.glsl) in float, one bounce per dispatch
// round over a fixed pool of paths (shaders/render_*.comp), the hair BVH
// built on the device (buildLbvhOnGpu).
//
// Work is cut into chunks of (pixel, sample) pairs that fit the pool:
// all pixels and several whole samples when the image is small, else a
// range of pixels and one sample. A chunk runs generate, then per round
// extend -> shade -> connect over queues compacted with atomic counters and
// sized by dispatchIndirect, until a round leaves no path, then accumulate.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "render/cpu_renderer.h"
#include "render/render_scene.h"
#include "render/scene.h"
#include "vk/context.h"

namespace hairvk {

struct GpuRenderOptions {
  uint32_t spp = 1;
  uint32_t seed = 1;
  // Paths in flight; fixes the pool's memory (about 200 bytes a path),
  // whatever the resolution and spp.
  uint32_t poolSize = 1u << 18;
  // Test hook: one of the RENDER_FAULT_* bugs of shaders/shared_math.glsl
  // (f32::RENDER_FAULT_DROP_TRT, ...) compiled into the render kernels as
  // a specialization constant; 0 = none, which folds away.
  uint32_t fault = 0;
  // Checked between passes of whole samples: when set, the render stops
  // with the samples done.
  const std::atomic<bool>* stop = nullptr;
  // After each pass, with the samples per pixel done so far.
  std::function<void(uint32_t samplesDone, const RenderStats&)> onPass;
};

struct GpuRender {
  Film film;
  RenderStats stats;
  // Device time per kernel, summed over the render (empty without timestamps).
  vk::StageTimings kernelMilliseconds;
};

GpuRender renderGpu(vk::Context& ctx, const RenderScene& scene, const CameraDesc& camera,
                    const IntegratorDesc& integrator, const GpuRenderOptions& options);

}  // namespace hairvk
