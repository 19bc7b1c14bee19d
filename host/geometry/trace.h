// Ray traversal of a hair BVH on a Vulkan device (shaders/kernels/trace_rays.comp)
// and, for reference, on the CPU over all threads; both run the shared
// bvhTraverse (shaders/geometry/bvh_traverse.glsl) in float, over linear segments or
// cubic curves as the BVH's curve mode says (GpuBvh::curveMode and
// ::flattening on the device, the BvhView's fields on the CPU).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

#include "math/glsl_prelude.h"

#include "geometry/gpu_lbvh.h"
#include "geometry/lbvh.h"
#include "vk/context.h"

namespace hairvk {

inline constexpr uint32_t kNoSegment = 0xFFFFFFFFu;  // CURVE_NO_SEGMENT

// The trace kernel's records (shaders/kernels/trace_kernel_records.glsl),
// compiled as C++.
namespace records {
using namespace ::hairvk::glsl;
#include "kernels/trace_kernel_records.glsl"
}  // namespace records

// A ray as the trace kernel reads it: by default the whole line ahead of
// its origin, leaving no segment.
struct TraceRay : records::TraceRayRecord {
  TraceRay() : TraceRayRecord{glm::vec3(0.0f), 0.0f, glm::vec3(0.0f), std::numeric_limits<float>::max(), kNoSegment, {}} {}
};
static_assert(sizeof(TraceRay) == 48 && offsetof(TraceRay, dir) == 16 && offsetof(TraceRay, ignoreSegment) == 32,
              "TraceRay must be the std430 TraceRayRecord");

// A hit as the trace kernel writes it; segment = kNoSegment (and t =
// FLT_MAX) for a miss.
struct TraceHit : records::TraceHitRecord {
  bool hit() const { return segment != kNoSegment; }
};
static_assert(sizeof(TraceHit) == 16, "TraceHit must be the std430 TraceHitRecord");

enum class TraceMode {
  ClosestHit,
  AnyHit,  // the first hit found, not necessarily the closest (shadow rays)
};

// Traces in batches that fit maxStorageBufferRange and one dispatch;
// `kernelMs` (when given) gets the summed device time of the dispatches.
std::vector<TraceHit> traceOnGpu(vk::Context& ctx, const GpuBvh& bvh, std::span<const TraceRay> rays,
                                 TraceMode mode, double* kernelMs = nullptr);

std::vector<TraceHit> traceOnCpu(const BvhView& view, std::span<const TraceRay> rays, TraceMode mode);

// traceRay(i) for i in [0, count) on one thread per hardware thread, in
// interleaved chunks so that costly regions of an image are shared out:
// how traceOnCpu and the Embree comparison (embree_trace.h) spread rays.
template <class TraceOneRay>
void parallelOverRays(size_t count, TraceOneRay traceRay) {
  const size_t threads = std::max(1u, std::thread::hardware_concurrency());
  constexpr size_t kChunk = 256;
  std::vector<std::thread> workers;
  for (size_t worker = 0; worker < threads; ++worker) {
    workers.emplace_back([&, worker] {
      for (size_t begin = worker * kChunk; begin < count; begin += threads * kChunk)
        for (size_t i = begin; i < std::min(begin + kChunk, count); ++i) traceRay(i);
    });
  }
  for (std::thread& w : workers) w.join();
}

// Where a pinhole camera looking along +y at a sphere's centre stands so
// that the sphere just fills its vertical field of view: centre -
// (0, radius / sin(fov / 2), 0). cameraRays' eye; the benchmark scenes
// (scenes/bench/) put their eye here.
glm::vec3 framingEye(glm::vec3 sphereCentre, float sphereRadius, float verticalFovDegrees);

// A pinhole camera's primary rays, row-major from the top left: looking
// along +y from framingEye at the centre of a sphere, z up.
std::vector<TraceRay> cameraRays(glm::vec3 sphereCentre, float sphereRadius, uint32_t width, uint32_t height,
                                 float verticalFovDegrees);

// Rays leaving each hit of `rays` in a direction uniform on the sphere
// (counter-based, from `seed` and the ray's index), from the hit point,
// ignoring the hit segment: one random bounce. Misses give no ray.
std::vector<TraceRay> randomBounceRays(std::span<const TraceRay> rays, std::span<const TraceHit> hits, uint32_t seed);

// A bounding sphere of the curves' solids (centre of the box of their
// points or control points, widened by each one's radius).
struct BoundingSphere {
  glm::vec3 centre;
  float radius;
};
BoundingSphere boundingSphere(const HairCurves& curves);

}  // namespace hairvk
