// One bounce of the path tracer (shared GLSL/C++ math): what a path does at
// the surface its ray reached. The CPU renderer calls these once per bounce
// in a loop; the GPU runs one bounce per dispatch (lavapipe caps the loop
// iterations of one invocation, docs/lavapipe-notes.md), so no function
// here loops over bounces.
//
// Per bounce: sceneClosestHit -> shadePath -> (if requested) sceneOccluded
// -> pathResolveShadow. shadePath adds emission the ray reached, samples
// one light for next-event estimation (returned as a shadow-ray request),
// samples the BSDF for the next ray and applies Russian roulette. Both
// strategies that can reach a light (light sampling, BSDF sampling) are
// weighted by the power heuristic; delta lights only by light sampling,
// and emitters seen straight from the camera count in full. The settings'
// lightStrategy can keep one strategy alone instead (issue 6's knob):
// light sampling alone is unbiased too, BSDF sampling alone never reaches a
// delta light (biased by their light; the trade-off measures it).
//
// Random numbers: sample4 (rng.glsl) of the settings' sampler for (pixel,
// sample, depth * RNG_DIMENSIONS_PER_BOUNCE + dimension, seed), so every
// draw is fixed by where it is used. Each draw is four numbers whose pairs
// (y, z) and (x, w) are each stratified (with the Sobol sampler), and the
// uses are laid out so that what is sampled in 2D takes a pair: the pixel
// filter (y, z); the light's direction (y, z) with x choosing the light;
// the hair BSDF's lobe and azimuth (x, w) and longitude (y, z), a diffuse
// direction (y, z). Camera rays and the first bounce's light and BSDF
// samples are dimensions 0..2, the best stratified of every sampler.

const uint RNG_CAMERA = 0u;
const uint RNG_LIGHT = 1u;
const uint RNG_BSDF = 2u;
const uint RNG_ROULETTE = 3u;
const uint RNG_DIMENSIONS_PER_BOUNCE = 4u;

const uint PATH_ACTIVE = 1u;
const uint PATH_FROM_CAMERA = 2u;  // the ray leaves the camera: emitters count without MIS

const uint LIGHT_STRATEGY_MIS = 0u;         // light and BSDF sampling, power heuristic
const uint LIGHT_STRATEGY_LIGHT_ONLY = 1u;  // next-event estimation alone
const uint LIGHT_STRATEGY_BSDF_ONLY = 2u;   // emitters only where BSDF-sampled rays hit them

struct RenderSettings {
    uint maxDepth;           // the most scattering events on a path
    uint rouletteStartDepth; // scattering events before Russian roulette may end a path
    Real clampRadiance;      // > 0: each added contribution is clamped to it per channel
    uint seed;
    int hairExplicitLobes;   // pMax of hair_bsdf.glsl
    uint lightStrategy;      // LIGHT_STRATEGY_*
    uint samplerKind;        // SAMPLER_* of rng.glsl
    uint pixelFilter;        // PIXEL_FILTER_* of camera.glsl
    Real pixelFilterWidth;   // in pixels
};

struct PathState {
    Real3 origin;
    Real3 dir;           // unit
    Real3 throughput;
    Real3 radiance;      // gathered so far
    uint depth;          // scattering events so far
    Real bsdfPdf;        // of the direction dir, for MIS when it reaches a light
    uint flags;
    uint ignorePrimitive;// what the ray leaves
    uint pixel;          // row-major pixel index
    uint sampleIndex;
};

struct ShadowRequest {
    bool requested;
    Real3 origin;
    Real3 dir;
    Real tMax;
    uint ignorePrimitive;
    Real3 contribution;  // added to the radiance when nothing blocks the ray
};

struct ShadeResult {
    PathState state;
    ShadowRequest shadow;
};

SHARED_FN Real4 pathRandom(RenderSettings settings, PathState s, uint dimension) {
    return sample4(settings.samplerKind, s.pixel, s.sampleIndex, s.depth * RNG_DIMENSIONS_PER_BOUNCE + dimension,
                   settings.seed);
}

// The camera ray of one sample, through a point drawn from the pixel filter.
SHARED_FN PathState pathStart(PinholeCamera camera, uvec2 pixel, uvec2 resolution, uint sampleIndex,
                              RenderSettings settings) {
    PathState s;
    s.pixel = pixel.y * resolution.x + pixel.x;
    s.sampleIndex = sampleIndex;
    s.depth = 0u;
    Real4 u = pathRandom(settings, s, RNG_CAMERA);
    Real2 offset = samplePixelFilter(settings.pixelFilter, settings.pixelFilterWidth, Real2(u.y, u.z));
    Real2 film = (Real2(Real(pixel.x), Real(pixel.y)) + Real2(Real(0.5)) + offset) /
                 Real2(Real(resolution.x), Real(resolution.y));
    s.origin = camera.eye;
    s.dir = pinholeCameraRay(camera, film);
    s.throughput = Real3(Real(1));
    s.radiance = Real3(Real(0));
    s.bsdfPdf = Real(0);
    s.flags = PATH_ACTIVE | PATH_FROM_CAMERA;
    s.ignorePrimitive = PRIMITIVE_NONE;
    return s;
}

SHARED_FN Real3 clampContribution(RenderSettings settings, Real3 c) {
    return settings.clampRadiance > Real(0) ? min(c, Real3(settings.clampRadiance)) : c;
}

// MIS weight of a BSDF-sampled ray that reached `light` from s.origin.
SHARED_FN Real emitterWeight(RenderSceneView view, RenderSettings settings, PathState s, Light light) {
    if ((s.flags & PATH_FROM_CAMERA) != 0u) return Real(1);
    if (settings.lightStrategy == LIGHT_STRATEGY_LIGHT_ONLY) return Real(0);
    if (settings.lightStrategy == LIGHT_STRATEGY_BSDF_ONLY) return Real(1);
    return powerHeuristic(s.bsdfPdf, light.selectionProbability * sceneLightPdf(view, light, s.origin, s.dir));
}

// A BSDF at a hit, in its local frame.
struct SurfaceBsdf {
    int type;
    ShadingFrame frame;
    HairBsdf hair;
    Real3 reflectance;
};

SHARED_FN SurfaceBsdf surfaceBsdfAt(Material m, SurfaceHit hit, Real3 wo, RenderSettings settings) {
    SurfaceBsdf b;
    b.type = m.type;
    b.reflectance = m.color;
    HairParams params;
    params.h = hit.h;
    params.eta = m.eta;
    params.betaM = m.betaM;
    params.betaN = m.betaN;
    params.betaR = m.betaR;
    params.alpha = m.alpha;
    params.sigmaA = hit.sigmaA;
    params.explicitLobes = settings.hairExplicitLobes;
    b.hair = hairBsdfCreate(params);
    if (m.type == MATERIAL_HAIR) {
        b.frame = fibreFrame(hit.direction, wo);
    } else {
        b.frame = frameAroundNormal(dot(hit.direction, wo) >= Real(0) ? hit.direction : -hit.direction);
    }
    return b;
}

struct BsdfValue {
    Real3 projected;  // f |wi.z|
    Real pdf;
};

SHARED_FN BsdfValue surfaceBsdfEvaluate(SurfaceBsdf b, Real3 woLocal, Real3 wiLocal) {
    BsdfValue v;
    if (b.type == MATERIAL_HAIR) {
        HairScatter s = hairScatter(b.hair, hairOutgoing(b.hair, woLocal), wiLocal);
        v.projected = s.projected;
        v.pdf = s.pdf;
    } else {
        DiffuseScatter s = diffuseEvaluate(b.reflectance, woLocal, wiLocal);
        v.projected = s.projected;
        v.pdf = s.pdf;
    }
    return v;
}

struct BsdfDraw {
    Real3 wiLocal;
    Real3 weight;  // f |wi.z| / pdf
    Real pdf;
};

SHARED_FN BsdfDraw surfaceBsdfSample(SurfaceBsdf b, Real3 woLocal, Real4 u) {
    BsdfDraw d;
    if (b.type == MATERIAL_HAIR) {
        HairSample s = hairBsdfSample(b.hair, woLocal, u);
        d.wiLocal = s.wi;
        d.weight = s.weight;
        d.pdf = s.pdf;
    } else {
        DiffuseSample s = diffuseSample(b.reflectance, Real2(u.y, u.z));
        d.wiLocal = s.wi;
        d.weight = s.weight;
        d.pdf = s.pdf;
    }
    return d;
}

SHARED_FN ShadowRequest noShadowRay() {
    ShadowRequest r;
    r.requested = false;
    r.origin = Real3(Real(0));
    r.dir = Real3(Real(0), Real(0), Real(1));
    r.tMax = Real(0);
    r.ignorePrimitive = PRIMITIVE_NONE;
    r.contribution = Real3(Real(0));
    return r;
}

// The light whose selection interval [selectionCdf, selectionCdf +
// selectionProbability) holds u (lights are few: a linear search). Lights
// of probability 0 are never chosen, so rounding in the sums cannot pick one.
SHARED_FN uint selectLight(RenderSceneView view, Real u) {
    uint chosen = 0u;
    uint lightCount = sceneLightCount(view);
    for (uint i = 1u; i < lightCount; ++i) {
        Light light = sceneLightAt(view, i);
        if (light.selectionProbability > Real(0) && u >= light.selectionCdf) chosen = i;
    }
    return chosen;
}

// Next-event estimation: one light chosen by the host's selectionProbability
// (integrator.light_selection: uniform over the lights with power, or by
// their power), one point on it.
SHARED_FN ShadowRequest sampleDirectLight(RenderSceneView view, RenderSettings settings, PathState s,
                                          SurfaceHit hit, SurfaceBsdf bsdf, Real3 woLocal) {
    ShadowRequest r = noShadowRay();
    uint lightCount = sceneLightCount(view);
    if (lightCount == 0u || settings.lightStrategy == LIGHT_STRATEGY_BSDF_ONLY) return r;
    Real4 u = pathRandom(settings, s, RNG_LIGHT);
    Light light = sceneLightAt(view, selectLight(view, u.x));
    Real selectPdf = light.selectionProbability;
    if (!(selectPdf > Real(0))) return r;
    LightSample ls = sceneSampleLight(view, light, hit.position, u);
    if (ls.pdf <= Real(0)) return r;
    BsdfValue f = surfaceBsdfEvaluate(bsdf, woLocal, frameToLocal(bsdf.frame, ls.wi));
    if (max(f.projected.x, max(f.projected.y, f.projected.z)) <= Real(0)) return r;
    Real weight = ls.isDelta || settings.lightStrategy == LIGHT_STRATEGY_LIGHT_ONLY
                      ? Real(1)
                      : powerHeuristic(selectPdf * ls.pdf, f.pdf);
    r.requested = true;
    r.origin = hit.position;
    r.dir = ls.wi;
    // Short of the sampled point, so the light's own sphere does not block it.
    r.tMax = ls.distance == REAL_MAX ? REAL_MAX : ls.distance * (Real(1) - Real(1e-4));
    r.ignorePrimitive = hit.primitive;
    r.contribution = clampContribution(settings, s.throughput * f.projected * ls.radiance *
                                                     (weight / (selectPdf * ls.pdf)));
    return r;
}

SHARED_FN PathState pathTerminated(PathState s) {
    s.flags &= ~PATH_ACTIVE;
    return s;
}

SHARED_FN ShadeResult shadePath(RenderSceneView view, RenderSettings settings, PathState s, SurfaceHit hit) {
    ShadeResult result;
    result.shadow = noShadowRay();
    if (hit.kind == SURFACE_MISS) {
        uint lightCount = sceneLightCount(view);
        for (uint i = 0u; i < lightCount; ++i) {
            Light light = sceneLightAt(view, i);
            Real3 emitted = sceneLightRadianceAtInfinity(view, light, s.dir);
            if (max(emitted.x, max(emitted.y, emitted.z)) > Real(0))
                s.radiance += clampContribution(settings, s.throughput * emitted * emitterWeight(view, settings, s, light));
        }
        result.state = pathTerminated(s);
        return result;
    }
    if (hit.kind == SURFACE_EMITTER) {
        Light light = sceneLightAt(view, hit.light);
        s.radiance += clampContribution(settings, s.throughput * light.radiance * emitterWeight(view, settings, s, light));
        result.state = pathTerminated(s);
        return result;
    }
    if (s.depth >= settings.maxDepth) {
        result.state = pathTerminated(s);
        return result;
    }

    Real3 wo = -s.dir;
    SurfaceBsdf bsdf = surfaceBsdfAt(sceneMaterialAt(view, hit.material), hit, wo, settings);
    Real3 woLocal = frameToLocal(bsdf.frame, wo);
    result.shadow = sampleDirectLight(view, settings, s, hit, bsdf, woLocal);

    BsdfDraw draw = surfaceBsdfSample(bsdf, woLocal, pathRandom(settings, s, RNG_BSDF));
    Real rouletteU = pathRandom(settings, s, RNG_ROULETTE).x;
    s.throughput *= draw.weight;
    s.depth += 1u;
    s.origin = hit.position;
    s.dir = normalize(frameToWorld(bsdf.frame, draw.wiLocal));
    s.bsdfPdf = draw.pdf;
    s.flags &= ~PATH_FROM_CAMERA;
    s.ignorePrimitive = hit.primitive;
    Real strongest = max(s.throughput.x, max(s.throughput.y, s.throughput.z));
    if (!(draw.pdf > Real(0)) || !(strongest > Real(0))) {
        result.state = pathTerminated(s);
        return result;
    }
    // Russian roulette: survive with probability min(1, sqrt(strongest
    // channel)), the survivors carry the weight of the paths ended. The
    // square root (Cycles' choice) ends dim paths later than the throughput
    // itself would, so a survivor's weight grows by 1/sqrt(throughput)
    // rather than 1/throughput: fewer bright outliers for a few more rays.
    Real survival = sqrt(strongest);
    if (s.depth >= settings.rouletteStartDepth && survival < Real(1)) {
        if (rouletteU >= survival) {
            result.state = pathTerminated(s);
            return result;
        }
        s.throughput /= survival;
    }
    result.state = s;
    return result;
}

SHARED_FN PathState pathResolveShadow(PathState s, ShadowRequest shadow, bool occluded) {
    if (shadow.requested && !occluded) s.radiance += shadow.contribution;
    return s;
}
