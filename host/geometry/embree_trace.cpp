#include "geometry/embree_trace.h"

#include <chrono>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>

namespace hairvk {
namespace {

// Continuing rays carry their ignored segment in RTCRay::id (free for the
// application), so the filter needs no data beyond the ray.
void dropContinuingRaySelfHits(const RTCFilterFunctionNArguments* args) {
  RTCRayN* ray = args->ray;
  RTCHitN* hit = args->hit;
  const unsigned n = args->N;
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] == 0) continue;
    const float alongRay = RTCHitN_Ng_x(hit, n, i) * RTCRayN_dir_x(ray, n, i) +
                           RTCHitN_Ng_y(hit, n, i) * RTCRayN_dir_y(ray, n, i) +
                           RTCHitN_Ng_z(hit, n, i) * RTCRayN_dir_z(ray, n, i);
    if (RTCHitN_primID(hit, n, i) == RTCRayN_id(ray, n, i) || alongRay > 0.0f) args->valid[i] = 0;
  }
}

void throwOnEmbreeError(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree: ") + what + " failed (RTCError " + std::to_string(int(error)) + ")");
}

}  // namespace

EmbreeCurves::EmbreeCurves(const HairCurves& curves) : device_(rtcNewDevice(nullptr)), scene_(nullptr) {
  if (!device_) throw std::runtime_error("Embree: rtcNewDevice failed");
  const bool linear = curves.mode == CurveMode::Linear;
  RTCGeometry geometry =
      rtcNewGeometry(device_, linear ? RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE : RTC_GEOMETRY_TYPE_ROUND_BEZIER_CURVE);
  auto* points = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                             4 * sizeof(float), curves.pointRadius.size()));
  auto* firstPoints = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(uint32_t), curves.segmentCount()));
  throwOnEmbreeError(device_, "allocating the curve buffers");
  std::memcpy(points, curves.pointRadius.data(), curves.pointRadius.size() * sizeof(glm::vec4));
  // Linear: segment i runs from its first strand point; cubic: its 4 control
  // points start at 4 i (HairCurves).
  for (size_t i = 0; i < curves.segmentCount(); ++i)
    firstPoints[i] = linear ? curves.segmentFirstPoint[i] : uint32_t(4 * i);
  rtcCommitGeometry(geometry);

  const auto start = std::chrono::steady_clock::now();
  scene_ = rtcNewScene(device_);
  // The filter runs per ray from its context, so camera rays run none.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  throwOnEmbreeError(device_, "building the scene");
}

EmbreeCurves::~EmbreeCurves() {
  if (scene_) rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

std::vector<TraceHit> EmbreeCurves::trace(std::span<const TraceRay> rays) const {
  std::vector<TraceHit> hits(rays.size());
  parallelOverRays(rays.size(), [&](size_t i) {
    const TraceRay& r = rays[i];
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    if (r.ignoreSegment != kNoSegment) context.filter = dropContinuingRaySelfHits;
    RTCRayHit rayHit{};
    rayHit.ray.org_x = r.origin.x;
    rayHit.ray.org_y = r.origin.y;
    rayHit.ray.org_z = r.origin.z;
    rayHit.ray.tnear = r.tMin;
    rayHit.ray.dir_x = r.dir.x;
    rayHit.ray.dir_y = r.dir.y;
    rayHit.ray.dir_z = r.dir.z;
    rayHit.ray.tfar = r.tMax;
    rayHit.ray.mask = 0xFFFFFFFFu;
    rayHit.ray.id = r.ignoreSegment;
    rayHit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &rayHit);
    hits[i] = rayHit.hit.geomID == RTC_INVALID_GEOMETRY_ID
                  ? TraceHit{{std::numeric_limits<float>::max(), kNoSegment, 0.0f, 0.0f}}
                  : TraceHit{{rayHit.ray.tfar, rayHit.hit.primID, rayHit.hit.u, 0.0f}};
  });
  return hits;
}

}  // namespace hairvk
