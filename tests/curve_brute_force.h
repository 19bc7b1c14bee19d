// Brute-force ray casting over every segment or cubic curve of a curve view
// (host/geometry/lbvh.h BvhView without nodes), the reference the BVH
// traversal tests compare against. Each primitive is culled by a bounding
// sphere computed here, independently of the BVH's boxes and slab test:
// linear segments around their middle, cubic curves around the middle of
// their control points' box (which holds the curve), reaching its corners,
// both widened by the largest radius. The leaf tests are the shared
// intersectors themselves (intersectCurveSegment, intersectCubicCurve with
// the view's flattening), so a BVH hit and a brute-force hit of the same
// primitive are the same float computation.
#pragma once

#include <algorithm>
#include <vector>

#include <glm/glm.hpp>

#include "math/shader_math.h"

namespace hairvk::test {

class CurveBruteForce {
 public:
  explicit CurveBruteForce(const BvhView& curves) : curves_(curves), flattening_(f32::bvhCubicFlattening(curves)) {
    for (uint32_t i = 0; i < curves.segmentCount; ++i) {
      if (cubic()) {
        const f32::CubicCurve curve = f32::bvhCubicCurveAt(curves, i);
        glm::vec3 lo(curve.control[0]), hi(curve.control[0]);
        for (const glm::vec4& c : curve.control) {
          lo = glm::min(lo, glm::vec3(c));
          hi = glm::max(hi, glm::vec3(c));
        }
        centre_.push_back(0.5f * (lo + hi));
        reach_.push_back(0.5f * glm::length(hi - lo) + f32::cubicMaxRadius(curve));
      } else {
        const f32::CurveSegment s = f32::bvhSegmentAt(curves, i);
        centre_.push_back(0.5f * (s.p0 + s.p1));
        reach_.push_back(0.5f * glm::length(s.p1 - s.p0) + std::max(s.r0, s.r1));
      }
    }
  }

  // Closest entry with tMin < t < tMax over all primitives.
  f32::CurveHit closest(const f32::CurveRay& ray, float tMin, float tMax) const {
    f32::CurveHit best = f32::curveMiss();
    for (uint32_t i = 0; i < curves_.segmentCount; ++i) {
      const glm::vec3 toCentre = centre_[i] - ray.origin;
      const float along = glm::dot(toCentre, ray.dir);
      const float miss2 = glm::dot(toCentre, toCentre) - along * along;
      if (along < -reach_[i] || miss2 > 1.0001f * reach_[i] * reach_[i] + 1e-12f) continue;
      const f32::CurveHit hit = intersect(i, ray, tMin, std::min(best.t, tMax));
      if (hit.hit) best = hit;
    }
    return best;
  }

  // Whether the ray enters primitive i with tMin < t < tMax.
  bool hits(const f32::CurveRay& ray, uint32_t i, float tMin, float tMax) const {
    return intersect(i, ray, tMin, tMax).hit;
  }

 private:
  bool cubic() const { return curves_.curveMode == f32::BVH_CURVE_CUBIC; }

  f32::CurveHit intersect(uint32_t i, const f32::CurveRay& ray, float tMin, float tMax) const {
    if (cubic()) return f32::intersectCubicCurve(f32::bvhCubicCurveAt(curves_, i), i, ray, tMin, tMax, flattening_);
    return f32::intersectCurveSegment(f32::bvhSegmentAt(curves_, i), i, ray, tMin, tMax);
  }

  BvhView curves_;
  f32::CubicFlattening flattening_;
  std::vector<glm::vec3> centre_;
  std::vector<float> reach_;
};

}  // namespace hairvk::test
