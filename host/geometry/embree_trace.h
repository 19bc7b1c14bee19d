// Embree 3 over the same curves and rays as host/geometry/trace.h: the
// yardstick `hairvk bench trace` measures itself against (an optional
// benchmark dependency, CMake option HAIRVK_BENCH_EMBREE; the renderer
// never uses it). Linear curves become RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE
// on the strand points, cubic ones RTC_GEOMETRY_TYPE_ROUND_BEZIER_CURVE on
// the Bezier control points HairCurves already holds, so both trace the
// same centre lines and radii.
#pragma once

#include <span>
#include <vector>

#include "geometry/cubic_curves.h"
#include "geometry/trace.h"

struct RTCDeviceTy;
struct RTCSceneTy;

namespace hairvk {

class EmbreeCurves {
 public:
  // Builds Embree's BVH (rtcCommitScene, all hardware threads).
  explicit EmbreeCurves(const HairCurves& curves);
  ~EmbreeCurves();
  EmbreeCurves(const EmbreeCurves&) = delete;
  EmbreeCurves& operator=(const EmbreeCurves&) = delete;

  double buildSeconds() const { return buildSeconds_; }

  // Closest hits by rtcIntersect1 on all hardware threads (parallelOverRays,
  // as traceOnCpu). A ray with an ignoreSegment is a continuing ray: a
  // filter in its context drops hits on that segment and every exit (a
  // geometric normal along the ray), Embree's nearest to this renderer's
  // "entries only, from where the ray leaves its fibre" (bvh_traverse.glsl).
  // TraceHit::h is 0: Embree reports no offset across the fibre.
  std::vector<TraceHit> trace(std::span<const TraceRay> rays) const;

 private:
  RTCDeviceTy* device_;
  RTCSceneTy* scene_;
  double buildSeconds_;
};

}  // namespace hairvk
