// The buffers every wavefront render kernel (shaders/render_*.comp) binds,
// the scene accessors of scene_intersect.glsl and environment_map.glsl over
// them (the GPU twin of host/math/scene_access.h), and the path pool's
// loads and stores. Host side: host/render/gpu_renderer.cpp, which binds
// the same list to every kernel so one descriptor layout serves them all.
//
// The path pool is structure-of-arrays: each PathState field group is its
// own vec4 array indexed by pool slot, so a kernel reads only the fields it
// uses. Slots live for one chunk of (pixel, sample) pairs: slot
// s * pixelCount + i traces sample firstSample + s of the pixel at pass
// position firstPixel + i (pass_order.glsl).
//
// Include after glsl_prelude.glsl; this file includes the shared math.
layout(local_size_x_id = 0) in;
// The hair BVH's curve mode and cubic flattening, as trace_rays.comp.
layout(constant_id = 1) const uint CURVE_MODE = 0u;
layout(constant_id = 2) const uint FLATTENING_MAX_DEPTH = 5u;
layout(constant_id = 3) const float FLATTENING_TOLERANCE = 0.0625;
// The test hook of shared_math.glsl; 0 (no fault) folds away.
layout(constant_id = 4) const uint RENDER_FAULT = 0u;
#define RENDER_FAULT_DECLARED
// Integrator knobs fixed for a render (RenderSettings), so their branches fold.
layout(constant_id = 5) const int HAIR_EXPLICIT_LOBES = 3;
layout(constant_id = 6) const uint LIGHT_STRATEGY = 0u;
// What the scene holds (FEATURE_* of scene_intersect.glsl, from the host's
// sceneFeaturesOf), so code for what it lacks folds away: the accessors
// below return 0 counts for absent primitive kinds, the one material or
// light type a scene uses as a constant (so the type switches fold), no
// tilt or absorption when no hair has any. The defaults are the general
// kernel, which has every feature.
layout(constant_id = 7) const uint SCENE_FEATURES = 31u;
layout(constant_id = 8) const int SOLE_MATERIAL_TYPE = -1;  // or MIXED_TYPES
layout(constant_id = 9) const int SOLE_LIGHT_TYPE = -1;     // or MIXED_TYPES

#include "kernels/bvh_kernel_view.glsl"
#include "shared_math.glsl"
#include "shared_geometry.glsl"
#define BVH_NODES_BINDING 0
#define SEGMENT_POINTS_BINDING 1
#define SEGMENT_FIRST_POINT_BINDING 2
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

// C++ twins of the records in host/math/scene_records.h and
// host/render/gpu_renderer.cpp.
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

struct HairShadingRecord {
  vec3 sigmaA;
  uint material;
};

struct SphereRecord {
  vec3 center;
  float radius;
  uint material;
  uint light;
  uint reserved[2];
};

struct TriangleRecord {
  vec3 p0;
  uint material;
  vec3 p1;
  float reserved0;
  vec3 p2;
  float reserved1;
};

struct LightRecord {
  vec3 radiance;
  int type;
  vec3 direction;
  float oneMinusCosMax;
  vec3 center;
  float radius;
  float selectionProbability;
  float selectionCdf;
  float reserved0;
  float reserved1;
};

struct MaterialRecord {
  int type;
  float eta;
  float betaM;
  float betaN;
  vec3 color;
  float alpha;
  float betaR;
  float reserved[3];
};

struct SurfaceHitRecord {
  vec4 positionT;    // xyz position, w t
  vec4 directionH;   // xyz direction, w h
  vec4 sigmaA;       // w unused
  int kind;
  uint primitive;
  uint material;
  uint light;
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

layout(std430, binding = 3) readonly buffer Constants { RenderConstantsRecord constants; };
layout(std430, binding = 4) readonly buffer HairShadings { HairShadingRecord hairShadings[]; };
layout(std430, binding = 5) readonly buffer Spheres { SphereRecord spheres[]; };
layout(std430, binding = 6) readonly buffer Triangles { TriangleRecord triangles[]; };
layout(std430, binding = 7) readonly buffer Lights { LightRecord lights[]; };
layout(std430, binding = 8) readonly buffer Materials { MaterialRecord materials[]; };
layout(std430, binding = 9) readonly buffer EnvironmentTexels { vec4 environmentTexels[]; };
layout(std430, binding = 10) readonly buffer EnvironmentRowCdf { float environmentRowCdf[]; };
layout(std430, binding = 11) readonly buffer EnvironmentColumnCdf { float environmentColumnCdf[]; };
// Fields that are uints share a uvec4 with floats (as bits), so no NaN
// pattern passes through a float.
layout(std430, binding = 12) buffer PathOrigins { uvec4 pathOriginDepth[]; };        // w: depth
layout(std430, binding = 13) buffer PathDirections { vec4 pathDirectionPdf[]; };    // w: bsdfPdf
layout(std430, binding = 14) buffer PathThroughputs { uvec4 pathThroughputFlags[]; };// w: flags
layout(std430, binding = 15) buffer PathRadiances { uvec4 pathRadianceIgnore[]; };   // w: ignorePrimitive
layout(std430, binding = 16) buffer PathSamples { uvec2 pathPixelSample[]; };
layout(std430, binding = 17) buffer Hits { SurfaceHitRecord hits[]; };
layout(std430, binding = 18) buffer ShadowOrigins { vec4 shadowOriginTMax[]; };
layout(std430, binding = 19) buffer ShadowDirections { uvec4 shadowDirectionIgnore[]; };  // w: ignorePrimitive
layout(std430, binding = 20) buffer ShadowContributions { vec4 shadowContribution[]; };
// Two lists of poolSize slots, alternating by round: round r extends and
// shades list r % 2 and appends the survivors to the other.
layout(std430, binding = 21) buffer PathQueues { uint pathQueues[]; };
layout(std430, binding = 22) buffer ShadowQueue { uint shadowQueue[]; };
layout(std430, binding = 23) buffer Queues { RenderQueueRecord queues[]; };
// Per pixel of the chunk: its samples' radiance summed, and the squared
// deviations from their mean summed (w unused); the host adds them to its
// double film.
layout(std430, binding = 24) buffer ChunkSums { vec4 chunkSum[]; };
layout(std430, binding = 25) buffer ChunkSquaredDeviations { vec4 chunkSquaredDeviation[]; };

layout(push_constant) uniform Push {
  uint firstPixel;
  uint pixelCount;
  uint firstSample;
  uint sampleCount;
  uint round;
  // passPixel's order of the pass's pixels; firstPixel is a position in it.
  uint pixelOrder;
};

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
  HairShading s;
  s.material = hairShadings[segment].material;
  s.sigmaA = (SCENE_FEATURES & FEATURE_ABSORPTION) != 0u ? hairShadings[segment].sigmaA : vec3(0.0);
  return s;
}

uint sceneSphereCount(RenderSceneView view) { return view.sphereCount; }

SceneSphere sceneSphereAt(RenderSceneView view, uint index) {
  SphereRecord r = spheres[index];
  SceneSphere s;
  s.center = r.center;
  s.radius = r.radius;
  s.material = r.material;
  s.light = r.light;
  return s;
}

uint sceneTriangleCount(RenderSceneView view) { return view.triangleCount; }

SceneTriangle sceneTriangleAt(RenderSceneView view, uint index) {
  TriangleRecord r = triangles[index];
  SceneTriangle t;
  t.p0 = r.p0;
  t.p1 = r.p1;
  t.p2 = r.p2;
  t.material = r.material;
  return t;
}

uint sceneLightCount(RenderSceneView view) { return view.lightCount; }

Light sceneLightAt(RenderSceneView view, uint index) {
  LightRecord r = lights[index];
  Light l;
  l.type = SOLE_LIGHT_TYPE != MIXED_TYPES ? SOLE_LIGHT_TYPE : r.type;
  l.radiance = r.radiance;
  l.direction = r.direction;
  l.oneMinusCosMax = r.oneMinusCosMax;
  l.center = r.center;
  l.radius = r.radius;
  l.selectionProbability = r.selectionProbability;
  l.selectionCdf = r.selectionCdf;
  return l;
}

Material sceneMaterialAt(RenderSceneView view, uint index) {
  MaterialRecord r = materials[index];
  Material m;
  m.type = SOLE_MATERIAL_TYPE != MIXED_TYPES ? SOLE_MATERIAL_TYPE : r.type;
  m.eta = r.eta;
  m.betaM = r.betaM;
  m.betaN = r.betaN;
  m.betaR = r.betaR;
  m.alpha = (SCENE_FEATURES & FEATURE_TILT) != 0u ? r.alpha : 0.0;
  m.color = r.color;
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

PathState loadPathState(uint slot) {
  PathState s;
  uvec4 originDepth = pathOriginDepth[slot];
  vec4 directionPdf = pathDirectionPdf[slot];
  uvec4 throughputFlags = pathThroughputFlags[slot];
  uvec4 radianceIgnore = pathRadianceIgnore[slot];
  uvec2 pixelSample = pathPixelSample[slot];
  s.origin = uintBitsToFloat(originDepth.xyz);
  s.depth = originDepth.w;
  s.dir = directionPdf.xyz;
  s.bsdfPdf = directionPdf.w;
  s.throughput = uintBitsToFloat(throughputFlags.xyz);
  s.flags = throughputFlags.w;
  s.radiance = uintBitsToFloat(radianceIgnore.xyz);
  s.ignorePrimitive = radianceIgnore.w;
  s.pixel = pixelSample.x;
  s.sampleIndex = pixelSample.y;
  return s;
}

void storePathState(uint slot, PathState s) {
  pathOriginDepth[slot] = uvec4(floatBitsToUint(s.origin), s.depth);
  pathDirectionPdf[slot] = vec4(s.dir, s.bsdfPdf);
  pathThroughputFlags[slot] = uvec4(floatBitsToUint(s.throughput), s.flags);
  pathRadianceIgnore[slot] = uvec4(floatBitsToUint(s.radiance), s.ignorePrimitive);
  pathPixelSample[slot] = uvec2(s.pixel, s.sampleIndex);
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
  ShadowRequest r;
  vec4 originTMax = shadowOriginTMax[slot];
  uvec4 directionIgnore = shadowDirectionIgnore[slot];
  r.requested = true;
  r.origin = originTMax.xyz;
  r.tMax = originTMax.w;
  r.dir = uintBitsToFloat(directionIgnore.xyz);
  r.ignorePrimitive = directionIgnore.w;
  r.contribution = shadowContribution[slot].xyz;
  return r;
}

void storeShadowRequest(uint slot, ShadowRequest r) {
  shadowOriginTMax[slot] = vec4(r.origin, r.tMax);
  shadowDirectionIgnore[slot] = uvec4(floatBitsToUint(r.dir), r.ignorePrimitive);
  shadowContribution[slot] = vec4(r.contribution, 0.0);
}

// The pool slot of the index-th path queued for this round.
uint queuedPathSlot(uint index) { return pathQueues[(round % 2u) * constants.poolSize + index]; }
