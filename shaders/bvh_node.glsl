// Boxes and BVH nodes (shared GLSL/C++ math, see docs/conventions.md).
//
// Node layout. A tree over N segments has N - 1 internal nodes (Karras
// 2012; root = node 0) and the segments themselves as leaves. A node holds
// its two children: their indices, with BVH_LEAF_BIT set for a segment,
// and their boxes, so one node read tests both children. In a buffer a node
// is 64 bytes (std430, host/geometry/lbvh.h BvhNodeRecord):
//   vec3 lo0, uint child0 | vec3 hi0, uint child1 |
//   vec3 lo1, uint parent | vec3 hi1, uint reserved.
// A tree of one segment is one node whose second child is BVH_NO_CHILD.

struct Aabb {
  Real3 lo;
  Real3 hi;
};

struct BvhNode {
  Aabb box[2];
  uint child[2];
};

const uint BVH_LEAF_BIT = 0x80000000u;
const uint BVH_NO_CHILD = 0xFFFFFFFFu;

SHARED_FN Aabb aabbEmpty() {
  Aabb box;
  box.lo = Real3(REAL_MAX);
  box.hi = Real3(-REAL_MAX);
  return box;
}

SHARED_FN Aabb aabbUnion(Aabb a, Aabb b) {
  Aabb box;
  box.lo = min(a.lo, b.lo);
  box.hi = max(a.hi, b.hi);
  return box;
}

SHARED_FN bool aabbContains(Aabb outer, Aabb inner) {
  return all(lessThanEqual(outer.lo, inner.lo)) && all(lessThanEqual(inner.hi, outer.hi));
}

// Box of a segment's solid (both end balls), widened by a few ulps of its
// coordinates so that hits the intersector finds within its rounding error
// of the surface still lie inside.
SHARED_FN Aabb curveSegmentBounds(CurveSegment seg) {
  Aabb box;
  box.lo = min(seg.p0 - Real3(seg.r0), seg.p1 - Real3(seg.r1));
  box.hi = max(seg.p0 + Real3(seg.r0), seg.p1 + Real3(seg.r1));
  Real3 pad = Real(4) * REAL_EPSILON * max(abs(box.lo), abs(box.hi));
  box.lo -= pad;
  box.hi += pad;
  return box;
}
