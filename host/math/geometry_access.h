// Host definitions of the shared geometry's buffer accessors. No include
// guard: host/math/shader_math.h includes this once per precision,
// after shared_geometry.glsl, inside hairvk::f32 / hairvk::f64. A kernel
// defines the same functions over its bound buffers
// (shaders/kernels/bvh_kernel_buffers.glsl). Where HAIRVK_COUNTING_TRAVERSAL is
// defined (host/geometry/traversal_counts.cpp) the node and primitive reads
// also call countNodeVisit and countPrimitiveRead.

SHARED_FN uint sortedKeyAt(SortedKeysView keys, uint index) {
  return keys.keys[index];
}

SHARED_FN BvhBinaryNode bvhBinaryNodeAt(BinaryBvhView view, uint nodeIndex) {
  const ::hairvk::BvhBinaryNodeRecord& record = view.nodes[nodeIndex];
  BvhBinaryNode node;
  node.box[0].lo = Real3(record.lo0);
  node.box[0].hi = Real3(record.hi0);
  node.box[1].lo = Real3(record.lo1);
  node.box[1].hi = Real3(record.hi1);
  node.child[0] = record.child0;
  node.child[1] = record.child1;
  return node;
}

SHARED_FN BvhWideNode bvhNodeAt(BvhView view, uint nodeIndex) {
#ifdef HAIRVK_COUNTING_TRAVERSAL
  countNodeVisit();
#endif
  const ::hairvk::BvhNodeRecord& record = view.nodes[nodeIndex];
  BvhWideNode node;
  node.origin = Real3(record.origin);
  node.scaleExponents = record.scaleExponents;
  node.quantLo = record.quantLo;
  node.quantHi = record.quantHi;
  for (uint slot = 0; slot < BVH_WIDTH; ++slot) node.child[slot] = record.child[slot];
  return node;
}

SHARED_FN CurveSegment bvhSegmentAt(BvhView view, uint segmentIndex) {
#ifdef HAIRVK_COUNTING_TRAVERSAL
  countPrimitiveRead();
#endif
  const uint first = view.segmentFirstPoint[segmentIndex];
  const glm::vec4 a = view.pointRadius[first];
  const glm::vec4 b = view.pointRadius[first + 1];
  CurveSegment segment;
  segment.p0 = Real3(a.x, a.y, a.z);
  segment.r0 = Real(a.w);
  segment.p1 = Real3(b.x, b.y, b.z);
  segment.r1 = Real(b.w);
  return segment;
}

// Curve i's record: pointRadius[4 i .. 4 i + 3].
SHARED_FN CubicCurve bvhCubicCurveAt(BvhView view, uint segmentIndex) {
#ifdef HAIRVK_COUNTING_TRAVERSAL
  countPrimitiveRead();
#endif
  CubicCurve curve;
  for (uint i = 0; i < 4; ++i) curve.control[i] = Real4(view.pointRadius[4 * std::size_t(segmentIndex) + i]);
  return curve;
}

SHARED_FN uint bvhSegmentFirstPointAt(BvhView view, uint segmentIndex) {
  return view.segmentFirstPoint[segmentIndex];
}
