#version 450
#extension GL_GOOGLE_include_directive : require
// One traversal per ray through the shared BVH traversal
// (bvh_traverse.glsl): the closest hit, or with TRACE_ANY_HIT any hit (the
// first found, not necessarily the closest: shadow rays). Records as in
// host/geometry/trace.h.
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const bool TRACE_ANY_HIT = false;
// The BVH's leaves (bvh_traverse.glsl "Curve modes") and, for cubic
// curves, their flattening (CubicFlattening); constants, so the mode branch
// folds away.
layout(constant_id = 2) const uint CURVE_MODE = 0u;
layout(constant_id = 3) const uint FLATTENING_MAX_DEPTH = 5u;
layout(constant_id = 4) const float FLATTENING_TOLERANCE = 0.0625;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#define BVH_NODES_BINDING 0
#define SEGMENT_POINTS_BINDING 1
#define SEGMENT_FIRST_POINT_BINDING 2
#include "kernels/bvh_kernel_buffers.glsl"

struct TraceRayRecord {
  vec3 origin;
  float tMin;
  vec3 dir;  // unit length
  float tMax;
  uint ignoreSegment;  // CURVE_NO_SEGMENT, or the segment the ray leaves
  uint reserved[3];
};

struct TraceHitRecord {
  float t;
  uint segment;  // CURVE_NO_SEGMENT for a miss
  float u;
  float h;
};

layout(std430, binding = 3) readonly buffer Rays { TraceRayRecord rays[]; };
layout(std430, binding = 4) writeonly buffer Hits { TraceHitRecord hits[]; };
layout(push_constant) uniform Push {
  uint rayCount;
  uint nodeCount;
  uint segmentCount;
};

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= rayCount) {
    return;
  }
  BvhView view;
  view.nodeCount = nodeCount;
  view.segmentCount = segmentCount;
  view.curveMode = CURVE_MODE;
  view.cubicMaxDepth = FLATTENING_MAX_DEPTH;
  view.cubicTolerance = FLATTENING_TOLERANCE;
  TraceRayRecord record = rays[index];
  CurveRay ray;
  ray.origin = record.origin;
  ray.dir = record.dir;
  CurveHit hit = bvhTraverse(view, ray, record.tMin, record.tMax, record.ignoreSegment, TRACE_ANY_HIT);
  hits[index].t = hit.t;
  hits[index].segment = hit.segment;
  hits[index].u = hit.u;
  hits[index].h = hit.h;
}
