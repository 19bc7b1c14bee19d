#include "geometry/trace.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "embedded_shaders.h"
#include "math/shader_math.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/kernel.h"

namespace hairvk {
namespace {

constexpr uint32_t kTraceLocalSize = 64;

TraceHit toTraceHit(const f32::CurveHit& hit) {
  return TraceHit{{hit.t, hit.segment, hit.u, hit.h}};
}

}  // namespace

std::vector<TraceHit> traceOnGpu(vk::Context& ctx, const GpuBvh& bvh, std::span<const TraceRay> rays, TraceMode mode,
                                 double* kernelMs) {
  // The nodes are a texel buffer in the MODEL_READS_TEXEL build.
  const vk::Kernel kernel(ctx, "trace_rays",
                          embeddedShader(vk::kernelVariant("trace_rays", bvh.modelArrays, bvh.modelReads)),
                          records::TRACE_BINDING_COUNT, sizeof(records::TracePushRecord),
                          {{records::TRACE_LOCAL_SIZE_ID, kTraceLocalSize},
                           {records::TRACE_ANY_HIT_ID, mode == TraceMode::AnyHit ? 1u : 0u},
                           {records::TRACE_CURVE_MODE_ID, bvh.curveMode},
                           {records::TRACE_FLATTENING_MAX_DEPTH_ID, bvh.flattening.maxDepth},
                           {records::TRACE_FLATTENING_TOLERANCE_ID, std::bit_cast<uint32_t>(bvh.flattening.tolerance)}},
                          bvh.modelArrays, traversalTexelBindings(bvh.modelReads, records::TRACE_NODES_BINDING));
  // Batches fit one storage-buffer range and one dispatch's workgroup count.
  const uint64_t byRange = ctx.limits().maxStorageBufferRange / sizeof(TraceRay);
  const uint64_t byGroups = uint64_t(ctx.limits().maxComputeWorkGroupCount[0]) * kTraceLocalSize;
  const size_t batch = size_t(std::max<uint64_t>(1, std::min<uint64_t>({byRange, byGroups, rays.size()})));
  vk::Buffer rayBuffer(ctx, "trace rays", batch * sizeof(TraceRay), vk::MemoryKind::DeviceLocal);
  vk::Buffer hitBuffer(ctx, "trace hits", batch * sizeof(TraceHit), vk::MemoryKind::DeviceLocal);

  std::vector<TraceHit> hits(rays.size());
  if (kernelMs) *kernelMs = 0;
  for (size_t begin = 0; begin < rays.size(); begin += batch) {
    const uint32_t count = uint32_t(std::min(batch, rays.size() - begin));
    rayBuffer.upload(rays.data() + begin, count * sizeof(TraceRay));
    const records::TracePushRecord push{count, bvh.nodeCount, bvh.segmentCount};
    const vk::StageTimings stages = ctx.run([&](vk::CommandList& cmd) {
      const auto bindings = vk::buffersAtBindings(records::TRACE_BINDING_COUNT,
                                                  {{records::TRACE_NODES_BINDING, &bvh.nodes},
                                                   {records::TRACE_POINT_RADIUS_BINDING, &bvh.pointRadius},
                                                   {records::TRACE_SEGMENT_FIRST_POINT_BINDING, &bvh.segmentFirstPoint},
                                                   {records::TRACE_RAYS_BINDING, &rayBuffer},
                                                   {records::TRACE_HITS_BINDING, &hitBuffer}});
      cmd.dispatch(kernel, bindings,
                   vk::pushConstants(push), vk::groupCountFor(count, kTraceLocalSize));
      cmd.timestamp("trace_rays");
    });
    if (kernelMs)
      for (const auto& stage : stages) *kernelMs += stage.second;
    hitBuffer.download(hits.data() + begin, count * sizeof(TraceHit));
  }
  return hits;
}

std::vector<TraceHit> traceOnCpu(const BvhView& view, std::span<const TraceRay> rays, TraceMode mode) {
  std::vector<TraceHit> hits(rays.size());
  parallelOverRays(rays.size(), [&](size_t i) {
    const TraceRay& r = rays[i];
    f32::CurveRay ray;
    ray.origin = r.origin;
    ray.dir = r.dir;
    hits[i] = toTraceHit(f32::bvhTraverse(view, ray, r.tMin, r.tMax, r.ignoreSegment, mode == TraceMode::AnyHit));
  });
  return hits;
}

glm::vec3 framingEye(glm::vec3 sphereCentre, float sphereRadius, float verticalFovDegrees) {
  // The distance at which the sphere touches the top and bottom of the view.
  const float distance = sphereRadius / std::sin(glm::radians(verticalFovDegrees) * 0.5f);
  return sphereCentre - glm::vec3(0.0f, distance, 0.0f);
}

std::vector<TraceRay> cameraRays(glm::vec3 sphereCentre, float sphereRadius, uint32_t width, uint32_t height,
                                 float verticalFovDegrees) {
  const glm::vec3 eye = framingEye(sphereCentre, sphereRadius, verticalFovDegrees);
  const f32::PinholeCamera camera = f32::pinholeCameraLookAt(
      eye, sphereCentre, glm::vec3(0.0f, 0.0f, 1.0f), glm::radians(verticalFovDegrees), float(width) / float(height));
  std::vector<TraceRay> rays(size_t(width) * height);
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      const glm::vec2 film((float(x) + 0.5f) / float(width), (float(y) + 0.5f) / float(height));
      TraceRay& ray = rays[size_t(y) * width + x];
      ray.origin = eye;
      ray.dir = f32::pinholeCameraRay(camera, film);
    }
  }
  return rays;
}

std::vector<TraceRay> randomBounceRays(std::span<const TraceRay> rays, std::span<const TraceHit> hits, uint32_t seed) {
  std::vector<TraceRay> bounces;
  for (size_t i = 0; i < rays.size(); ++i) {
    if (!hits[i].hit()) continue;
    const glm::vec4 u(f32::uniform4(glm::uvec4(uint32_t(i), seed, 0x626f756eu, 0u)));
    TraceRay bounce;
    bounce.origin = rays[i].origin + hits[i].t * rays[i].dir;
    bounce.dir = f32::sampleUniformSphere(glm::vec2(u));
    bounce.ignoreSegment = hits[i].segment;
    bounces.push_back(bounce);
  }
  return bounces;
}

BoundingSphere boundingSphere(const HairCurves& curves) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec4& p : curves.pointRadius) {
    lo = glm::min(lo, glm::vec3(p) - p.w);
    hi = glm::max(hi, glm::vec3(p) + p.w);
  }
  return BoundingSphere{0.5f * (lo + hi), 0.5f * glm::length(hi - lo)};
}

}  // namespace hairvk
