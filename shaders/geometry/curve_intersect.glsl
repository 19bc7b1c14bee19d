// Ray vs. round linear hair segments (shared GLSL/C++ math, see
// docs/conventions.md).
//
// Geometry. A segment joins points p0, p1 with radii r0, r1. Its solid is
// the union over u in [0, 1] of the balls centred at mix(p0, p1, u) with
// radius mix(r0, r1, u) (a "round linear curve"). That union is exactly the
// convex hull of the two end balls: a cone frustum tangent to both balls,
// closed by the parts of the balls beyond the tangent circles. For a tapered
// segment the frustum touches the balls slightly off their centres, so the
// radius across the axis at u is close to, not exactly, mix(r0, r1, u).
//
// Joints. Each segment contains both of its end balls whole, so consecutive
// segments of a strand overlap in the joint ball and the strand is
// crack-free however sharply it bends. A ray through a joint meets both
// segments at the same point; the closest hit may name either (equal t up
// to rounding).
//
// What counts as a hit. Only entries into a segment's solid: a ray whose
// origin is inside a solid does not see that solid, and exits are never
// reported. A ray continuing from a hit (bvh_traverse.glsl) starts where it
// leaves the segment it was on, so the inside of a fibre, including its
// overlap with the neighbours at joints, gives no hit (no acne).
//
// Precision. Everything is solved relative to p0, from a ray origin moved
// along the ray to its closest approach to the segment, so the quadratics
// see magnitudes of the segment's size, not of the scene (coordinates ~1e4
// with radius 1e-3 work in float) or of the ray's length. The lateral
// surface is written with cross products with the axis, which keeps the
// distance from the axis free of cancellation.
//
// The offset h across the fibre: h = dot(q, normalize(cross(dir, tangent)))
// / radius, where q is any point of the ray relative to any point of the
// axis. That is the signed distance between the ray and the axis measured in
// the plane perpendicular to the tangent, over the radius at the hit,
// clamped to [-1, 1]. h > 0 when the ray passes the axis on the side of
// cross(dir, tangent): pbrt-v3's convention (h = -1 + 2v, v growing along
// dpdv, which is cross(dir, tangent) seen from the ray). h = 0 for rays
// within REAL_EPSILON radians of parallel to the tangent, where the side is
// undefined.
//
// Rays: dir must be unit length; t is the distance along it.

struct CurveSegment {
  Real3 p0;
  Real r0;
  Real3 p1;
  Real r1;
};

struct CurveRay {
  Real3 origin;
  Real3 dir;  // unit length
};

// Where a ray is inside a segment's solid: [tEnter, tExit] (valid only).
struct CurveSpan {
  bool valid;
  Real tEnter;
  Real tExit;
};

struct CurveHit {
  bool hit;
  Real t;
  uint segment;
  Real u;         // along the segment, 0 at p0, 1 at p1
  Real3 tangent;  // unit, p0 -> p1
  Real h;         // signed offset across the fibre, [-1, 1] (see above)
};

const uint CURVE_NO_SEGMENT = 0xFFFFFFFFu;

SHARED_FN CurveHit curveMiss() {
  CurveHit miss;
  miss.hit = false;
  miss.t = REAL_MAX;
  miss.segment = CURVE_NO_SEGMENT;
  miss.u = Real(0);
  miss.tangent = Real3(Real(1), Real(0), Real(0));
  miss.h = Real(0);
  return miss;
}

SHARED_FN CurveSpan curveEmptySpan() {
  CurveSpan span;
  span.valid = false;
  span.tEnter = REAL_MAX;
  span.tExit = -REAL_MAX;
  return span;
}

// Widens span by one candidate crossing of a piece of the solid.
SHARED_FN CurveSpan curveSpanAddEntry(CurveSpan span, Real tEnter) {
  span.valid = true;
  span.tEnter = min(span.tEnter, tEnter);
  return span;
}

SHARED_FN CurveSpan curveSpanAddExit(CurveSpan span, Real tExit) {
  span.valid = true;
  span.tExit = max(span.tExit, tExit);
  return span;
}

// The ray in a segment's coordinates: origin relative to p0 and moved along
// the ray to near the segment. A ray distance t is tShift + the local t.
struct CurveLocalRay {
  Real3 origin;
  Real3 dir;
  Real tShift;
};

SHARED_FN CurveLocalRay curveLocalRay(CurveSegment seg, CurveRay ray) {
  Real3 origin = ray.origin - seg.p0;
  Real3 axis = seg.p1 - seg.p0;
  // Axis parameter of the closest approach of the two lines (any shift is
  // exact in theory; this one keeps the magnitudes small). Near-parallel
  // rays use the middle of the segment.
  Real3 dirCrossAxis = cross(ray.dir, axis);
  Real sin2Scaled = dot(dirCrossAxis, dirCrossAxis);
  Real axisParam = Real(0.5);
  if (sin2Scaled > REAL_EPSILON * dot(axis, axis)) {
    axisParam = (dot(axis, origin) - dot(ray.dir, origin) * dot(ray.dir, axis)) / sin2Scaled;
  }
  axisParam = clamp(axisParam, Real(0), Real(1));
  CurveLocalRay local;
  local.tShift = dot(axis * axisParam - origin, ray.dir);
  local.origin = origin + local.tShift * ray.dir;
  local.dir = ray.dir;
  return local;
}

SHARED_FN CurveSpan curveBallSpan(Real3 center, Real radius, CurveLocalRay ray, CurveSpan span) {
  Real3 toOrigin = ray.origin - center;
  Real tClosest = -dot(toOrigin, ray.dir);
  Real3 offset = toOrigin + tClosest * ray.dir;
  Real disc = radius * radius - dot(offset, offset);
  if (disc < Real(0)) {
    return span;
  }
  Real halfChord = sqrt(disc);
  span = curveSpanAddEntry(span, tClosest - halfChord);
  return curveSpanAddExit(span, tClosest + halfChord);
}

// Lateral surface of the frustum tangent to both end balls. With s the
// coordinate along the unit axis and rho the distance from it, the surface
// is rho cos(a) = r0 + s sin(a), sin(a) = (r1 - r0) / len, between the
// tangent circles at s = -r0 sin(a) and s = len - r1 sin(a). Crossings
// outside that range and through the end disks are covered by the balls.
SHARED_FN CurveSpan curveConeSpan(CurveSegment seg, Real3 axisDir, Real len, CurveLocalRay ray, CurveSpan span) {
  Real sinA = (seg.r1 - seg.r0) / len;
  Real cos2A = (Real(1) - sinA) * (Real(1) + sinA);
  Real3 originCross = cross(ray.origin, axisDir);
  Real3 dirCross = cross(ray.dir, axisDir);
  Real originAxial = dot(ray.origin, axisDir);
  Real dirAxial = dot(ray.dir, axisDir);
  // q(t) = cos2A rho(t)^2 - (k0 + k1 t)^2 = a t^2 + 2 bHalf t + c; q < 0 inside.
  Real k0 = seg.r0 + originAxial * sinA;
  Real k1 = dirAxial * sinA;
  Real a = cos2A * dot(dirCross, dirCross) - k1 * k1;
  Real bHalf = cos2A * dot(originCross, dirCross) - k0 * k1;
  Real c = cos2A * dot(originCross, originCross) - k0 * k0;
  Real disc = bHalf * bHalf - a * c;
  if (disc < Real(0)) {
    return span;
  }
  // The entering root, where q falls through zero, is (-bHalf - sqrt(disc)) / a
  // for either sign of a; both roots in the cancellation-free form.
  Real root = sqrt(disc);
  Real q = bHalf >= Real(0) ? -(bHalf + root) : root - bHalf;
  bool enterIsQOverA = bHalf >= Real(0);
  bool qOverAFinite = a != Real(0);
  bool cOverQFinite = q != Real(0);
  Real qOverA = qOverAFinite ? q / a : Real(0);
  Real cOverQ = cOverQFinite ? c / q : Real(0);
  bool enterFinite = enterIsQOverA ? qOverAFinite : cOverQFinite;
  bool exitFinite = enterIsQOverA ? cOverQFinite : qOverAFinite;
  Real tEnter = enterIsQOverA ? qOverA : cOverQ;
  Real tExit = enterIsQOverA ? cOverQ : qOverA;
  Real sLo = -seg.r0 * sinA;
  Real sHi = len - seg.r1 * sinA;
  Real sEnter = originAxial + tEnter * dirAxial;
  Real sExit = originAxial + tExit * dirAxial;
  if (enterFinite && sEnter >= sLo && sEnter <= sHi) {
    span = curveSpanAddEntry(span, tEnter);
  }
  if (exitFinite && sExit >= sLo && sExit <= sHi) {
    span = curveSpanAddExit(span, tExit);
  }
  return span;
}

// Span in local ray distance. The solid is ball0 U ball1 U frustum; the first
// entry into a union of convex pieces is the least entry of any piece, and
// since the solid is convex its exit is the greatest exit.
SHARED_FN CurveSpan curveLocalSpan(CurveSegment seg, CurveLocalRay ray) {
  Real3 axis = seg.p1 - seg.p0;
  Real len = length(axis);
  CurveSpan span = curveEmptySpan();
  if (len <= abs(seg.r1 - seg.r0)) {
    // One end ball contains the other (zero-length segments included).
    return seg.r0 >= seg.r1 ? curveBallSpan(Real3(Real(0)), seg.r0, ray, span)
                            : curveBallSpan(axis, seg.r1, ray, span);
  }
  span = curveBallSpan(Real3(Real(0)), seg.r0, ray, span);
  span = curveBallSpan(axis, seg.r1, ray, span);
  return curveConeSpan(seg, axis / len, len, ray, span);
}

SHARED_FN CurveSpan curveSegmentSpan(CurveSegment seg, CurveRay ray) {
  CurveLocalRay local = curveLocalRay(seg, ray);
  CurveSpan span = curveLocalSpan(seg, local);
  if (span.valid) {
    span.tEnter += local.tShift;
    span.tExit += local.tShift;
  }
  return span;
}

// A unit vector perpendicular to n (Duff et al. 2017), the tangent of a
// zero-length segment: it sees every ray side-on, so h stays defined.
SHARED_FN Real3 curvePerpendicular(Real3 n) {
  Real signZ = n.z >= Real(0) ? Real(1) : Real(-1);
  Real a = Real(-1) / (signZ + n.z);
  return Real3(Real(1) + signZ * n.x * n.x * a, signZ * n.x * n.y * a, -signZ * n.x);
}

// The signed offset h across the fibre (see "The offset h across the
// fibre" above) of a ray passing the axis through axisPoint along the unit
// tangent, with radius the fibre's radius there. Linear segment and cubic
// curve hits both measure h here.
SHARED_FN Real fibreOffset(Real3 rayOrigin, Real3 rayDir, Real3 axisPoint, Real3 tangent, Real radius) {
  Real3 across = cross(rayDir, tangent);
  Real across2 = dot(across, across);
  Real h = Real(0);
  if (across2 > REAL_EPSILON * REAL_EPSILON && radius > Real(0)) {
    h = clamp(dot(rayOrigin - axisPoint, across) / (sqrt(across2) * radius), Real(-1), Real(1));
  }
  return h;
}

// Closest entry into the segment's solid with tMin < t < tMax.
SHARED_FN CurveHit intersectCurveSegment(CurveSegment seg, uint segmentIndex, CurveRay ray, Real tMin, Real tMax) {
  CurveHit result = curveMiss();
  if (max(seg.r0, seg.r1) <= Real(0)) {
    return result;
  }
  CurveLocalRay local = curveLocalRay(seg, ray);
  CurveSpan span = curveLocalSpan(seg, local);
  Real t = local.tShift + span.tEnter;
  if (!span.valid || !(t > tMin && t < tMax)) {
    return result;
  }
  Real3 axis = seg.p1 - seg.p0;
  Real len = length(axis);
  Real3 tangent = len > Real(0) ? axis / len : curvePerpendicular(ray.dir);
  Real u;
  if (len <= abs(seg.r1 - seg.r0)) {
    u = seg.r0 >= seg.r1 ? Real(0) : Real(1);  // the ball that is the solid
  } else {
    Real3 hitLocal = local.origin + span.tEnter * local.dir;
    u = clamp(dot(hitLocal, tangent) / len, Real(0), Real(1));
  }
  Real radius = mix(seg.r0, seg.r1, u);
  result.hit = true;
  result.t = t;
  result.segment = segmentIndex;
  result.u = u;
  result.tangent = tangent;
  // local.origin is relative to p0, a point of the axis.
  result.h = fibreOffset(local.origin, local.dir, Real3(Real(0)), tangent, radius);
  return result;
}
