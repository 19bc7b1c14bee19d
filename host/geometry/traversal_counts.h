// How much work the BVH traversal does per ray: the shared traversal
// (shaders/geometry/bvh_traverse.glsl) run on the CPU in float over accessors that
// count, the same tree and rays as the device traces. The profile behind
// docs/performance.md ("where the traversal's time goes").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "geometry/lbvh.h"
#include "geometry/trace.h"

namespace hairvk {

struct TraversalCounts {
  uint32_t nodes = 0;       // wide nodes visited: the traversal loop's iterations
  uint32_t primitives = 0;  // segment or curve records read: leaf tests, and a continuing ray's neighbours
};

std::vector<TraversalCounts> countTraversal(const BvhView& view, std::span<const TraceRay> rays, TraceMode mode);

struct TraversalProfile {
  double nodesPerRay = 0;
  double primitivesPerRay = 0;
  // Rays traced in lock step by groups of laneCount consecutive rays (a
  // SIMD group; lavapipe's are 8 lanes): the share of the group's node-loop
  // iterations in which a lane has a node to visit, sum(nodes) / (laneCount
  // x the group's most), over all groups. A lane that finishes early idles
  // until the slowest ray of its group is done.
  double laneUtilization = 0;
};

TraversalProfile traversalProfile(std::span<const TraversalCounts> counts, uint32_t laneCount);

}  // namespace hairvk
