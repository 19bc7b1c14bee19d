// Light sources for next-event estimation and for paths that reach them
// (shared GLSL/C++ math). Directions wi point from the shaded point towards
// the light; pdfs are per unit solid angle.
//
//   LIGHT_DIRECTIONAL  radiance L in a cone about `direction`; a delta light
//                      (oneMinusCosMax = 0) carries its irradiance in L.
//                      The host sets L = E / (pi sin^2 theta_max) for a cone,
//                      the radiance whose irradiance at normal incidence is E.
//   LIGHT_SPHERE       radiance L leaving a sphere; sampled by the cone it
//                      subtends (pbrt-v3's sphere sampling), 0 from inside.
//   LIGHT_ENVIRONMENT  constant radiance L from every direction; sampled
//                      uniformly over the sphere (a hair BSDF scatters into
//                      both hemispheres, so there is no cosine to follow).

const int LIGHT_DIRECTIONAL = 0;
const int LIGHT_SPHERE = 1;
const int LIGHT_ENVIRONMENT = 2;

struct Light {
    int type;
    Real3 radiance;
    Real3 direction;       // directional: unit, towards the light
    Real oneMinusCosMax;   // directional: 1 - cos(half the angular diameter); 0 = delta
    Real3 center;          // sphere
    Real radius;           // sphere
    // Next-event estimation picks this light with selectionProbability: its
    // interval of [0, 1) starts at selectionCdf (the sum over the lights
    // before it); the host sets both (buildRenderScene).
    Real selectionProbability;
    Real selectionCdf;
    // LIGHT_ENVIRONMENT_MAP (environment_map.glsl): the unit quaternion
    // (x, y, z, w) that turns a world direction into the map's frame.
    Real4 mapRotation;
};

struct LightSample {
    Real3 wi;
    Real distance;  // to the sampled point; REAL_MAX for lights at infinity
    Real3 radiance;
    Real pdf;       // 0: no sample (e.g. inside a sphere light)
    bool isDelta;   // pdf is a delta; no MIS
};

SHARED_FN bool lightIsDelta(Light light) {
    return light.type == LIGHT_DIRECTIONAL && light.oneMinusCosMax <= Real(0);
}

// The solid-angle pdf of sampling the cone a sphere light subtends.
SHARED_FN Real sphereLightPdf(Real oneMinusCosMax) {
    Real pdf = uniformConePdf(oneMinusCosMax);
    return RENDER_FAULT == RENDER_FAULT_SPHERE_PDF_DOUBLED ? Real(2) * pdf : pdf;
}

// The cone a sphere subtends from p: 1 - cos of its half angle, computed as
// sin^2 / (1 + cos) so that small, distant spheres keep their precision.
// Negative when p is inside the sphere.
SHARED_FN Real sphereConeOneMinusCos(Light light, Real3 p) {
    Real3 toCenter = light.center - p;
    Real distance2 = dot(toCenter, toCenter);
    Real sin2Max = sqr(light.radius) / distance2;
    if (sin2Max >= Real(1)) return Real(-1);
    return sin2Max / (Real(1) + sqrt(Real(1) - sin2Max));
}

SHARED_FN LightSample sampleLight(Light light, Real3 p, Real2 u) {
    LightSample s;
    s.wi = Real3(Real(0), Real(0), Real(1));
    s.distance = REAL_MAX;
    s.radiance = light.radiance;
    s.pdf = Real(0);
    s.isDelta = false;
    if (light.type == LIGHT_ENVIRONMENT) {
        s.wi = sampleUniformSphere(u);
        s.pdf = Real(1) / FOUR_PI;
    } else if (light.type == LIGHT_DIRECTIONAL) {
        if (lightIsDelta(light)) {
            s.wi = light.direction;
            s.pdf = Real(1);
            s.isDelta = true;
        } else {
            s.wi = frameToWorld(frameAroundNormal(light.direction), sampleUniformCone(u, light.oneMinusCosMax));
            s.pdf = uniformConePdf(light.oneMinusCosMax);
        }
    } else {
        Real oneMinusCosMax = sphereConeOneMinusCos(light, p);
        if (oneMinusCosMax <= Real(0)) return s;
        Real3 toCenter = light.center - p;
        Real distanceToCenter = length(toCenter);
        Real3 local = sampleUniformCone(u, oneMinusCosMax);
        s.wi = frameToWorld(frameAroundNormal(toCenter / distanceToCenter), local);
        // Nearer intersection of the ray with the sphere: d cos - sqrt(r^2 - d^2 sin^2).
        Real sin2 = sqr(local.x) + sqr(local.y);
        s.distance = distanceToCenter * local.z - safeSqrt(sqr(light.radius) - sqr(distanceToCenter) * sin2);
        s.pdf = sphereLightPdf(oneMinusCosMax);
    }
    return s;
}

// The pdf with which sampleLight would have produced wi from p (0 for
// delta lights, which no direction sampled by a BSDF can reach).
SHARED_FN Real lightPdf(Light light, Real3 p, Real3 wi) {
    if (light.type == LIGHT_ENVIRONMENT) return Real(1) / FOUR_PI;
    if (light.type == LIGHT_DIRECTIONAL) {
        if (lightIsDelta(light) || !insideCone(wi, light.direction, light.oneMinusCosMax)) return Real(0);
        return uniformConePdf(light.oneMinusCosMax);
    }
    Real oneMinusCosMax = sphereConeOneMinusCos(light, p);
    return oneMinusCosMax > Real(0) ? sphereLightPdf(oneMinusCosMax) : Real(0);
}

// Radiance a ray leaving the scene in direction wi receives from a light at
// infinity (0 for sphere lights, which rays meet as geometry, and for deltas).
SHARED_FN Real3 lightRadianceAtInfinity(Light light, Real3 wi) {
    if (light.type == LIGHT_ENVIRONMENT) return light.radiance;
    if (light.type == LIGHT_DIRECTIONAL && !lightIsDelta(light) &&
        insideCone(wi, light.direction, light.oneMinusCosMax))
        return light.radiance;
    return Real3(Real(0));
}
