// BVH traversal: closest hit and any hit over round linear segments (shared
// GLSL/C++ math, see docs/conventions.md).
//
// Buffer access goes through accessors the includer defines (the same
// pattern as bvh_build.glsl):
//   before including: struct BvhView { uint nodeCount; ... };
//   after including:  BvhNode bvhNodeAt(BvhView view, uint nodeIndex);
//                     CurveSegment bvhSegmentAt(BvhView view, uint segmentIndex);
//                     uint bvhStrandNeighbour(BvhView view, uint segmentIndex, int step);
// bvhStrandNeighbour gives the segment `step` (+1 or -1) along the same
// strand, or CURVE_NO_SEGMENT past the strand's ends.
//
// Stack. Depth-first with an explicit stack of BVH_STACK_SIZE entries: the
// nearer internal child is visited next, the farther is pushed. A Karras
// tree is at most MORTON_KEY_BITS + 32 = 62 internal levels deep (each level
// lengthens the extended-key common prefix), so the stack cannot overflow
// for trees built by the LBVH; were it full anyway, the farther child would
// be dropped (hits in it missed). The checker in host/geometry/lbvh.cpp
// verifies the depth.
//
// Continuing rays: pass the segment the ray leaves as ignoreSegment. Hits
// then start where the ray leaves the strand's solid around its origin: the
// exit from that segment, extended through neighbouring segments of the
// strand while their spans overlap. So neither the fibre's far side nor the
// inner surfaces where its segments overlap (joints; a ray running along
// the inside of the fibre) are hit again. The walk stops at the first
// neighbour the ray does not overlap; a hairpin bend that brings a segment
// back across the ray beyond that can still be hit from inside.

const uint BVH_STACK_SIZE = 64u;

SHARED_FN BvhNode bvhNodeAt(BvhView view, uint nodeIndex);
SHARED_FN CurveSegment bvhSegmentAt(BvhView view, uint segmentIndex);
SHARED_FN uint bvhStrandNeighbour(BvhView view, uint segmentIndex, int step);

// 1/dir with zero components mapped to a finite huge value, so that slab
// products are never 0 * inf.
SHARED_FN Real3 rayInverseDir(Real3 dir) {
  return Real3(dir.x != Real(0) ? Real(1) / dir.x : REAL_MAX,
               dir.y != Real(0) ? Real(1) / dir.y : REAL_MAX,
               dir.z != Real(0) ? Real(1) / dir.z : REAL_MAX);
}

struct BoxEntry {
  bool hit;
  Real t;
};

// Slab test over [tMin, tMax]. The far distance is scaled by 1 + 8 epsilon,
// more than Ize's (2013) 1 + 2 gamma(3), so rounding never culls a box the
// ray touches.
SHARED_FN BoxEntry rayBoxEntry(Aabb box, Real3 origin, Real3 invDir, Real tMin, Real tMax) {
  Real3 t0 = (box.lo - origin) * invDir;
  Real3 t1 = (box.hi - origin) * invDir;
  Real3 tNear = min(t0, t1);
  Real3 tFar = max(t0, t1);
  Real enter = max(max(tNear.x, tNear.y), max(tNear.z, tMin));
  Real leave = min(min(tFar.x, tFar.y), min(tFar.z, tMax)) * (Real(1) + Real(8) * REAL_EPSILON);
  BoxEntry entry;
  entry.hit = enter <= leave;
  entry.t = enter;
  return entry;
}

// Where a ray starting on or in segment `start` leaves its strand (see
// "Continuing rays"); tMin if it is not inside the segment at all.
SHARED_FN Real bvhStrandExit(BvhView view, CurveRay ray, Real tMin, uint start) {
  CurveSpan own = curveSegmentSpan(bvhSegmentAt(view, start), ray);
  if (!own.valid) {
    return tMin;
  }
  Real tExit = max(tMin, own.tExit);
  for (int step = -1; step <= 1; step += 2) {
    uint segment = bvhStrandNeighbour(view, start, step);
    while (segment != CURVE_NO_SEGMENT) {
      CurveSpan span = curveSegmentSpan(bvhSegmentAt(view, segment), ray);
      if (!span.valid || span.tEnter > tExit) {
        break;
      }
      tExit = max(tExit, span.tExit);
      segment = bvhStrandNeighbour(view, segment, step);
    }
  }
  return tExit;
}

SHARED_FN CurveHit bvhTraverse(BvhView view, CurveRay ray, Real tMin, Real tMax, uint ignoreSegment, bool anyHit) {
  CurveHit best = curveMiss();
  if (view.nodeCount == 0u) {
    return best;
  }
  Real tStart = ignoreSegment != CURVE_NO_SEGMENT ? bvhStrandExit(view, ray, tMin, ignoreSegment) : tMin;
  Real tEnd = tMax;
  Real3 invDir = rayInverseDir(ray.dir);
  uint stackNode[BVH_STACK_SIZE];
  Real stackEntry[BVH_STACK_SIZE];
  uint stackSize = 0u;
  uint node = 0u;
  bool done = false;
  while (!done) {
    BvhNode current = bvhNodeAt(view, node);
    bool visit[2];
    Real entry[2];
    for (uint side = 0u; side < 2u; ++side) {
      uint child = current.child[side];
      visit[side] = false;
      entry[side] = REAL_MAX;
      if (child == BVH_NO_CHILD) {
        continue;
      }
      BoxEntry box = rayBoxEntry(current.box[side], ray.origin, invDir, tStart, tEnd);
      if (!box.hit) {
        continue;
      }
      if ((child & BVH_LEAF_BIT) == 0u) {
        visit[side] = true;
        entry[side] = box.t;
        continue;
      }
      uint segment = child & ~BVH_LEAF_BIT;
      if (segment == ignoreSegment) {
        continue;
      }
      CurveHit hit = intersectCurveSegment(bvhSegmentAt(view, segment), segment, ray, tStart, tEnd);
      if (hit.hit) {
        best = hit;
        tEnd = hit.t;
      }
    }
    if (anyHit && best.hit) {
      break;
    }
    // A leaf hit on one side may have moved tEnd before the other box.
    visit[0] = visit[0] && entry[0] <= tEnd;
    visit[1] = visit[1] && entry[1] <= tEnd;
    if (visit[0] && visit[1]) {
      uint nearSide = entry[1] < entry[0] ? 1u : 0u;
      if (stackSize < BVH_STACK_SIZE) {
        stackNode[stackSize] = current.child[1u - nearSide];
        stackEntry[stackSize] = entry[1u - nearSide];
        ++stackSize;
      }
      node = current.child[nearSide];
    } else if (visit[0] || visit[1]) {
      node = current.child[visit[0] ? 0u : 1u];
    } else {
      done = true;
      while (stackSize > 0u) {
        --stackSize;
        if (stackEntry[stackSize] <= tEnd) {
          node = stackNode[stackSize];
          done = false;
          break;
        }
      }
    }
  }
  return best;
}

// Closest entry into any segment with tMin < t < tMax.
SHARED_FN CurveHit bvhClosestHit(BvhView view, CurveRay ray, Real tMin, Real tMax, uint ignoreSegment) {
  return bvhTraverse(view, ray, tMin, tMax, ignoreSegment, false);
}

// Whether any segment is entered with tMin < t < tMax (shadow rays).
SHARED_FN bool bvhAnyHit(BvhView view, CurveRay ray, Real tMin, Real tMax, uint ignoreSegment) {
  return bvhTraverse(view, ray, tMin, tMax, ignoreSegment, true).hit;
}
