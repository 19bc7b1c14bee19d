// Buffers and accessors of the BVH kernels over the records of
// geometry/bvh_records.glsl (the C++ accessors over the same records are
// host/math/geometry_access.h). Include after shared_geometry.glsl.
// A kernel that traverses defines BVH_NODES_BINDING first; it then gets
// bvhNodeAt over a read-only wide-node buffer there.
// A kernel that reads segments defines SEGMENT_POINTS_BINDING and
// SEGMENT_FIRST_POINT_BINDING first; it then gets bvhSegmentAt,
// bvhCubicCurveAt and bvhSegmentFirstPointAt over those buffers. The points
// buffer holds what the view's curve mode reads: for linear segments one
// vec4 per strand point, for cubic curves four Bezier control points per
// curve (host/geometry/cubic_curves.h HairCurves). The node and point
// arrays are model arrays (model_arrays.glsl).
#ifndef BVH_KERNEL_BUFFERS_GLSL
#define BVH_KERNEL_BUFFERS_GLSL

#include "kernels/model_arrays.glsl"

#include "geometry/bvh_records.glsl"

BvhNodeRecord bvhNodeRecordFrom(BvhWideNode node) {
  BvhNodeRecord record;
  record.origin = node.origin;
  record.scaleExponents = node.scaleExponents;
  record.quantLo = node.quantLo;
  record.reserved0 = 0u;
  record.quantHi = node.quantHi;
  record.reserved1 = 0u;
  record.child = uvec4(node.child[0], node.child[1], node.child[2], node.child[3]);
  return record;
}

const uint BVH_NO_PARENT = 0xFFFFFFFFu;

// Floats as uints whose unsigned order is the floats' order (sign bit
// flipped for positives, all bits for negatives), so atomicMin/atomicMax on
// uints reduce floats. 0xFFFFFFFF and 0 are the identities of min and max.
uint orderedUintFromFloat(float value) {
  uint bits = floatBitsToUint(value);
  return (bits & 0x80000000u) != 0u ? ~bits : bits | 0x80000000u;
}

float floatFromOrderedUint(uint ordered) {
  return uintBitsToFloat((ordered & 0x80000000u) != 0u ? ordered & 0x7FFFFFFFu : ~ordered);
}

#ifdef BVH_BINARY_NODES_BINDING
// The build's binary nodes read as four uvec4 words each (vector loads, as
// for the wide nodes below), for the collapse's bvhBinaryNodeAt.
MODEL_ARRAY(BVH_BINARY_NODES_BINDING, readonly, uvec4, binaryNodeWords)

BvhBinaryNode bvhBinaryNodeAt(BinaryBvhView view, uint nodeIndex) {
  uvec4 lo0 = binaryNodeWords.at[4u * nodeIndex];
  uvec4 hi0 = binaryNodeWords.at[4u * nodeIndex + 1u];
  uvec4 lo1 = binaryNodeWords.at[4u * nodeIndex + 2u];
  uvec4 hi1 = binaryNodeWords.at[4u * nodeIndex + 3u];
  BvhBinaryNode node;
  node.box[0].lo = uintBitsToFloat(lo0.xyz);
  node.box[0].hi = uintBitsToFloat(hi0.xyz);
  node.box[1].lo = uintBitsToFloat(lo1.xyz);
  node.box[1].hi = uintBitsToFloat(hi1.xyz);
  node.child[0] = lo0.w;
  node.child[1] = hi0.w;
  return node;
}
#endif

#ifdef BVH_NODES_BINDING
// Read as four uvec4 words (BvhNodeRecord's layout): vector loads, much
// faster than the member-by-member loads of the struct on lavapipe; texel
// fetches in a MODEL_READS_TEXEL build (model_arrays.glsl).
MODEL_WORD_ARRAY(BVH_NODES_BINDING, nodeWord)

BvhWideNode bvhNodeAt(BvhView view, uint nodeIndex) {
  uvec4 header = nodeWord(4u * nodeIndex);
  uvec4 quantLo = nodeWord(4u * nodeIndex + 1u);
  uvec4 quantHi = nodeWord(4u * nodeIndex + 2u);
  uvec4 child = nodeWord(4u * nodeIndex + 3u);
  BvhWideNode node;
  node.origin = uintBitsToFloat(header.xyz);
  node.scaleExponents = header.w;
  node.quantLo = quantLo.xyz;
  node.quantHi = quantHi.xyz;
  for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
    node.child[slot] = child[slot];
  }
  return node;
}
#endif

#ifdef SEGMENT_POINTS_BINDING
// xyz = point (or control point), w = radius
MODEL_ARRAY(SEGMENT_POINTS_BINDING, readonly, vec4, pointRadius)
layout(std430, binding = SEGMENT_FIRST_POINT_BINDING) readonly buffer SegmentFirstPoints {
  uint segmentFirstPoint[];
};

CurveSegment bvhSegmentAt(BvhView view, uint segmentIndex) {
  uint first = segmentFirstPoint[segmentIndex];
  vec4 a = pointRadius.at[first];
  vec4 b = pointRadius.at[first + 1u];
  CurveSegment segment;
  segment.p0 = a.xyz;
  segment.r0 = a.w;
  segment.p1 = b.xyz;
  segment.r1 = b.w;
  return segment;
}

// Curve i's record: pointRadius[4 i .. 4 i + 3], 64 bytes.
CubicCurve bvhCubicCurveAt(BvhView view, uint segmentIndex) {
  CubicCurve curve;
  for (uint i = 0u; i < 4u; ++i) {
    curve.control[i] = pointRadius.at[4u * segmentIndex + i];
  }
  return curve;
}

uint bvhSegmentFirstPointAt(BvhView view, uint segmentIndex) {
  return segmentFirstPoint[segmentIndex];
}

// The build's view of the curves: no nodes, no flattening (a curve's and a
// piece's box hold every flattening).
BvhView lbvhCurvesView(uint segmentCount, uint curveMode) {
  BvhView view;
  view.nodeCount = 0u;
  view.segmentCount = segmentCount;
  view.curveMode = curveMode;
  view.cubicMaxDepth = 0u;
  view.cubicTolerance = 0.0;
  return view;
}
#endif

#endif
