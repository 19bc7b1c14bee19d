// Boxes and BVH nodes (shared GLSL/C++ math, see docs/conventions.md).
//
// Two trees. The build makes a binary Karras tree (bvh_build.glsl): over N
// segments, N - 1 internal nodes (root = node 0), the segments themselves
// as leaves, each node holding its two children's indices (BVH_LEAF_BIT set
// for a segment) and boxes. The build then collapses it into the tree the
// traversal reads: BVH_WIDTH-wide nodes with compressed child boxes, in the
// manner of Ylitie et al. 2017 ("Efficient incoherent ray traversal on GPUs
// through compressed wide BVHs"), with 4 children and 8-bit boxes.
//
// Wide node layout, 64 bytes (std430, host/geometry/lbvh.h BvhNodeRecord):
//   vec3 origin, uint scaleExponents | uvec3 quantLo, uint 0 |
//   uvec3 quantHi, uint 0 | uvec4 child.
// Child slot i's box is origin + q * step per axis, q the byte i of
// quantLo (low corner) or quantHi (high corner) of that axis, and step =
// 2^(e - 127) with e the axis' byte of scaleExponents (x in the low byte).
// Unused slots hold BVH_NO_CHILD, after the used ones; a tree of one
// segment is one node with one child.

struct Aabb {
  Real3 lo;
  Real3 hi;
};

struct BvhBinaryNode {
  Aabb box[2];
  uint child[2];
};

const uint BVH_WIDTH = 4u;

// A wide node's children before encoding: slots [0, count) used.
struct BvhWideChildren {
  uint count;
  uint child[BVH_WIDTH];
  Aabb box[BVH_WIDTH];
};

struct BvhWideNode {
  Real3 origin;
  uint scaleExponents;
  uvec3 quantLo;
  uvec3 quantHi;
  uint child[BVH_WIDTH];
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

// Half the surface area: what the collapse compares (bvh_build.glsl).
SHARED_FN Real aabbHalfArea(Aabb box) {
  Real3 d = max(box.hi - box.lo, Real3(Real(0)));
  return d.x * d.y + d.y * d.z + d.z * d.x;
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

// Quantisation (encoding runs in float, as the GPU build does, so both
// builds write the same bytes). An axis' step is the least power of two
// 2^s with 253 steps covering the node's extent, but no finer than 2^-21 of
// its largest coordinate magnitude (4 ulps), so decoding origin + q * step
// (exact product, one rounded sum) errs by under an eighth of a step. Each
// corner is rounded outwards, then moved out a step at a time while its
// decoded value (bvhWideChildBox in float) does not hold the child's; the
// 2 spare steps keep the high corner's byte within 255.
const uint BVH_QUANT_BIAS = 127u;

SHARED_FN float bvhPowerOfTwo(int exponent) {
  return uintBitsToFloat(uint(exponent + int(BVH_QUANT_BIAS)) << 23u);
}

SHARED_FN int bvhFloatExponent(float x) {
  return int((floatBitsToUint(x) >> 23u) & 0xFFu) - int(BVH_QUANT_BIAS);
}

SHARED_FN uint bvhQuantExponent(float extent, float magnitude) {
  int exponent = max(bvhFloatExponent(extent) - 7, bvhFloatExponent(magnitude) - 21);
  exponent = clamp(exponent, -100, 117);
  if (float(253) * bvhPowerOfTwo(exponent) < extent) {
    exponent += 1;
  }
  return uint(exponent + int(BVH_QUANT_BIAS));
}

SHARED_FN uint bvhQuantByte(uvec3 word, uint axis, uint slot) {
  return (word[axis] >> (8u * slot)) & 0xFFu;
}

// Loops run over all BVH_WIDTH slots (unused ones as empty boxes, which
// encode as lo 255, hi 0), so that they unroll and the slot arrays stay in
// registers rather than in per-invocation memory.
SHARED_FN BvhWideNode bvhEncodeWideNode(BvhWideChildren children) {
  Aabb box[BVH_WIDTH];
  Aabb bounds = aabbEmpty();
  for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
    box[slot] = slot < children.count ? children.box[slot] : aabbEmpty();
    bounds = aabbUnion(bounds, box[slot]);
  }
  vec3 origin = vec3(bounds.lo);
  vec3 extent = vec3(bounds.hi) - origin;
  vec3 magnitude = max(abs(origin), abs(vec3(bounds.hi)));
  BvhWideNode node;
  node.origin = Real3(origin);
  node.scaleExponents = 0u;
  node.quantLo = uvec3(0u);
  node.quantHi = uvec3(0u);
  for (uint axis = 0u; axis < 3u; ++axis) {
    uint biased = bvhQuantExponent(extent[axis], magnitude[axis]);
    node.scaleExponents |= biased << (8u * axis);
    float inverseStep = bvhPowerOfTwo(int(BVH_QUANT_BIAS) - int(biased));
    float step = bvhPowerOfTwo(int(biased) - int(BVH_QUANT_BIAS));
    for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
      float lo = float(box[slot].lo[axis]);
      float hi = float(box[slot].hi[axis]);
      float qLo = clamp(floor((lo - origin[axis]) * inverseStep), float(0), float(255));
      float qHi = clamp(ceil((hi - origin[axis]) * inverseStep), float(0), float(255));
      while (qLo > float(0) && origin[axis] + qLo * step > lo) {
        qLo -= float(1);
      }
      while (qHi < float(255) && origin[axis] + qHi * step < hi) {
        qHi += float(1);
      }
      node.quantLo[axis] |= uint(qLo) << (8u * slot);
      node.quantHi[axis] |= uint(qHi) << (8u * slot);
    }
  }
  for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
    node.child[slot] = slot < children.count ? children.child[slot] : BVH_NO_CHILD;
  }
  return node;
}

SHARED_FN Real3 bvhWideStep(BvhWideNode node) {
  Real3 step;
  for (uint axis = 0u; axis < 3u; ++axis) {
    step[axis] = Real(bvhPowerOfTwo(int((node.scaleExponents >> (8u * axis)) & 0xFFu) - int(BVH_QUANT_BIAS)));
  }
  return step;
}

// Slot `slot`'s box as the traversal bounds it.
SHARED_FN Aabb bvhWideChildBox(BvhWideNode node, uint slot) {
  Real3 step = bvhWideStep(node);
  Aabb box;
  for (uint axis = 0u; axis < 3u; ++axis) {
    box.lo[axis] = node.origin[axis] + Real(bvhQuantByte(node.quantLo, axis, slot)) * step[axis];
    box.hi[axis] = node.origin[axis] + Real(bvhQuantByte(node.quantHi, axis, slot)) * step[axis];
  }
  return box;
}
