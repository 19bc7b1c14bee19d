// What the wavefront render kernels and their host
// (host/render/gpu_renderer.cpp) must agree on, declared once in the shared
// GLSL subset that both compile: the specialization-constant ids, the
// binding of every buffer, the records of the constants, the queues, the
// push constants and the stored hits, and the path pool's field lists, from
// which the kernels' arrays, loads and stores
// (render_kernel_buffers.glsl) and the host's buffer sizes follow. The
// C++ side checks the records' std430 layout.
#ifndef RENDER_KERNEL_RECORDS_GLSL
#define RENDER_KERNEL_RECORDS_GLSL

// Specialization-constant ids.
const uint RENDER_LOCAL_SIZE_ID = 0u;
const uint RENDER_CURVE_MODE_ID = 1u;
const uint RENDER_FLATTENING_MAX_DEPTH_ID = 2u;
const uint RENDER_FLATTENING_TOLERANCE_ID = 3u;
const uint RENDER_FAULT_ID = 4u;
const uint RENDER_HAIR_EXPLICIT_LOBES_ID = 5u;
const uint RENDER_LIGHT_STRATEGY_ID = 6u;
const uint RENDER_SCENE_FEATURES_ID = 7u;
const uint RENDER_SOLE_MATERIAL_TYPE_ID = 8u;
const uint RENDER_SOLE_LIGHT_TYPE_ID = 9u;

// Bindings, one descriptor set for every render kernel. The hair BVH's
// three come first, as the BVH build leaves them.
const uint RENDER_NODES_BINDING = 0u;
const uint RENDER_POINT_RADIUS_BINDING = 1u;
const uint RENDER_SEGMENT_FIRST_POINT_BINDING = 2u;
// Read-only: the constants and the scene's records.
const uint RENDER_CONSTANTS_BINDING = 3u;
const uint RENDER_HAIR_SHADING_BINDING = 4u;
const uint RENDER_SPHERES_BINDING = 5u;
const uint RENDER_TRIANGLES_BINDING = 6u;
const uint RENDER_LIGHTS_BINDING = 7u;
const uint RENDER_MATERIALS_BINDING = 8u;
const uint RENDER_ENVIRONMENT_TEXELS_BINDING = 9u;
const uint RENDER_ENVIRONMENT_ROW_CDF_BINDING = 10u;
const uint RENDER_ENVIRONMENT_COLUMN_CDF_BINDING = 11u;
// The path pool (RENDER_PATH_POOL below) and a chunk's queues and sums.
const uint RENDER_PATH_ORIGIN_DEPTH_BINDING = 12u;
const uint RENDER_PATH_DIRECTION_PDF_BINDING = 13u;
const uint RENDER_PATH_THROUGHPUT_FLAGS_BINDING = 14u;
const uint RENDER_PATH_RADIANCE_IGNORE_BINDING = 15u;
const uint RENDER_PATH_PIXEL_SAMPLE_BINDING = 16u;
const uint RENDER_HITS_BINDING = 17u;
const uint RENDER_SHADOW_ORIGIN_TMAX_BINDING = 18u;
const uint RENDER_SHADOW_DIRECTION_IGNORE_BINDING = 19u;
const uint RENDER_SHADOW_CONTRIBUTION_BINDING = 20u;
const uint RENDER_PATH_QUEUES_BINDING = 21u;
const uint RENDER_SHADOW_QUEUE_BINDING = 22u;
const uint RENDER_QUEUES_BINDING = 23u;
const uint RENDER_CHUNK_SUMS_BINDING = 24u;
const uint RENDER_CHUNK_SQUARED_DEVIATIONS_BINDING = 25u;
const uint RENDER_BINDING_COUNT = 26u;

struct RenderConstantsRecord {
  vec4 cameraEye;  // w unused, as for the other camera vectors
  vec4 cameraForward;
  vec4 cameraRight;
  vec4 cameraUp;
  uint nodeCount;
  uint segmentCount;
  uint sphereCount;
  uint triangleCount;
  uint lightCount;
  uint environmentWidth;
  uint environmentHeight;
  uint poolSize;
  uint filmWidth;
  uint filmHeight;
  uint maxDepth;
  uint rouletteStartDepth;
  uint seed;
  float clampRadiance;
  uint samplerKind;
  uint pixelFilter;
  float pixelFilterWidth;
  uint reserved0;
  uint reserved1;
  uint reserved2;
};

// One bounce round's queues: the indirect dispatch arguments and length of
// the paths to extend and shade, then of the shadow rays to connect. The
// kernels that append raise the group counts with atomicMax, so no extra
// dispatch turns counts into arguments.
struct RenderQueueRecord {
  uint pathGroupsX;
  uint pathGroupsY;
  uint pathGroupsZ;
  uint pathCount;
  uint shadowGroupsX;
  uint shadowGroupsY;
  uint shadowGroupsZ;
  uint shadowCount;
};

// What one dispatch of a chunk works on.
struct RenderPushRecord {
  uint firstPixel;  // a pass position (render/pass_order.glsl)
  uint pixelCount;
  uint firstSample;
  uint sampleCount;
  uint round;
  uint pixelOrder;  // passPixel's order of the pass's pixels
};

// A path's closest hit, from render_extend to render_shade.
struct SurfaceHitRecord {
  vec4 positionT;   // xyz position, w t
  vec4 directionH;  // xyz direction, w h
  vec4 sigmaA;      // w unused
  int kind;
  uint primitive;
  uint material;
  uint light;
};

// The path pool, structure of arrays: one array per pair of fields of
// PathState (render/path_shade.glsl), indexed by pool slot, so a kernel
// reads only the fields it uses. Each array holds 16 bytes a slot (8 for
// POOL_UINT2): a Real3 field and a scalar one, the floats as their bits, so
// no NaN pattern passes through a float. The list names, for each array,
// its binding, its name and its fields; expand it with four macros, one
// per kind of array: POOL_VEC3_UINT(binding, array, vec3Field, uintField),
// POOL_VEC3_FLOAT(binding, array, vec3Field, floatField),
// POOL_VEC3(binding, array, vec3Field) (w unused) and
// POOL_UINT2(binding, array, xField, yField).
#define RENDER_PATH_POOL(POOL_VEC3_UINT, POOL_VEC3_FLOAT, POOL_VEC3, POOL_UINT2)                       \
  POOL_VEC3_UINT(RENDER_PATH_ORIGIN_DEPTH_BINDING, pathOriginDepth, origin, depth)                     \
  POOL_VEC3_FLOAT(RENDER_PATH_DIRECTION_PDF_BINDING, pathDirectionPdf, dir, bsdfPdf)                   \
  POOL_VEC3_UINT(RENDER_PATH_THROUGHPUT_FLAGS_BINDING, pathThroughputFlags, throughput, flags)         \
  POOL_VEC3_UINT(RENDER_PATH_RADIANCE_IGNORE_BINDING, pathRadianceIgnore, radiance, ignorePrimitive)   \
  POOL_UINT2(RENDER_PATH_PIXEL_SAMPLE_BINDING, pathPixelSample, pixel, sampleIndex)
// The shadow rays render_shade requests (ShadowRequest), the same way.
#define RENDER_SHADOW_POOL(POOL_VEC3_UINT, POOL_VEC3_FLOAT, POOL_VEC3, POOL_UINT2)                     \
  POOL_VEC3_FLOAT(RENDER_SHADOW_ORIGIN_TMAX_BINDING, shadowOriginTMax, origin, tMax)                   \
  POOL_VEC3_UINT(RENDER_SHADOW_DIRECTION_IGNORE_BINDING, shadowDirectionIgnore, dir, ignorePrimitive)  \
  POOL_VEC3(RENDER_SHADOW_CONTRIBUTION_BINDING, shadowContribution, contribution)

#endif
