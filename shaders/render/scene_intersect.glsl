// Rays against the whole scene: hair through the BVH (bvh_traverse.glsl),
// spheres and triangles by brute force (shared GLSL/C++ math).
//
// The scene is read through accessors the includer defines, as for the BVH:
//   before including: struct RenderSceneView { ... };
//   after including:  the functions declared below.
// A primitive id names what a ray leaves (so it is not hit again at t ~ 0):
// a hair segment index, or a sphere or triangle index with its kind in the
// top two bits.

#include "render/scene_records.glsl"

const uint PRIMITIVE_NONE = 0xFFFFFFFFu;
const uint PRIMITIVE_KIND_MASK = 0xC0000000u;
const uint PRIMITIVE_HAIR = 0x00000000u;
const uint PRIMITIVE_SPHERE = 0x40000000u;
const uint PRIMITIVE_TRIANGLE = 0x80000000u;
const uint NO_LIGHT = 0xFFFFFFFFu;

const int MATERIAL_HAIR = 0;
const int MATERIAL_DIFFUSE = 1;

// What a scene holds, for kernels specialised to it (render_kernel_buffers.glsl).
const uint FEATURE_HAIR = 1u;
const uint FEATURE_SPHERES = 2u;
const uint FEATURE_TRIANGLES = 4u;
const uint FEATURE_TILT = 8u;        // a hair material with alpha != 0
const uint FEATURE_ABSORPTION = 16u; // hair with sigma_a != 0
const int MIXED_TYPES = -1;          // not one material (light) type throughout

struct Material {
    int type;
    Real eta;      // hair
    Real betaM;    // hair
    Real betaN;    // hair
    Real betaR;    // hair: lobe R's longitudinal roughness (coat)
    Real alpha;    // hair: cuticle tilt, radians
    Real3 color;   // hair: sigma_a per unit radius (unless per strand); diffuse: reflectance
};

struct SceneSphere {
    Real3 center;
    Real radius;
    uint material;  // unused for an emitter
    uint light;     // NO_LIGHT, or the sphere light it is
};

struct SceneTriangle {
    Real3 p0;
    Real3 p1;
    Real3 p2;
    uint material;
};

// Shading data of a hair segment: its material and its strand's sigma_a.
struct HairShading {
    uint material;
    Real3 sigmaA;
};

// The stored records (scene_records.glsl) as the shading math reads them;
// the accessors below return these, on the GPU and on the CPU.
SHARED_FN Material materialFromRecord(MaterialRecord r) {
    Material m;
    m.type = r.type;
    m.eta = Real(r.eta);
    m.betaM = Real(r.betaM);
    m.betaN = Real(r.betaN);
    m.betaR = Real(r.betaR);
    m.alpha = Real(r.alpha);
    m.color = Real3(r.color);
    return m;
}

SHARED_FN HairShading hairShadingFromRecord(HairShadingRecord r) {
    HairShading s;
    s.material = r.material;
    s.sigmaA = Real3(r.sigmaA);
    return s;
}

SHARED_FN SceneSphere sphereFromRecord(SphereRecord r) {
    SceneSphere s;
    s.center = Real3(r.center);
    s.radius = Real(r.radius);
    s.material = r.material;
    s.light = r.light;
    return s;
}

SHARED_FN SceneTriangle triangleFromRecord(TriangleRecord r) {
    SceneTriangle t;
    t.p0 = Real3(r.p0);
    t.p1 = Real3(r.p1);
    t.p2 = Real3(r.p2);
    t.material = r.material;
    return t;
}

SHARED_FN Light lightFromRecord(LightRecord r) {
    Light l;
    l.type = r.type;
    l.radiance = Real3(r.radiance);
    l.direction = Real3(r.direction);
    l.oneMinusCosMax = Real(r.oneMinusCosMax);
    l.center = Real3(r.center);
    l.radius = Real(r.radius);
    l.selectionProbability = Real(r.selectionProbability);
    l.selectionCdf = Real(r.selectionCdf);
    l.mapRotation = Real4(r.mapRotation);
    return l;
}

SHARED_FN BvhView sceneHairBvh(RenderSceneView view);
SHARED_FN HairShading sceneHairShadingAt(RenderSceneView view, uint segment);
SHARED_FN uint sceneSphereCount(RenderSceneView view);
SHARED_FN SceneSphere sceneSphereAt(RenderSceneView view, uint index);
SHARED_FN uint sceneTriangleCount(RenderSceneView view);
SHARED_FN SceneTriangle sceneTriangleAt(RenderSceneView view, uint index);
SHARED_FN uint sceneLightCount(RenderSceneView view);
SHARED_FN Light sceneLightAt(RenderSceneView view, uint index);
SHARED_FN Material sceneMaterialAt(RenderSceneView view, uint index);

const int SURFACE_MISS = 0;
const int SURFACE_HAIR = 1;
const int SURFACE_OPAQUE = 2;   // sphere or triangle with a diffuse material
const int SURFACE_EMITTER = 3;  // a sphere light

struct SurfaceHit {
    int kind;
    Real t;
    uint primitive;
    Real3 position;
    Real3 direction;  // hair: unit tangent; opaque: unit geometric normal (either side)
    Real h;           // hair: offset across the fibre in fibreFrame's convention
    uint material;
    uint light;       // emitter: which light
    Real3 sigmaA;     // hair
};

SHARED_FN SurfaceHit surfaceMiss() {
    SurfaceHit s;
    s.kind = SURFACE_MISS;
    s.t = REAL_MAX;
    s.primitive = PRIMITIVE_NONE;
    s.position = Real3(Real(0));
    s.direction = Real3(Real(0), Real(0), Real(1));
    s.h = Real(0);
    s.material = 0u;
    s.light = NO_LIGHT;
    s.sigmaA = Real3(Real(0));
    return s;
}

// Nearest entry with 0 < t < tMax, from an origin outside the sphere; for an
// origin inside, the exit (a camera inside a sphere sees its inside).
// The discriminant is r^2 - |offset from the centre to the ray|^2, which
// keeps its precision for distant rays (as curveBallSpan).
SHARED_FN Real raySphereDistance(Real3 center, Real radius, Real3 origin, Real3 dir, Real tMax) {
    Real3 toOrigin = origin - center;
    Real tClosest = -dot(toOrigin, dir);
    Real3 offset = toOrigin + tClosest * dir;
    Real disc = sqr(radius) - dot(offset, offset);
    if (disc < Real(0)) return REAL_MAX;
    Real halfChord = sqrt(disc);
    Real t = tClosest - halfChord > Real(0) ? tClosest - halfChord : tClosest + halfChord;
    return t > Real(0) && t < tMax ? t : REAL_MAX;
}

// Moller-Trumbore; REAL_MAX for a miss.
SHARED_FN Real rayTriangleDistance(SceneTriangle tri, Real3 origin, Real3 dir, Real tMax) {
    Real3 e1 = tri.p1 - tri.p0;
    Real3 e2 = tri.p2 - tri.p0;
    Real3 p = cross(dir, e2);
    Real det = dot(e1, p);
    if (abs(det) <= REAL_EPSILON * length(e1) * length(e2)) return REAL_MAX;
    Real invDet = Real(1) / det;
    Real3 s = origin - tri.p0;
    Real b1 = dot(s, p) * invDet;
    if (b1 < Real(0) || b1 > Real(1)) return REAL_MAX;
    Real3 q = cross(s, e1);
    Real b2 = dot(dir, q) * invDet;
    if (b2 < Real(0) || b1 + b2 > Real(1)) return REAL_MAX;
    Real t = dot(e2, q) * invDet;
    return t > Real(0) && t < tMax ? t : REAL_MAX;
}

SHARED_FN uint ignoredHairSegment(uint ignorePrimitive) {
    return (ignorePrimitive & PRIMITIVE_KIND_MASK) == PRIMITIVE_HAIR ? ignorePrimitive : CURVE_NO_SEGMENT;
}

// Closest surface along the ray with t < tMax, skipping ignorePrimitive.
SHARED_FN SurfaceHit sceneClosestHit(RenderSceneView view, Real3 origin, Real3 dir, Real tMax, uint ignorePrimitive) {
    SurfaceHit best = surfaceMiss();
    CurveRay ray;
    ray.origin = origin;
    ray.dir = dir;
    CurveHit curve = bvhClosestHit(sceneHairBvh(view), ray, Real(0), tMax, ignoredHairSegment(ignorePrimitive));
    if (curve.hit) {
        HairShading shading = sceneHairShadingAt(view, curve.segment);
        best.kind = SURFACE_HAIR;
        best.t = curve.t;
        best.primitive = PRIMITIVE_HAIR | curve.segment;
        best.position = origin + curve.t * dir;
        best.direction = curve.tangent;
        best.h = hairOffsetInFrame(curve.h);
        best.material = shading.material;
        best.sigmaA = shading.sigmaA;
    }
    uint sphereCount = sceneSphereCount(view);
    for (uint i = 0u; i < sphereCount; ++i) {
        if ((PRIMITIVE_SPHERE | i) == ignorePrimitive) continue;
        SceneSphere sphere = sceneSphereAt(view, i);
        Real t = raySphereDistance(sphere.center, sphere.radius, origin, dir, best.t);
        if (t == REAL_MAX) continue;
        best.kind = sphere.light != NO_LIGHT ? SURFACE_EMITTER : SURFACE_OPAQUE;
        best.t = t;
        best.primitive = PRIMITIVE_SPHERE | i;
        best.direction = normalize(origin + t * dir - sphere.center);
        // Back on the surface, so the next ray starts outside.
        best.position = sphere.center + sphere.radius * best.direction;
        best.material = sphere.material;
        best.light = sphere.light;
    }
    uint triangleCount = sceneTriangleCount(view);
    for (uint i = 0u; i < triangleCount; ++i) {
        if ((PRIMITIVE_TRIANGLE | i) == ignorePrimitive) continue;
        SceneTriangle tri = sceneTriangleAt(view, i);
        Real t = rayTriangleDistance(tri, origin, dir, best.t);
        if (t == REAL_MAX) continue;
        best.kind = SURFACE_OPAQUE;
        best.t = t;
        best.primitive = PRIMITIVE_TRIANGLE | i;
        best.position = origin + t * dir;
        best.direction = normalize(cross(tri.p1 - tri.p0, tri.p2 - tri.p0));
        best.material = tri.material;
        best.light = NO_LIGHT;
    }
    return best;
}

// Whether anything blocks the ray before tMax (shadow rays).
SHARED_FN bool sceneOccluded(RenderSceneView view, Real3 origin, Real3 dir, Real tMax, uint ignorePrimitive) {
    CurveRay ray;
    ray.origin = origin;
    ray.dir = dir;
    if (bvhAnyHit(sceneHairBvh(view), ray, Real(0), tMax, ignoredHairSegment(ignorePrimitive))) return true;
    uint sphereCount = sceneSphereCount(view);
    for (uint i = 0u; i < sphereCount; ++i) {
        if ((PRIMITIVE_SPHERE | i) == ignorePrimitive) continue;
        SceneSphere sphere = sceneSphereAt(view, i);
        if (raySphereDistance(sphere.center, sphere.radius, origin, dir, tMax) != REAL_MAX) return true;
    }
    uint triangleCount = sceneTriangleCount(view);
    for (uint i = 0u; i < triangleCount; ++i) {
        if ((PRIMITIVE_TRIANGLE | i) == ignorePrimitive) continue;
        if (rayTriangleDistance(sceneTriangleAt(view, i), origin, dir, tMax) != REAL_MAX) return true;
    }
    return false;
}
