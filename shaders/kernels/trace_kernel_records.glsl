// What trace_rays.comp and its host (host/geometry/trace.cpp) agree on,
// declared once in the shared GLSL subset that both compile:
// specialization-constant ids, bindings, the ray, hit and push-constant
// records (std430; host/geometry/trace.h checks the C++ layout).
#ifndef TRACE_KERNEL_RECORDS_GLSL
#define TRACE_KERNEL_RECORDS_GLSL

const uint TRACE_LOCAL_SIZE_ID = 0u;
const uint TRACE_ANY_HIT_ID = 1u;
const uint TRACE_CURVE_MODE_ID = 2u;
const uint TRACE_FLATTENING_MAX_DEPTH_ID = 3u;
const uint TRACE_FLATTENING_TOLERANCE_ID = 4u;

const uint TRACE_NODES_BINDING = 0u;
const uint TRACE_POINT_RADIUS_BINDING = 1u;
const uint TRACE_SEGMENT_FIRST_POINT_BINDING = 2u;
const uint TRACE_RAYS_BINDING = 3u;
const uint TRACE_HITS_BINDING = 4u;
const uint TRACE_BINDING_COUNT = 5u;

// Hits have tMin < t < tMax; a ray continuing from a hit passes the hit
// segment as ignoreSegment (bvh_traverse.glsl, "Continuing rays").
struct TraceRayRecord {
  vec3 origin;
  float tMin;
  vec3 dir;  // unit length
  float tMax;
  uint ignoreSegment;  // CURVE_NO_SEGMENT, or the segment the ray leaves
  uint reserved[3];
};

struct TraceHitRecord {
  float t;       // FLT_MAX for a miss
  uint segment;  // CURVE_NO_SEGMENT for a miss
  float u;       // along the segment (curve)
  float h;       // across the fibre, [-1, 1]
};

struct TracePushRecord {
  uint rayCount;
  uint nodeCount;
  uint segmentCount;
};

#endif
