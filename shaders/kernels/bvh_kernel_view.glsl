// The views the shared geometry reads a kernel's buffers through
// (bvh_build.glsl, bvh_traverse.glsl), kernel side only: sizes and
// settings, no arrays; the accessors of bvh_kernel_buffers.glsl read the
// bound buffers. The C++ twins, which also point at the arrays, are in
// host/geometry/lbvh.h. Include after glsl_prelude.glsl and before
// shared_geometry.glsl; a kernel that traverses fills every field (the
// curve settings from its specialization constants, see trace_rays.comp).
struct BvhView {
  uint nodeCount;
  uint segmentCount;
  uint curveMode;       // BVH_CURVE_LINEAR or BVH_CURVE_CUBIC (bvh_traverse.glsl)
  uint cubicMaxDepth;   // cubic flattening (CubicFlattening), unused for linear
  float cubicTolerance;
};
struct SortedKeysView {
  uint count;
};
struct BinaryBvhView {
  uint nodeCount;
};
