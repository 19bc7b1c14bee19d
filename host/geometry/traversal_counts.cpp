#include "geometry/traversal_counts.h"

#include <algorithm>

// The traversal once more, in its own namespace, with counting accessors;
// hairvk::f32 and ::f64 (shader_math.h, included above) count nothing.
namespace hairvk::counted {

thread_local TraversalCounts* rayCounts = nullptr;  // the ray this thread traces
inline void countNodeVisit() { ++rayCounts->nodes; }
inline void countPrimitiveRead() { ++rayCounts->primitives; }

#define HAIRVK_COUNTING_TRAVERSAL
HAIRVK_GLSL_TYPES(float)
#include "shared_math.glsl"
#include "shared_geometry.glsl"
#include "math/geometry_access.h"
#undef HAIRVK_COUNTING_TRAVERSAL

}  // namespace hairvk::counted

namespace hairvk {

std::vector<TraversalCounts> countTraversal(const BvhView& view, std::span<const TraceRay> rays, TraceMode mode) {
  std::vector<TraversalCounts> counts(rays.size());
  parallelOverRays(rays.size(), [&](size_t i) {
    counted::rayCounts = &counts[i];
    counted::CurveRay ray;
    ray.origin = rays[i].origin;
    ray.dir = rays[i].dir;
    counted::bvhTraverse(view, ray, rays[i].tMin, rays[i].tMax, rays[i].ignoreSegment, mode == TraceMode::AnyHit);
    counted::rayCounts = nullptr;
  });
  return counts;
}

TraversalProfile traversalProfile(std::span<const TraversalCounts> counts, uint32_t laneCount) {
  TraversalProfile profile;
  if (counts.empty() || laneCount == 0) return profile;
  uint64_t nodes = 0, primitives = 0, lockStepIterations = 0;
  for (size_t first = 0; first < counts.size(); first += laneCount) {
    const size_t end = std::min(counts.size(), first + laneCount);
    uint32_t most = 0;
    for (size_t i = first; i < end; ++i) {
      nodes += counts[i].nodes;
      primitives += counts[i].primitives;
      most = std::max(most, counts[i].nodes);
    }
    lockStepIterations += uint64_t(most) * laneCount;
  }
  profile.nodesPerRay = double(nodes) / double(counts.size());
  profile.primitivesPerRay = double(primitives) / double(counts.size());
  profile.laneUtilization = lockStepIterations ? double(nodes) / double(lockStepIterations) : 1.0;
  return profile;
}

}  // namespace hairvk
