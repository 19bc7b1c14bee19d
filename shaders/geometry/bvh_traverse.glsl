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
//   after including:  BvhWideNode bvhNodeAt(BvhView view, uint nodeIndex);
//                     CurveSegment bvhSegmentAt(BvhView view, uint segmentIndex);
//                     CubicCurve bvhCubicCurveAt(BvhView view, uint segmentIndex);
//                     uint bvhSegmentFirstPointAt(BvhView view, uint segmentIndex);
// bvhSegmentFirstPointAt is the index of segment i's first strand point; a
// cubic curve is "segment" i as well (host/geometry/cubic_curves.h: curve i
// spans the strand points of linear segment i).
//
// Stack. Depth-first with an explicit stack of BVH_STACK_SIZE entries: at
// each wide node the leaves the ray enters are tested, then the internal
// children it enters before the current closest hit are pushed, nearest
// on top, and the top is visited next. A node adds at most BVH_WIDTH - 1
// entries net, so a path needs at most the sum of (internal children - 1)
// over its nodes, plus one; checkBvh (host/geometry/lbvh.cpp) computes that
// worst case for a tree and fails it when it exceeds the stack. Were the
// stack full anyway, further children would be dropped (hits in them
// missed).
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

SHARED_FN BvhWideNode bvhNodeAt(BvhView view, uint nodeIndex);
SHARED_FN CurveSegment bvhSegmentAt(BvhView view, uint segmentIndex);
SHARED_FN CubicCurve bvhCubicCurveAt(BvhView view, uint segmentIndex);
SHARED_FN uint bvhSegmentFirstPointAt(BvhView view, uint segmentIndex);

// The segment `step` (+1 or -1) along the same strand as segmentIndex, or
// CURVE_NO_SEGMENT past the strand's ends.
SHARED_FN uint bvhStrandNeighbour(BvhView view, uint segmentIndex, int step) {
    int neighbour = int(segmentIndex) + step;
    if (neighbour < 0 || neighbour >= int(view.segmentCount)) return CURVE_NO_SEGMENT;
    // Segments of a strand are consecutive and share their middle points.
    bool sameStrand =
        bvhSegmentFirstPointAt(view, uint(neighbour)) == bvhSegmentFirstPointAt(view, segmentIndex) + uint(step);
    return sameStrand ? uint(neighbour) : CURVE_NO_SEGMENT;
}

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

// Reference splitting (Ernst & Greiner 2007, "early split clipping"): a
// long thin primitive's box is mostly empty, so the build may reference a
// primitive from up to BVH_MAX_PIECES leaves, each boxed by one of `pieces`
// equal parameter spans [k / pieces, (k + 1) / pieces] only. Every leaf
// names the whole primitive and the traversal tests all of it, so a hit is
// found from whichever of its leaves the ray enters first, and a second
// test of the same primitive finds nothing nearer (closest hit) or is not
// made (any hit).
//
// A linear piece is the round segment between its ends (a sub-span of a
// round linear segment is the hull of its end balls, so the pieces' solids
// make up the segment's). A cubic piece is boxed by its sub-curve's control
// points, widened by their largest radius (that holds the ideal curve and
// every flattening piece at depth >= log2(pieces)), and by the chords of the
// coarser flattenings over the same span (depths below it join points
// farther apart: their pieces lie in the hull of a longer sub-curve), so
// the boxes hold every flattening, as bvhPrimitiveBounds does.
// The part of a round linear segment between parameters s0 and s1: its
// ends exact at 0 and 1, and the same point for the same parameter, so
// neighbouring parts share their end balls.
SHARED_FN CurveSegment bvhSegmentPart(CurveSegment seg, Real s0, Real s1) {
  CurveSegment part;
  part.p0 = seg.p0 * (Real(1) - s0) + seg.p1 * s0;
  part.r0 = seg.r0 * (Real(1) - s0) + seg.r1 * s0;
  part.p1 = seg.p0 * (Real(1) - s1) + seg.p1 * s1;
  part.r1 = seg.r0 * (Real(1) - s1) + seg.r1 * s1;
  return part;
}

SHARED_FN Aabb bvhPieceBounds(BvhView view, uint segmentIndex, uint piece, uint pieces) {
  Real u0 = Real(piece) / Real(pieces);
  Real u1 = Real(piece + 1u) / Real(pieces);
  if (view.curveMode == BVH_CURVE_CUBIC) {
    CubicCurve curve = bvhCubicCurveAt(view, segmentIndex);
    Aabb box = cubicCurveBounds(cubicSubCurve(curve, u0, u1));
    for (uint coarser = pieces / 2u; coarser >= 1u; coarser /= 2u) {
      uint span = piece / (pieces / coarser);
      CurveSegment chord = cubicPieceSegment(
          cubicSubCurve(curve, Real(span) / Real(coarser), Real(span + 1u) / Real(coarser)));
      CurveSegment part = bvhSegmentPart(chord, u0 * Real(coarser) - Real(span), u1 * Real(coarser) - Real(span));
      box = aabbUnion(box, curveSegmentBounds(part));
    }
    return box;
  }
  return curveSegmentBounds(bvhSegmentPart(bvhSegmentAt(view, segmentIndex), u0, u1));
}

// How many pieces the build boxes primitive i by: doubled from one while
// that cuts the pieces' summed box area (the leaf term of the surface area
// heuristic) to under BVH_PIECE_AREA_GAIN of the coarser pieces', up to
// maxPieces (a power of two). Halving a segment of radius r whose box is
// a cube of side a + 2r gives pieces of 2 (a / 2 + 2r)^2 / (a + 2r)^2 its area:
// 0.6 takes segments longer than about 20 radii along each axis. Measured
// (docs/performance.md, 2026-12-18): at 0.6 straight.hair's long diagonal
// segments split and the fur ball's (7 to 15 radii) do not; at 0.75 the
// fur ball split too and traced no faster for a 1.8x larger tree.
const Real BVH_PIECE_AREA_GAIN = Real(0.6);

SHARED_FN uint bvhSegmentPieces(BvhView view, uint segmentIndex, uint maxPieces) {
  uint pieces = 1u;
  Real area = aabbHalfArea(bvhPrimitiveBounds(view, segmentIndex));
  while (pieces < maxPieces) {
    Real finer = Real(0);
    for (uint piece = 0u; piece < 2u * pieces; ++piece) {
      finer += aabbHalfArea(bvhPieceBounds(view, segmentIndex, piece, 2u * pieces));
    }
    if (!(finer < BVH_PIECE_AREA_GAIN * area)) {
      break;
    }
    pieces *= 2u;
    area = finer;
  }
  return pieces;
}

// 1/dir with components clamped to +-BVH_INVERSE_DIR_MAX (zero ones to
// +BVH_INVERSE_DIR_MAX), so that the slab products of the wide nodes'
// quantised boxes (bvhWideNodeEntries) stay finite: never 0 * inf.
const Real BVH_INVERSE_DIR_MAX = Real(1e30);

SHARED_FN Real3 rayInverseDir(Real3 dir) {
  Real3 inverse;
  for (uint axis = 0u; axis < 3u; ++axis) {
    inverse[axis] = dir[axis] != Real(0) ? clamp(Real(1) / dir[axis], -BVH_INVERSE_DIR_MAX, BVH_INVERSE_DIR_MAX)
                                         : BVH_INVERSE_DIR_MAX;
  }
  return inverse;
}

struct BvhWideEntries {
  bool hit[BVH_WIDTH];
  Real t[BVH_WIDTH];  // where the ray enters slot i's box
};

// Slab tests of a wide node's child boxes over [tMin, tMax], in the node's
// quantised frame: a corner's distance is (origin - o) / d + q (step / d),
// one multiply-add per corner and axis. The far distance is scaled by
// 1 + 8 epsilon, more than Ize's (2013) 1 + 2 gamma(3), so rounding never
// culls a box the ray touches.
SHARED_FN BvhWideEntries bvhWideNodeEntries(BvhWideNode node, Real3 origin, Real3 invDir, Real tMin, Real tMax) {
  Real3 base = (node.origin - origin) * invDir;
  Real3 stepT = bvhWideStep(node) * invDir;
  BvhWideEntries entries;
  for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
    Real3 t0;
    Real3 t1;
    for (uint axis = 0u; axis < 3u; ++axis) {
      t0[axis] = base[axis] + Real(bvhQuantByte(node.quantLo, axis, slot)) * stepT[axis];
      t1[axis] = base[axis] + Real(bvhQuantByte(node.quantHi, axis, slot)) * stepT[axis];
    }
    Real3 tNear = min(t0, t1);
    Real3 tFar = max(t0, t1);
    Real enter = max(max(tNear.x, tNear.y), max(tNear.z, tMin));
    Real leave = min(min(tFar.x, tFar.y), min(tFar.z, tMax)) * (Real(1) + Real(8) * REAL_EPSILON);
    entries.hit[slot] = node.child[slot] != BVH_NO_CHILD && enter <= leave;
    entries.t[slot] = enter;
  }
  return entries;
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

// Internal children to visit, by entry distance (REAL_MAX: none).
struct BvhVisitOrder {
  Real entry[BVH_WIDTH];
  uint node[BVH_WIDTH];
};

// The order with entries a and b (and their nodes) swapped if b's is nearer.
SHARED_FN BvhVisitOrder bvhSortPair(BvhVisitOrder order, uint a, uint b) {
  if (order.entry[b] < order.entry[a]) {
    Real entry = order.entry[a];
    order.entry[a] = order.entry[b];
    order.entry[b] = entry;
    uint node = order.node[a];
    order.node[a] = order.node[b];
    order.node[b] = node;
  }
  return order;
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
    BvhWideNode current = bvhNodeAt(view, node);
    BvhWideEntries entries = bvhWideNodeEntries(current, ray.origin, invDir, tStart, tEnd);
    // Leaves first: a hit shortens tEnd for the internal children. One
    // loop over a mask of the leaves entered, so that lanes of a SIMD group
    // test their leaves together whatever slots they are in.
    uint leafMask = 0u;
    for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
      uint child = current.child[slot];
      bool ignored = child == (BVH_LEAF_BIT | ignoreSegment) && view.curveMode == BVH_CURVE_LINEAR;
      if (entries.hit[slot] && (child & BVH_LEAF_BIT) != 0u && !ignored) {
        leafMask |= 1u << slot;
      }
    }
    while (leafMask != 0u && !(anyHit && best.hit)) {
      uint slot = uint(findLSB(leafMask));
      leafMask &= leafMask - 1u;
      uint segment = current.child[slot] & ~BVH_LEAF_BIT;
      CurveHit hit = bvhIntersectPrimitive(view, segment, ray, tStart, tEnd, flattening, anyHit);
      if (hit.hit) {
        best = hit;
        tEnd = hit.t;
      }
    }
    if (anyHit && best.hit) {
      break;
    }
    // The internal children the ray enters before tEnd, nearest first (a
    // sorting network over fixed slots, so it stays in registers): the
    // nearest is visited next, the others pushed, farthest deepest.
    BvhVisitOrder order;
    for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
      bool visit = entries.hit[slot] && (current.child[slot] & BVH_LEAF_BIT) == 0u && entries.t[slot] <= tEnd;
      order.entry[slot] = visit ? entries.t[slot] : REAL_MAX;
      order.node[slot] = current.child[slot];
    }
    order = bvhSortPair(order, 0u, 1u);
    order = bvhSortPair(order, 2u, 3u);
    order = bvhSortPair(order, 0u, 2u);
    order = bvhSortPair(order, 1u, 3u);
    order = bvhSortPair(order, 1u, 2u);
    for (uint slot = BVH_WIDTH - 1u; slot > 0u; --slot) {
      if (order.entry[slot] < REAL_MAX && stackSize < BVH_STACK_SIZE) {
        stackNode[stackSize] = order.node[slot];
        stackEntry[stackSize] = order.entry[slot];
        ++stackSize;
      }
    }
    if (order.entry[0] < REAL_MAX) {
      node = order.node[0];
      continue;
    }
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
