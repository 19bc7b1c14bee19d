#version 450
#extension GL_GOOGLE_include_directive : require
// One traversal per ray through the shared BVH traversal
// (bvh_traverse.glsl): the closest hit, or with TRACE_ANY_HIT any hit (the
// first found, not necessarily the closest: shadow rays). Records, ids and
// bindings: trace_kernel_records.glsl.
#include "kernels/trace_kernel_records.glsl"

layout(local_size_x_id = TRACE_LOCAL_SIZE_ID) in;
layout(constant_id = TRACE_ANY_HIT_ID) const bool TRACE_ANY_HIT = false;
// The BVH's leaves (bvh_traverse.glsl "Curve modes") and, for cubic
// curves, their flattening (CubicFlattening); constants, so the mode branch
// folds away.
layout(constant_id = TRACE_CURVE_MODE_ID) const uint CURVE_MODE = 0u;
layout(constant_id = TRACE_FLATTENING_MAX_DEPTH_ID) const uint FLATTENING_MAX_DEPTH = 5u;
layout(constant_id = TRACE_FLATTENING_TOLERANCE_ID) const float FLATTENING_TOLERANCE = 0.0625;

#include "common/glsl_prelude.glsl"
#include "kernels/bvh_kernel_view.glsl"
#include "shared_geometry.glsl"
#define BVH_NODES_BINDING TRACE_NODES_BINDING
#define SEGMENT_POINTS_BINDING TRACE_POINT_RADIUS_BINDING
#define SEGMENT_FIRST_POINT_BINDING TRACE_SEGMENT_FIRST_POINT_BINDING
#include "kernels/bvh_kernel_buffers.glsl"

layout(std430, binding = TRACE_RAYS_BINDING) readonly buffer Rays { TraceRayRecord rays[]; };
layout(std430, binding = TRACE_HITS_BINDING) writeonly buffer Hits { TraceHitRecord hits[]; };
layout(push_constant) uniform TracePush { TracePushRecord push; };

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= push.rayCount) {
    return;
  }
  BvhView view;
  view.nodeCount = push.nodeCount;
  view.segmentCount = push.segmentCount;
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
