// BVH traversal: closest hit and any hit over round linear segments or
// round cubic curves (shared GLSL/C++ math, see docs/conventions.md).
//
// Curve modes. A BVH's leaves are of one kind, view.curveMode:
//   BVH_CURVE_LINEAR: round linear segments (curve_intersect.glsl), read by
//     bvhSegmentAt;
//   BVH_CURVE_CUBIC: round cubic Bezier curves (curve_cubic.glsl), read by
//     bvhCubicCurveAt and flattened as view.cubicMaxDepth and
//     view.cubicTolerance say (CubicFlattening; the host's defaults, 5 and
//     1/16, are in host/geometry/lbvh.h CurveFlattening).
// The build only needs each leaf's box (bvhPrimitiveBounds); the tree is
// the same code for both. In a kernel the mode is a specialization
// constant, so the mode branches are uniform and fold away.
//
// Buffer access goes through accessors the includer defines (the same
// pattern as bvh_build.glsl):
//   before including: struct BvhView { uint nodeCount; uint segmentCount;
//                       uint curveMode; uint cubicMaxDepth;
//                       float cubicTolerance; ... };
//   after including:  BvhNode bvhNodeAt(BvhView view, uint nodeIndex);
//                     CurveSegment bvhSegmentAt(BvhView view, uint segmentIndex);
//                     CubicCurve bvhCubicCurveAt(BvhView view, uint segmentIndex);
//                     uint bvhStrandNeighbour(BvhView view, uint segmentIndex, int step);
// bvhStrandNeighbour gives the segment `step` (+1 or -1) along the same
// strand, or CURVE_NO_SEGMENT past the strand's ends; a cubic curve is
// "segment" i as well (host/geometry/cubic_curves.h: curve i spans the
// strand points of linear segment i).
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
// Linear segments: the ignored segment itself is skipped (a straight
// segment cannot be re-entered). Cubic curves: the walk runs over the
// flattening's pieces (cubicCurveExit), from the piece of the ignored curve
// nearest the ray origin (the ray carries no curve parameter), and the
// ignored curve stays in the traversal: a bend bringing it back across the
// ray beyond the exit is hit.

const uint BVH_STACK_SIZE = 64u;

SHARED_FN BvhNode bvhNodeAt(BvhView view, uint nodeIndex);
SHARED_FN CurveSegment bvhSegmentAt(BvhView view, uint segmentIndex);
SHARED_FN CubicCurve bvhCubicCurveAt(BvhView view, uint segmentIndex);
SHARED_FN uint bvhStrandNeighbour(BvhView view, uint segmentIndex, int step);

const uint BVH_CURVE_LINEAR = 0u;
const uint BVH_CURVE_CUBIC = 1u;

SHARED_FN CubicFlattening bvhCubicFlattening(BvhView view) {
  CubicFlattening flattening;
  flattening.maxDepth = view.cubicMaxDepth;
  flattening.tolerance = Real(view.cubicTolerance);
  return flattening;
}

// Box of leaf primitive i, holding its solid: what the build bounds
// (bvh_build.glsl pass 1).
SHARED_FN Aabb bvhPrimitiveBounds(BvhView view, uint segmentIndex) {
  if (view.curveMode == BVH_CURVE_CUBIC) {
    return cubicCurveBounds(bvhCubicCurveAt(view, segmentIndex));
  }
  return curveSegmentBounds(bvhSegmentAt(view, segmentIndex));
}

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

// The cubic counterpart of bvhStrandExit: where a ray starting on or in
// curve `start`, at curve parameter u, leaves its strand. The run of the
// curve's pieces around u, then on into the neighbouring curves (from
// their near ends) while they extend the exit.
SHARED_FN Real bvhCubicStrandExit(BvhView view, CurveRay ray, Real tMin, uint start, Real u) {
  CubicFlattening flattening = bvhCubicFlattening(view);
  Real tExit = cubicCurveExit(bvhCubicCurveAt(view, start), ray, tMin, u, true, flattening);
  for (int step = -1; step <= 1; step += 2) {
    Real nearEnd = step > 0 ? Real(0) : Real(1);
    uint segment = bvhStrandNeighbour(view, start, step);
    while (segment != CURVE_NO_SEGMENT) {
      Real extended = cubicCurveExit(bvhCubicCurveAt(view, segment), ray, tExit, nearEnd, false, flattening);
      if (extended == tExit) {
        break;
      }
      tExit = extended;
      segment = bvhStrandNeighbour(view, segment, step);
    }
  }
  return tExit;
}

// Where hits may start: tMin, or for a continuing ray the strand exit (see
// "Continuing rays").
SHARED_FN Real bvhContinuationStart(BvhView view, CurveRay ray, Real tMin, uint ignoreSegment) {
  if (ignoreSegment == CURVE_NO_SEGMENT) {
    return tMin;
  }
  if (view.curveMode == BVH_CURVE_CUBIC) {
    CubicCurve curve = bvhCubicCurveAt(view, ignoreSegment);
    Real u = cubicCurveNearestPiece(curve, ray, bvhCubicFlattening(view));
    return bvhCubicStrandExit(view, ray, tMin, ignoreSegment, u);
  }
  return bvhStrandExit(view, ray, tMin, ignoreSegment);
}

// The leaf test of the view's curve mode; anyHit stops a cubic curve at its
// first piece hit.
SHARED_FN CurveHit bvhIntersectPrimitive(BvhView view, uint segment, CurveRay ray, Real tMin, Real tMax,
                                         CubicFlattening flattening, bool anyHit) {
  if (view.curveMode == BVH_CURVE_CUBIC) {
    return cubicCurveTraverse(bvhCubicCurveAt(view, segment), segment, ray, tMin, tMax, flattening, anyHit);
  }
  return intersectCurveSegment(bvhSegmentAt(view, segment), segment, ray, tMin, tMax);
}

SHARED_FN CurveHit bvhTraverse(BvhView view, CurveRay ray, Real tMin, Real tMax, uint ignoreSegment, bool anyHit) {
  CurveHit best = curveMiss();
  if (view.nodeCount == 0u) {
    return best;
  }
  Real tStart = bvhContinuationStart(view, ray, tMin, ignoreSegment);
  Real tEnd = tMax;
  CubicFlattening flattening = bvhCubicFlattening(view);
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
      if (segment == ignoreSegment && view.curveMode == BVH_CURVE_LINEAR) {
        continue;
      }
      CurveHit hit = bvhIntersectPrimitive(view, segment, ray, tStart, tEnd, flattening, anyHit);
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

// Closest entry into any segment (curve) with tMin < t < tMax.
SHARED_FN CurveHit bvhClosestHit(BvhView view, CurveRay ray, Real tMin, Real tMax, uint ignoreSegment) {
  return bvhTraverse(view, ray, tMin, tMax, ignoreSegment, false);
}

// Whether any segment (curve) is entered with tMin < t < tMax (shadow rays).
SHARED_FN bool bvhAnyHit(BvhView view, CurveRay ray, Real tMin, Real tMax, uint ignoreSegment) {
  return bvhTraverse(view, ray, tMin, tMax, ignoreSegment, true).hit;
}
