// The traversal profile (host/geometry/traversal_counts.h): counts per ray
// on trees whose work is known, and the lane utilisation of lock-step groups.
#include <gtest/gtest.h>

#include <vector>

#include "geometry/cubic_curves.h"
#include "geometry/generators.h"
#include "geometry/lbvh.h"
#include "geometry/traversal_counts.h"
#include "geometry_test_models.h"

namespace hairvk {
namespace {

// One strand of one segment along x: a single wide node whose one leaf is
// that segment.
HairModel oneSegment() {
  HairModel model;
  model.strandFirstPoint = {0, 2};
  model.points = {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0)};
  model.radii = {0.1f, 0.1f};
  return model;
}

TraceRay rayFrom(glm::vec3 origin, glm::vec3 dir) {
  TraceRay ray;
  ray.origin = origin;
  ray.dir = dir;
  return ray;
}

TEST(TraversalCounts, OneSegmentTreeReadsTheRootOnceAndTheSegmentWhenEntered) {
  const HairCurves curves = makeHairCurves(oneSegment(), CurveMode::Linear);
  const Bvh bvh = buildLbvh(curveView(curves));
  ASSERT_EQ(bvh.nodes.size(), 1u);
  const BvhView view = makeBvhView(bvh, curveView(curves));
  const std::vector<TraceRay> rays = {rayFrom({0.5f, -2, 0}, {0, 1, 0}),   // through the segment
                                      rayFrom({0.5f, -2, 5}, {0, 1, 0})};  // far above its box
  const std::vector<TraversalCounts> counts = countTraversal(view, rays, TraceMode::ClosestHit);
  EXPECT_EQ(counts[0].nodes, 1u);
  EXPECT_EQ(counts[0].primitives, 1u);
  EXPECT_EQ(counts[1].nodes, 1u);
  EXPECT_EQ(counts[1].primitives, 0u);
}

// Camera rays through a generated fur ball (16,000 segments): every ray
// visits the root; rays that reach hair read at least one segment; the
// any-hit traversal (shadow rays) does no more work than the closest hit.
TEST(TraversalCounts, AnyHitDoesNoMoreWorkThanClosestHit) {
  const HairCurves curves = makeHairCurves(generateFurBall(test::testModelParams(2000, 9)), CurveMode::Linear);
  const Bvh bvh = buildLbvh(curveView(curves));
  const BvhView view = makeBvhView(bvh, curveView(curves));
  const BoundingSphere sphere = boundingSphere(curves);
  const std::vector<TraceRay> rays = cameraRays(sphere.centre, sphere.radius, 64, 64, 30.0f);
  const std::vector<TraversalCounts> closest = countTraversal(view, rays, TraceMode::ClosestHit);
  const std::vector<TraversalCounts> any = countTraversal(view, rays, TraceMode::AnyHit);
  const std::vector<TraceHit> hits = traceOnCpu(view, rays, TraceMode::ClosestHit);
  size_t hitCount = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    EXPECT_GE(closest[i].nodes, 1u) << i;
    EXPECT_LE(any[i].nodes, closest[i].nodes) << i;
    if (hits[i].hit()) {
      ++hitCount;
      EXPECT_GE(closest[i].primitives, 1u) << i;
    }
  }
  EXPECT_GT(hitCount, rays.size() / 10);
  const TraversalProfile profile = traversalProfile(closest, 8);
  EXPECT_GT(profile.nodesPerRay, 1.0);
  EXPECT_GT(profile.laneUtilization, 0.0);
  EXPECT_LE(profile.laneUtilization, 1.0);
}

TEST(TraversalCounts, LaneUtilizationIsTheShareOfLockStepIterationsWithWork) {
  const auto nodes = [](std::vector<uint32_t> perRay) {
    std::vector<TraversalCounts> counts;
    for (uint32_t n : perRay) counts.push_back({n, 0});
    return counts;
  };
  EXPECT_DOUBLE_EQ(traversalProfile(nodes({3, 3, 3, 3}), 4).laneUtilization, 1.0);
  EXPECT_DOUBLE_EQ(traversalProfile(nodes({8, 0, 0, 0}), 4).laneUtilization, 0.25);
  // Two groups: {4, 2} runs 4 iterations on 2 lanes, {1, 1} one.
  EXPECT_DOUBLE_EQ(traversalProfile(nodes({4, 2, 1, 1}), 2).laneUtilization, 8.0 / 10.0);
  // A short last group idles its missing lanes, as a dispatch's tail does.
  EXPECT_DOUBLE_EQ(traversalProfile(nodes({2, 2, 2}), 2).laneUtilization, 6.0 / 8.0);
  EXPECT_DOUBLE_EQ(traversalProfile(nodes({2, 2, 2}), 2).nodesPerRay, 2.0);
}

}  // namespace
}  // namespace hairvk
