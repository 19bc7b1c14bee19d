// Ray vs. round cubic hair curves (shared GLSL/C++ math, see
// docs/conventions.md). Builds on curve_intersect.glsl (the round linear
// segment) and bvh_node.glsl (Aabb).
//
// Geometry. A curve is a cubic Bezier in (x, y, z, radius): control points
// c0..c3 (Real4, w = radius), so centre and radius share the basis; the
// host turns Catmull-Rom and B-spline strands into this form
// (host/geometry/cubic_curves.h). The ideal solid is Embree's "round
// curve": the union over u in [0, 1] of the balls centred at c(u) with
// radius r(u). What is intersected is its flattening: 2^d round linear
// segments (curve_intersect.glsl) joining c(k / 2^d), r(k / 2^d) for
// k = 0..2^d. The depth d is chosen per curve from its control points alone
// (cubicCurveDepth), so every ray sees the same solid: hits, continuing
// rays and the BVH boxes agree. Pieces share their end balls bit for bit
// (both are cubicBlossom(u, u, u) of the same u), so the curve has no
// cracks, and the first and last balls are c0 and c3 exactly, so
// consecutive curves of a strand that share an end control point join
// without cracks as well.
//
// Flattening error. Wang's bound (Wang 1985): the curve and its flattening
// at the same u are at most cubicFlatteningBound(curve) / 4^d apart in
// (centre, radius) space, where the bound is 3/4 of the largest second
// difference of the control points. Each ball of the flattening is then
// within sqrt(2) times that of the ideal ball, so the two solids' signed
// distance functions differ by at most sqrt(2) bound / 4^d.
// cubicCurveDepth takes the least d that brings the bound under
// tolerance * (largest control radius), capped at maxDepth: the two knobs
// of CubicFlattening, speed against accuracy.
//
// Method. Depth-first traversal of the implicit binary tree of parameter
// intervals [k / 2^l, (k + 1) / 2^l], l <= d. A node's sub-curve comes
// straight from the curve's control points by blossoming (no stack of
// control points); it is pruned unless its control polygon's box, widened
// by its largest control radius, holds the ray. By the convex hull property
// that box holds the sub-curve's pieces, so pruning never loses a hit. At
// depth d the node's piece is intersected with intersectCurveSegment, which
// brings its caps, joints and entries-only rule. The traversal is
// stackless: the next node is the next index at the same level, climbing
// over the levels whose right child is done (findLSB), so the only state is
// (level, index). Children are visited in parameter order, not front to
// back; a hair curve is crossed by a ray in one or two places, so ordering
// would rarely prune more.
//
// Bounded work. A curve costs at most 2^(d+1) - 1 node visits (the whole
// tree; rays running along the curve come close) and about 2 d + 3 for a
// ray crossing it once; cubicCurveDepth runs at most d iterations, and
// cubicCurveExit visits at most 2^d pieces. d <= CUBIC_MAX_DEPTH = 10 caps a
// call at 2,047 visits; maxDepth 5 (63 visits at worst) keeps even a
// traversal that tests hundreds of curves far below lavapipe's ~65,535
// loop iterations per invocation (docs/lavapipe-notes.md).
//
// Precision. Everything is solved in a ray-centred frame: control points
// relative to the ray origin, rotated so the ray runs along +z from 0 (t is
// then the z coordinate). Subtracting the origin from control points near
// it is exact in float, so coordinates ~1e4 with radius 1e-3 work; the
// pieces then inherit curve_intersect.glsl's own re-centring. The depth and
// the flattening bound use differences of the world control points, which
// are exact for close points, so the depth does not depend on the ray.
//
// Hits. CurveHit as for linear segments: t, the segment index given, u the
// curve parameter in [0, 1] (of the whole curve), tangent the normalised
// derivative c'(u) (the piece's axis where c'(u) vanishes), and h measured
// against that tangent from c(u) with radius r(u), clamped to [-1, 1], with
// the sign convention of curve_intersect.glsl (h > 0 when the ray passes
// the axis on the side of cross(dir, tangent); both measure it with
// fibreOffset).
//
// Continuing rays. A ray leaving a hit passes cubicCurveExit's result as
// tMin, so neither the inside of the fibre nor the inner surfaces where
// pieces overlap are hit. It need not skip the curve: a later entry into
// the same curve (a bend that brings it back across the ray) is still
// found. Near a curve's end the same walk continues into the strand's
// neighbouring curve (u = 0 or 1, startsInPiece = false) while it extends
// the exit: bvhCubicStrandExit (bvh_traverse.glsl), which the traversal
// runs for a ray that names the curve it leaves (ignoreSegment), starting
// from cubicCurveNearestPiece.

const uint CUBIC_MAX_DEPTH = 10u;

struct CubicCurve {
  Real4 control[4];  // Bezier control points: xyz = centre, w = radius
};

struct CubicFlattening {
  uint maxDepth;   // at most 2^maxDepth pieces (capped at CUBIC_MAX_DEPTH)
  Real tolerance;  // allowed flattening bound, as a fraction of the largest control radius
};

// a (t = 0) to b (t = 1), exact at both ends even when contracted to an
// FMA, so sub-curves at u = 0 and 1 end on the curve's control points.
SHARED_FN Real4 cubicLerp(Real4 a, Real4 b, Real t) {
  return a * (Real(1) - t) + b * t;
}

// The blossom (polar form) of the cubic at (a, b, c): de Casteljau's
// steps with a different parameter at each level. blossom(u, u, u) = c(u);
// the sub-curve on [u0, u1] has control points blossom(u0, u0, u0),
// blossom(u0, u0, u1), blossom(u0, u1, u1), blossom(u1, u1, u1).
SHARED_FN Real4 cubicBlossom(CubicCurve curve, Real a, Real b, Real c) {
  Real4 a0 = cubicLerp(curve.control[0], curve.control[1], a);
  Real4 a1 = cubicLerp(curve.control[1], curve.control[2], a);
  Real4 a2 = cubicLerp(curve.control[2], curve.control[3], a);
  Real4 b0 = cubicLerp(a0, a1, b);
  Real4 b1 = cubicLerp(a1, a2, b);
  return cubicLerp(b0, b1, c);
}

SHARED_FN CubicCurve cubicSubCurve(CubicCurve curve, Real u0, Real u1) {
  CubicCurve sub;
  sub.control[0] = cubicBlossom(curve, u0, u0, u0);
  sub.control[1] = cubicBlossom(curve, u0, u0, u1);
  sub.control[2] = cubicBlossom(curve, u0, u1, u1);
  sub.control[3] = cubicBlossom(curve, u1, u1, u1);
  return sub;
}

// The round linear segment joining a sub-curve's ends: one flattening piece.
SHARED_FN CurveSegment cubicPieceSegment(CubicCurve sub) {
  CurveSegment seg;
  seg.p0 = Real3(sub.control[0].x, sub.control[0].y, sub.control[0].z);
  seg.r0 = sub.control[0].w;
  seg.p1 = Real3(sub.control[3].x, sub.control[3].y, sub.control[3].z);
  seg.r1 = sub.control[3].w;
  return seg;
}

SHARED_FN Real cubicMaxRadius(CubicCurve curve) {
  return max(max(curve.control[0].w, curve.control[1].w), max(curve.control[2].w, curve.control[3].w));
}

// Wang's bound for the curve against its chord (see "Flattening error");
// flattening to 2^d pieces divides it by 4^d. Second differences are taken
// as differences of differences, exact for nearby float control points.
SHARED_FN Real cubicFlatteningBound(CubicCurve curve) {
  Real4 d0 = curve.control[1] - curve.control[0];
  Real4 d1 = curve.control[2] - curve.control[1];
  Real4 d2 = curve.control[3] - curve.control[2];
  return Real(0.75) * max(length(d1 - d0), length(d2 - d1));
}

// The flattening depth d every ray uses for this curve.
SHARED_FN uint cubicCurveDepth(CubicCurve curve, CubicFlattening flattening) {
  Real bound = cubicFlatteningBound(curve);
  Real allowed = flattening.tolerance * cubicMaxRadius(curve);
  uint maxDepth = min(flattening.maxDepth, CUBIC_MAX_DEPTH);
  uint depth = 0u;
  while (depth < maxDepth && bound > allowed) {
    bound *= Real(0.25);
    ++depth;
  }
  return depth;
}

// Box of the curve's solid: its control points' box (which holds the curve
// and every flattening piece) widened by the largest control radius and by
// a few ulps of its coordinates, as curveSegmentBounds.
SHARED_FN Aabb cubicCurveBounds(CubicCurve curve) {
  Real4 lo = min(min(curve.control[0], curve.control[1]), min(curve.control[2], curve.control[3]));
  Real4 hi = max(max(curve.control[0], curve.control[1]), max(curve.control[2], curve.control[3]));
  Real radius = max(hi.w, Real(0));
  Aabb box;
  box.lo = Real3(lo.x, lo.y, lo.z) - Real3(radius);
  box.hi = Real3(hi.x, hi.y, hi.z) + Real3(radius);
  Real3 pad = Real(4) * REAL_EPSILON * max(abs(box.lo), abs(box.hi));
  box.lo -= pad;
  box.hi += pad;
  return box;
}

// Orthonormal, right-handed: axisX x axisY = dir.
struct CubicRayFrame {
  Real3 origin;
  Real3 axisX;
  Real3 axisY;
  Real3 dir;
};

SHARED_FN CubicRayFrame cubicRayFrame(CurveRay ray) {
  CubicRayFrame frame;
  frame.origin = ray.origin;
  frame.dir = ray.dir;
  frame.axisX = curvePerpendicular(ray.dir);
  frame.axisY = cross(ray.dir, frame.axisX);
  return frame;
}

SHARED_FN CubicCurve cubicCurveInRayFrame(CubicCurve curve, CubicRayFrame frame) {
  CubicCurve local;
  for (int i = 0; i < 4; ++i) {
    Real3 p = Real3(curve.control[i].x, curve.control[i].y, curve.control[i].z) - frame.origin;
    local.control[i] = Real4(dot(p, frame.axisX), dot(p, frame.axisY), dot(p, frame.dir), curve.control[i].w);
  }
  return local;
}

// The ray in its own frame.
SHARED_FN CurveRay cubicFrameRay() {
  CurveRay ray;
  ray.origin = Real3(Real(0));
  ray.dir = Real3(Real(0), Real(0), Real(1));
  return ray;
}

// Whether a sub-curve (in the ray frame) may be entered with
// tMin < t < tMax: its control box, widened by the largest control radius
// and by rounding of the ray-frame coordinates, holds part of the ray.
SHARED_FN bool cubicSubCurveMayHit(CubicCurve sub, Real tMin, Real tMax) {
  Real4 lo = min(min(sub.control[0], sub.control[1]), min(sub.control[2], sub.control[3]));
  Real4 hi = max(max(sub.control[0], sub.control[1]), max(sub.control[2], sub.control[3]));
  Real3 magnitude = max(abs(Real3(lo.x, lo.y, lo.z)), abs(Real3(hi.x, hi.y, hi.z)));
  Real pad = max(hi.w, Real(0)) + Real(16) * REAL_EPSILON * max(max(magnitude.x, magnitude.y), magnitude.z);
  return lo.x - pad <= Real(0) && hi.x + pad >= Real(0) && lo.y - pad <= Real(0) && hi.y + pad >= Real(0) &&
         lo.z - pad <= tMax && hi.z + pad >= tMin;
}

// Fills in u, tangent and h of a piece's hit (in the ray frame) for the
// whole curve (see "Hits").
SHARED_FN CurveHit cubicCurveHit(CubicCurve local, CubicRayFrame frame, CurveHit pieceHit, Real u0, Real u1) {
  Real u = clamp(u0 + (u1 - u0) * pieceHit.u, Real(0), Real(1));
  Real4 d0 = local.control[1] - local.control[0];
  Real4 d1 = local.control[2] - local.control[1];
  Real4 d2 = local.control[3] - local.control[2];
  Real4 derivative = cubicLerp(cubicLerp(d0, d1, u), cubicLerp(d1, d2, u), u);
  Real3 tangent = Real3(derivative.x, derivative.y, derivative.z);
  Real polygonScale = dot(Real3(d0.x, d0.y, d0.z), Real3(d0.x, d0.y, d0.z)) +
                      dot(Real3(d1.x, d1.y, d1.z), Real3(d1.x, d1.y, d1.z)) +
                      dot(Real3(d2.x, d2.y, d2.z), Real3(d2.x, d2.y, d2.z));
  // v / length(v), not normalize(v): kernels compile normalize to a
  // reciprocal square root that rounds differently from the C++ build, and
  // the device's hits are to be the CPU's bit for bit.
  tangent = dot(tangent, tangent) > REAL_EPSILON * REAL_EPSILON * polygonScale ? tangent / length(tangent)
                                                                             : pieceHit.tangent;
  Real4 centre = cubicBlossom(local, u, u, u);
  CurveRay frameRay = cubicFrameRay();
  Real h = fibreOffset(frameRay.origin, frameRay.dir, Real3(centre.x, centre.y, centre.z), tangent, centre.w);
  CurveHit hit = pieceHit;
  hit.u = u;
  Real3 worldTangent = tangent.x * frame.axisX + tangent.y * frame.axisY + tangent.z * frame.dir;
  hit.tangent = worldTangent / length(worldTangent);
  hit.h = h;
  return hit;
}

SHARED_FN CurveHit cubicCurveTraverse(CubicCurve curve, uint segmentIndex, CurveRay ray, Real tMin, Real tMax,
                                      CubicFlattening flattening, bool anyHit) {
  uint depth = cubicCurveDepth(curve, flattening);
  CubicRayFrame frame = cubicRayFrame(ray);
  CubicCurve local = cubicCurveInRayFrame(curve, frame);
  CurveRay frameRay = cubicFrameRay();
  CurveHit best = curveMiss();
  Real bestU0 = Real(0);
  Real bestU1 = Real(1);
  Real tEnd = tMax;
  uint level = 0u;
  uint index = 0u;
  uint nodeCount = (2u << depth) - 1u;
  for (uint visit = 0u; visit < nodeCount; ++visit) {
    Real levelWidth = Real(1) / Real(1u << level);
    Real u0 = Real(index) * levelWidth;
    Real u1 = Real(index + 1u) * levelWidth;
    CubicCurve sub = cubicSubCurve(local, u0, u1);
    if (cubicSubCurveMayHit(sub, tMin, tEnd)) {
      if (level < depth) {
        ++level;
        index *= 2u;
        continue;
      }
      CurveHit hit = intersectCurveSegment(cubicPieceSegment(sub), segmentIndex, frameRay, tMin, tEnd);
      if (hit.hit) {
        best = hit;
        bestU0 = u0;
        bestU1 = u1;
        tEnd = hit.t;
        if (anyHit) {
          break;
        }
      }
    }
    uint next = index + 1u;
    if (next == (1u << level)) {
      break;
    }
    uint climb = uint(findLSB(next));
    level -= climb;
    index = next >> climb;
  }
  return best.hit ? cubicCurveHit(local, frame, best, bestU0, bestU1) : best;
}

// Closest entry into the curve's solid with tMin < t < tMax.
SHARED_FN CurveHit intersectCubicCurve(CubicCurve curve, uint segmentIndex, CurveRay ray, Real tMin, Real tMax,
                                       CubicFlattening flattening) {
  return cubicCurveTraverse(curve, segmentIndex, ray, tMin, tMax, flattening, false);
}

// Whether the curve's solid is entered with tMin < t < tMax (shadow rays).
SHARED_FN bool cubicCurveAnyHit(CubicCurve curve, CurveRay ray, Real tMin, Real tMax, CubicFlattening flattening) {
  return cubicCurveTraverse(curve, CURVE_NO_SEGMENT, ray, tMin, tMax, flattening, true).hit;
}

// Where a ray leaves the run of the curve's pieces that it passes through
// without a gap around the piece at u (see "Continuing rays"); the cubic
// counterpart of bvhStrandExit within one curve. startsInPiece: the ray
// starts on or in that piece (it continues from a hit at u), so the piece
// counts whatever its entry; otherwise a piece counts only if the ray enters
// it by tExit. Returns tExit when no piece counts.
SHARED_FN Real cubicCurveExit(CubicCurve curve, CurveRay ray, Real tExit, Real u, bool startsInPiece,
                              CubicFlattening flattening) {
  uint depth = cubicCurveDepth(curve, flattening);
  CubicCurve local = cubicCurveInRayFrame(curve, cubicRayFrame(ray));
  CurveRay frameRay = cubicFrameRay();
  uint pieces = 1u << depth;
  Real pieceWidth = Real(1) / Real(pieces);
  uint start = min(uint(max(u, Real(0)) * Real(pieces)), pieces - 1u);
  CurveSpan own = curveSegmentSpan(
      cubicPieceSegment(cubicSubCurve(local, Real(start) * pieceWidth, Real(start + 1u) * pieceWidth)), frameRay);
  if (!own.valid || (!startsInPiece && own.tEnter > tExit)) {
    return tExit;
  }
  tExit = max(tExit, own.tExit);
  for (int step = -1; step <= 1; step += 2) {
    int piece = int(start) + step;
    while (piece >= 0 && piece < int(pieces)) {
      CubicCurve sub = cubicSubCurve(local, Real(piece) * pieceWidth, Real(piece + 1) * pieceWidth);
      CurveSpan span = curveSegmentSpan(cubicPieceSegment(sub), frameRay);
      if (!span.valid || span.tEnter > tExit) {
        break;
      }
      tExit = max(tExit, span.tExit);
      piece += step;
    }
  }
  return tExit;
}

// The middle parameter of the flattening piece nearest the ray's origin, by
// the origin's distance from the piece's axis less the radius there. For a
// ray leaving a hit on the curve that is the piece it was hit on (or one
// sharing the hit point at a joint): where cubicCurveExit starts a
// continuing ray that knows only which curve it leaves
// (bvh_traverse.glsl). Visits the 2^d pieces' end points once each.
SHARED_FN Real cubicCurveNearestPiece(CubicCurve curve, CurveRay ray, CubicFlattening flattening) {
  uint depth = cubicCurveDepth(curve, flattening);
  CubicCurve local = cubicCurveInRayFrame(curve, cubicRayFrame(ray));
  uint pieces = 1u << depth;
  Real pieceWidth = Real(1) / Real(pieces);
  uint nearest = 0u;
  Real nearestDistance = REAL_MAX;
  Real4 pieceStart = local.control[0];
  for (uint piece = 0u; piece < pieces; ++piece) {
    Real end = Real(piece + 1u) * pieceWidth;
    Real4 pieceEnd = cubicBlossom(local, end, end, end);
    // In the ray frame the origin is 0.
    Real3 p0 = Real3(pieceStart.x, pieceStart.y, pieceStart.z);
    Real3 axis = Real3(pieceEnd.x, pieceEnd.y, pieceEnd.z) - p0;
    Real axisLength2 = dot(axis, axis);
    Real s = axisLength2 > Real(0) ? clamp(-dot(p0, axis) / axisLength2, Real(0), Real(1)) : Real(0);
    Real distance = length(p0 + s * axis) - (pieceStart.w + (pieceEnd.w - pieceStart.w) * s);
    if (distance < nearestDistance) {
      nearestDistance = distance;
      nearest = piece;
    }
    pieceStart = pieceEnd;
  }
  return (Real(nearest) + Real(0.5)) * pieceWidth;
}
