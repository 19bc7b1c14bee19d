// The CPU reference renderer: one path at a time per pixel sample, the
// shared per-bounce math (shaders/render/path_shade.glsl) in float or double,
// image tiles spread over std::thread workers, one sample per pixel per pass.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "io/scene.h"
#include "math/precision.h"
#include "render/film.h"
#include "render/render_scene.h"

namespace hairvk {

struct CpuRenderOptions {
  uint32_t spp = 1;
  uint32_t seed = 1;
  // Sample index of the first pass: a resumed render continues its
  // checkpoint's samples (0 .. firstSample-1) with new ones.
  uint32_t firstSample = 0;
  // The passes the film sums beside the colour (Film::aovs).
  AovSet aovs;
  Precision precision = Precision::Float;
  unsigned threads = 0;  // 0 = one per hardware thread
  // Test hook: one of the RENDER_FAULT_* bugs of shaders/shared_math.glsl
  // (f32::RENDER_FAULT_DROP_TRT, ...) injected into the shared math for this
  // render; 0 = none. Renders with different faults must not overlap.
  uint32_t fault = 0;
  // Checked between passes: when set, the render stops with the passes done.
  const std::atomic<bool>* stop = nullptr;
  // After each pass, with the film so far; returning false stops the render
  // there (a time limit).
  std::function<bool(const Film& film, const RenderStats&)> onPass;
};

struct CpuRender {
  Film film;
  RenderStats stats;
};

CpuRender renderCpu(const RenderScene& scene, const CameraDesc& camera, const IntegratorDesc& integrator,
                    const CpuRenderOptions& options);

// Per pixel (row-major, top row first): whether the camera ray through the
// pixel's centre meets hair first (float, the renderers' own camera and
// intersection). The "hair pixels" whose error bench render --time-to-error
// reports: defined by the geometry, not by a rendered image.
std::vector<bool> pixelsSeeingHairFirst(const RenderScene& scene, const CameraDesc& camera);

}  // namespace hairvk
