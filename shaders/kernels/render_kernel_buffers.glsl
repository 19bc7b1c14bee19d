// The buffers every wavefront render kernel (kernels/render_*.comp) binds,
// as kernels/render_kernel_records.glsl declares them, the scene accessors
// of scene_intersect.glsl and environment_map.glsl over them (the GPU twin
// of host/math/scene_access.h), and the path pool's loads and stores. Host
// side: host/render/gpu_renderer.cpp, which binds the same list to every
// kernel so one descriptor layout serves them all.
//
// Pool slots live for one chunk of (pixel, sample) pairs: slot
// s * pixelCount + i traces sample firstSample + s of the pixel at pass
// position firstPixel + i (pass_order.glsl).
//
// Include after glsl_prelude.glsl; this file includes the shared math.
#include "kernels/render_kernel_records.glsl"

layout(local_size_x_id = RENDER_LOCAL_SIZE_ID) in;
// The hair BVH's curve mode and cubic flattening, as trace_rays.comp.
layout(constant_id = RENDER_CURVE_MODE_ID) const uint CURVE_MODE = 0u;
layout(constant_id = RENDER_FLATTENING_MAX_DEPTH_ID) const uint FLATTENING_MAX_DEPTH = 5u;
layout(constant_id = RENDER_FLATTENING_TOLERANCE_ID) const float FLATTENING_TOLERANCE = 0.0625;
// The test hook of shared_math.glsl; 0 (no fault) folds away.
layout(constant_id = RENDER_FAULT_ID) const uint RENDER_FAULT = 0u;
#define RENDER_FAULT_DECLARED
// Integrator knobs fixed for a render (RenderSettings), so their branches fold.
layout(constant_id = RENDER_HAIR_EXPLICIT_LOBES_ID) const int HAIR_EXPLICIT_LOBES = 3;
layout(constant_id = RENDER_LIGHT_STRATEGY_ID) const uint LIGHT_STRATEGY = 0u;
// What the scene holds (FEATURE_* of scene_intersect.glsl, from the host's
// sceneFeaturesOf), so code for what it lacks folds away: the accessors
// below return 0 counts for absent primitive kinds, the one material or
// light type a scene uses as a constant (so the type switches fold), no
// tilt or absorption when no hair has any. The defaults are the general
// kernel, which has every feature.
layout(constant_id = RENDER_SCENE_FEATURES_ID) const uint SCENE_FEATURES = 31u;
layout(constant_id = RENDER_SOLE_MATERIAL_TYPE_ID) const int SOLE_MATERIAL_TYPE = -1;  // or MIXED_TYPES
layout(constant_id = RENDER_SOLE_LIGHT_TYPE_ID) const int SOLE_LIGHT_TYPE = -1;        // or MIXED_TYPES

#include "kernels/bvh_kernel_view.glsl"
#include "shared_math.glsl"
#include "shared_geometry.glsl"
#define BVH_NODES_BINDING RENDER_NODES_BINDING
#define SEGMENT_POINTS_BINDING RENDER_POINT_RADIUS_BINDING
#define SEGMENT_FIRST_POINT_BINDING RENDER_SEGMENT_FIRST_POINT_BINDING
#include "kernels/bvh_kernel_buffers.glsl"

struct RenderSceneView {
  BvhView hair;
  uint sphereCount;
  uint triangleCount;
  uint lightCount;
  uint environmentWidth;
  uint environmentHeight;
};

#include "shared_render.glsl"

layout(std430, binding = RENDER_CONSTANTS_BINDING) readonly buffer Constants { RenderConstantsRecord constants; };
layout(std430, binding = RENDER_HAIR_SHADING_BINDING) readonly buffer HairShadings { HairShadingRecord hairShadings[]; };
layout(std430, binding = RENDER_SPHERES_BINDING) readonly buffer Spheres { SphereRecord spheres[]; };
layout(std430, binding = RENDER_TRIANGLES_BINDING) readonly buffer Triangles { TriangleRecord triangles[]; };
layout(std430, binding = RENDER_LIGHTS_BINDING) readonly buffer Lights { LightRecord lights[]; };
layout(std430, binding = RENDER_MATERIALS_BINDING) readonly buffer Materials { MaterialRecord materials[]; };
layout(std430, binding = RENDER_ENVIRONMENT_TEXELS_BINDING) readonly buffer EnvironmentTexels {
  vec4 environmentTexels[];
};
layout(std430, binding = RENDER_ENVIRONMENT_ROW_CDF_BINDING) readonly buffer EnvironmentRowCdf {
  float environmentRowCdf[];
};
layout(std430, binding = RENDER_ENVIRONMENT_COLUMN_CDF_BINDING) readonly buffer EnvironmentColumnCdf {
  float environmentColumnCdf[];
};

// The path pool's and the shadow rays' arrays, from their field lists.
#define DECLARE_POOL_ARRAY(bindingIndex, array, Element) \
  layout(std430, binding = bindingIndex) buffer array##Array { Element array[]; };
#define DECLARE_POOL_VEC3_SCALAR(bindingIndex, array, vec3Field, scalarField) \
  DECLARE_POOL_ARRAY(bindingIndex, array, uvec4)
#define DECLARE_POOL_VEC3(bindingIndex, array, vec3Field) DECLARE_POOL_ARRAY(bindingIndex, array, uvec4)
#define DECLARE_POOL_UINT2(bindingIndex, array, xField, yField) DECLARE_POOL_ARRAY(bindingIndex, array, uvec2)
RENDER_PATH_POOL(DECLARE_POOL_VEC3_SCALAR, DECLARE_POOL_VEC3_SCALAR, DECLARE_POOL_VEC3, DECLARE_POOL_UINT2)
RENDER_SHADOW_POOL(DECLARE_POOL_VEC3_SCALAR, DECLARE_POOL_VEC3_SCALAR, DECLARE_POOL_VEC3, DECLARE_POOL_UINT2)

layout(std430, binding = RENDER_HITS_BINDING) buffer Hits { SurfaceHitRecord hits[]; };
// Two lists of poolSize slots, alternating by round: round r extends and
// shades list r % 2 and appends the survivors to the other.
layout(std430, binding = RENDER_PATH_QUEUES_BINDING) buffer PathQueues { uint pathQueues[]; };
layout(std430, binding = RENDER_SHADOW_QUEUE_BINDING) buffer ShadowQueue { uint shadowQueue[]; };
layout(std430, binding = RENDER_QUEUES_BINDING) buffer Queues { RenderQueueRecord queues[]; };
// Per pixel of the chunk: its samples' radiance summed, and the squared
// deviations from their mean summed (w unused); the host adds them to its
// double film.
layout(std430, binding = RENDER_CHUNK_SUMS_BINDING) buffer ChunkSums { vec4 chunkSum[]; };
layout(std430, binding = RENDER_CHUNK_SQUARED_DEVIATIONS_BINDING) buffer ChunkSquaredDeviations {
  vec4 chunkSquaredDeviation[];
};

layout(push_constant) uniform RenderPush { RenderPushRecord push; };

RenderSceneView renderSceneView() {
  RenderSceneView view;
  view.hair.nodeCount = (SCENE_FEATURES & FEATURE_HAIR) != 0u ? constants.nodeCount : 0u;
  view.hair.segmentCount = constants.segmentCount;
  view.hair.curveMode = CURVE_MODE;
  view.hair.cubicMaxDepth = FLATTENING_MAX_DEPTH;
  view.hair.cubicTolerance = FLATTENING_TOLERANCE;
  view.sphereCount = (SCENE_FEATURES & FEATURE_SPHERES) != 0u ? constants.sphereCount : 0u;
  view.triangleCount = (SCENE_FEATURES & FEATURE_TRIANGLES) != 0u ? constants.triangleCount : 0u;
  view.lightCount = constants.lightCount;
  view.environmentWidth = constants.environmentWidth;
  view.environmentHeight = constants.environmentHeight;
  return view;
}

RenderSettings renderSettings() {
  RenderSettings s;
  s.maxDepth = constants.maxDepth;
  s.rouletteStartDepth = constants.rouletteStartDepth;
  s.clampRadiance = constants.clampRadiance;
  s.seed = constants.seed;
  s.hairExplicitLobes = HAIR_EXPLICIT_LOBES;
  s.lightStrategy = LIGHT_STRATEGY;
  s.samplerKind = constants.samplerKind;
  s.pixelFilter = constants.pixelFilter;
  s.pixelFilterWidth = constants.pixelFilterWidth;
  return s;
}

PinholeCamera renderCamera() {
  PinholeCamera c;
  c.eye = constants.cameraEye.xyz;
  c.forward = constants.cameraForward.xyz;
  c.right = constants.cameraRight.xyz;
  c.up = constants.cameraUp.xyz;
  return c;
}

BvhView sceneHairBvh(RenderSceneView view) { return view.hair; }

HairShading sceneHairShadingAt(RenderSceneView view, uint segment) {
  HairShading s = hairShadingFromRecord(hairShadings[segment]);
  if ((SCENE_FEATURES & FEATURE_ABSORPTION) == 0u) s.sigmaA = vec3(0.0);
  return s;
}

uint sceneSphereCount(RenderSceneView view) { return view.sphereCount; }

SceneSphere sceneSphereAt(RenderSceneView view, uint index) { return sphereFromRecord(spheres[index]); }

uint sceneTriangleCount(RenderSceneView view) { return view.triangleCount; }

SceneTriangle sceneTriangleAt(RenderSceneView view, uint index) { return triangleFromRecord(triangles[index]); }

uint sceneLightCount(RenderSceneView view) { return view.lightCount; }

Light sceneLightAt(RenderSceneView view, uint index) {
  Light l = lightFromRecord(lights[index]);
  if (SOLE_LIGHT_TYPE != MIXED_TYPES) l.type = SOLE_LIGHT_TYPE;
  return l;
}

Material sceneMaterialAt(RenderSceneView view, uint index) {
  Material m = materialFromRecord(materials[index]);
  if (SOLE_MATERIAL_TYPE != MIXED_TYPES) m.type = SOLE_MATERIAL_TYPE;
  if ((SCENE_FEATURES & FEATURE_TILT) == 0u) m.alpha = 0.0;
  return m;
}

uint sceneEnvironmentWidth(RenderSceneView view) { return view.environmentWidth; }

uint sceneEnvironmentHeight(RenderSceneView view) { return view.environmentHeight; }

Real3 sceneEnvironmentTexel(RenderSceneView view, uint column, uint row) {
  return environmentTexels[row * view.environmentWidth + column].xyz;
}

Real sceneEnvironmentRowCdf(RenderSceneView view, uint index) { return environmentRowCdf[index]; }

Real sceneEnvironmentColumnCdf(RenderSceneView view, uint row, uint index) {
  return environmentColumnCdf[row * (view.environmentWidth + 1u) + index];
}

// Loads and stores of the pool's arrays, from their field lists: `state` is
// the PathState or ShadowRequest read or written.
// Each array is read once (one vector load) into `word`.
#define LOAD_POOL_VEC3_UINT(bindingIndex, array, vec3Field, uintField) \
  {                                                                     \
    uvec4 word = array[slot];                                           \
    state.vec3Field = uintBitsToFloat(word.xyz);                        \
    state.uintField = word.w;                                           \
  }
#define LOAD_POOL_VEC3_FLOAT(bindingIndex, array, vec3Field, floatField) \
  {                                                                       \
    uvec4 word = array[slot];                                             \
    state.vec3Field = uintBitsToFloat(word.xyz);                          \
    state.floatField = uintBitsToFloat(word.w);                           \
  }
#define LOAD_POOL_VEC3(bindingIndex, array, vec3Field) state.vec3Field = uintBitsToFloat(array[slot].xyz);
#define LOAD_POOL_UINT2(bindingIndex, array, xField, yField) \
  {                                                           \
    uvec2 word = array[slot];                                 \
    state.xField = word.x;                                    \
    state.yField = word.y;                                    \
  }
#define STORE_POOL_VEC3_UINT(bindingIndex, array, vec3Field, uintField) \
  array[slot] = uvec4(floatBitsToUint(state.vec3Field), state.uintField);
#define STORE_POOL_VEC3_FLOAT(bindingIndex, array, vec3Field, floatField) \
  array[slot] = uvec4(floatBitsToUint(state.vec3Field), floatBitsToUint(state.floatField));
#define STORE_POOL_VEC3(bindingIndex, array, vec3Field) array[slot] = uvec4(floatBitsToUint(state.vec3Field), 0u);
#define STORE_POOL_UINT2(bindingIndex, array, xField, yField) array[slot] = uvec2(state.xField, state.yField);

PathState loadPathState(uint slot) {
  PathState state;
  RENDER_PATH_POOL(LOAD_POOL_VEC3_UINT, LOAD_POOL_VEC3_FLOAT, LOAD_POOL_VEC3, LOAD_POOL_UINT2)
  return state;
}

void storePathState(uint slot, PathState state) {
  RENDER_PATH_POOL(STORE_POOL_VEC3_UINT, STORE_POOL_VEC3_FLOAT, STORE_POOL_VEC3, STORE_POOL_UINT2)
}

SurfaceHit loadSurfaceHit(uint slot) {
  SurfaceHitRecord r = hits[slot];
  SurfaceHit h;
  h.kind = r.kind;
  h.t = r.positionT.w;
  h.primitive = r.primitive;
  h.position = r.positionT.xyz;
  h.direction = r.directionH.xyz;
  h.h = r.directionH.w;
  h.material = r.material;
  h.light = r.light;
  h.sigmaA = r.sigmaA.xyz;
  return h;
}

void storeSurfaceHit(uint slot, SurfaceHit h) {
  hits[slot].positionT = vec4(h.position, h.t);
  hits[slot].directionH = vec4(h.direction, h.h);
  hits[slot].sigmaA = vec4(h.sigmaA, 0.0);
  hits[slot].kind = h.kind;
  hits[slot].primitive = h.primitive;
  hits[slot].material = h.material;
  hits[slot].light = h.light;
}

// Only requested shadow rays are stored (and queued).
ShadowRequest loadShadowRequest(uint slot) {
  ShadowRequest state;
  state.requested = true;
  RENDER_SHADOW_POOL(LOAD_POOL_VEC3_UINT, LOAD_POOL_VEC3_FLOAT, LOAD_POOL_VEC3, LOAD_POOL_UINT2)
  return state;
}

void storeShadowRequest(uint slot, ShadowRequest state) {
  RENDER_SHADOW_POOL(STORE_POOL_VEC3_UINT, STORE_POOL_VEC3_FLOAT, STORE_POOL_VEC3, STORE_POOL_UINT2)
}

// The pool slot of the index-th path queued for this round.
uint queuedPathSlot(uint index) { return pathQueues[(push.round % 2u) * constants.poolSize + index]; }
