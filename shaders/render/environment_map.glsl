// Environment lighting from an equirectangular map (shared GLSL/C++ math),
// importance-sampled by luminance, and the per-light dispatch that puts it
// next to the analytic lights of lights.glsl.
//
// Map convention: +y is up; a direction (x, y, z) of the map's frame is at
//   column u = phi / 2 pi, phi = atan2(z, x) in [0, 2 pi),
//   row    v = theta / pi, theta = acos(y), row 0 at the top (+y),
// so the centre column faces -x and the quarter column +z
// (docs/scene-format.md compares this with Blender's). The light's mapRotation
// turns a world direction into the map's frame; a rotation keeps solid
// angles, so the map-frame pdf is the world-frame one.
// Radiance is piecewise constant over texels, times the light's radiance
// (its scale). Texel (i, j) is chosen with probability proportional to
// luminance * sin(theta at its centre) (the solid angle it covers), then a
// point uniformly in (u, v) inside it, so the solid-angle pdf is
//   p(texel) * width * height / (2 pi^2 sin theta).
// Read through the scene accessors:
//   uint sceneEnvironmentWidth(view), sceneEnvironmentHeight(view)
//   Real3 sceneEnvironmentTexel(view, column, row)
//   Real sceneEnvironmentRowCdf(view, i)           i in [0, height]: CDF over rows
//   Real sceneEnvironmentColumnCdf(view, row, i)   i in [0, width]: CDF within a row
// Both CDFs start at 0 and end at 1; a map with no light has width 0.

const int LIGHT_ENVIRONMENT_MAP = 3;

SHARED_FN uint sceneEnvironmentWidth(RenderSceneView view);
SHARED_FN uint sceneEnvironmentHeight(RenderSceneView view);
SHARED_FN Real3 sceneEnvironmentTexel(RenderSceneView view, uint column, uint row);
SHARED_FN Real sceneEnvironmentRowCdf(RenderSceneView view, uint index);
SHARED_FN Real sceneEnvironmentColumnCdf(RenderSceneView view, uint row, uint index);

// Texel (column, row)'s sampling weight before normalisation (the CDFs'
// increments, built on the host from the map): luminance times sin theta at
// the row's centre, the solid angle the texel covers.
SHARED_FN Real environmentTexelSamplingWeight(Real3 radiance, uint row, uint height) {
    return luminance(max(radiance, Real3(Real(0)))) * sin((Real(row) + Real(0.5)) / Real(height) * PI);
}

// The largest i in [0, count) with cdf(i) <= u, by bisection over cdf(0..count).
SHARED_FN uint environmentRowSearch(RenderSceneView view, Real u) {
    uint lo = 0u;
    uint hi = sceneEnvironmentHeight(view);
    while (hi - lo > 1u) {
        uint mid = (lo + hi) / 2u;
        if (sceneEnvironmentRowCdf(view, mid) <= u) lo = mid; else hi = mid;
    }
    return lo;
}

SHARED_FN uint environmentColumnSearch(RenderSceneView view, uint row, Real u) {
    uint lo = 0u;
    uint hi = sceneEnvironmentWidth(view);
    while (hi - lo > 1u) {
        uint mid = (lo + hi) / 2u;
        if (sceneEnvironmentColumnCdf(view, row, mid) <= u) lo = mid; else hi = mid;
    }
    return lo;
}

struct EnvironmentTexel {
    uint column;
    uint row;
    Real sinTheta;
};

// q v q* for a unit quaternion q = (x, y, z, w).
SHARED_FN Real3 rotateByQuaternion(Real4 q, Real3 v) {
    Real3 axis = Real3(q.x, q.y, q.z);
    Real3 twiceCross = Real(2) * cross(axis, v);
    return v + q.w * twiceCross + cross(axis, twiceCross);
}

// A world direction in the map's frame, and back. Without a rotation
// (x = y = z = 0) the direction is returned untouched, so unrotated maps
// render bit for bit as they did before rotations (even -0 components,
// which atan2 tells apart from +0).
SHARED_FN bool environmentMapIsRotated(Light light) {
    return light.mapRotation.x != Real(0) || light.mapRotation.y != Real(0) || light.mapRotation.z != Real(0);
}

SHARED_FN Real3 environmentMapFrameOf(Light light, Real3 worldDirection) {
    if (!environmentMapIsRotated(light)) return worldDirection;
    return rotateByQuaternion(light.mapRotation, worldDirection);
}

SHARED_FN Real3 worldFrameOfEnvironmentMap(Light light, Real3 mapDirection) {
    if (!environmentMapIsRotated(light)) return mapDirection;
    Real4 q = light.mapRotation;
    return rotateByQuaternion(Real4(-q.x, -q.y, -q.z, q.w), mapDirection);
}

// wi in the map's frame.
SHARED_FN EnvironmentTexel environmentTexelOf(RenderSceneView view, Real3 wi) {
    Real width = Real(sceneEnvironmentWidth(view));
    Real height = Real(sceneEnvironmentHeight(view));
    Real phi = safeAtan2(wi.z, wi.x);
    if (phi < Real(0)) phi += TWO_PI;
    Real theta = acos(clamp(wi.y, Real(-1), Real(1)));
    EnvironmentTexel t;
    t.column = min(uint(phi / TWO_PI * width), uint(width) - 1u);
    t.row = min(uint(theta / PI * height), uint(height) - 1u);
    t.sinTheta = sqrt(sqr(wi.x) + sqr(wi.z));
    return t;
}

SHARED_FN Real environmentTexelProbability(RenderSceneView view, uint column, uint row) {
    return (sceneEnvironmentRowCdf(view, row + 1u) - sceneEnvironmentRowCdf(view, row)) *
           (sceneEnvironmentColumnCdf(view, row, column + 1u) - sceneEnvironmentColumnCdf(view, row, column));
}

SHARED_FN Real environmentTexelPdf(RenderSceneView view, EnvironmentTexel t) {
    if (t.sinTheta <= Real(0)) return Real(0);
    Real texels = Real(sceneEnvironmentWidth(view)) * Real(sceneEnvironmentHeight(view));
    return environmentTexelProbability(view, t.column, t.row) * texels / (Real(2) * PI * PI * t.sinTheta);
}

// wi in the world.
SHARED_FN Real environmentMapPdf(RenderSceneView view, Light light, Real3 wi) {
    if (sceneEnvironmentWidth(view) == 0u) return Real(0);
    return environmentTexelPdf(view, environmentTexelOf(view, environmentMapFrameOf(light, wi)));
}

SHARED_FN LightSample sampleEnvironmentMap(RenderSceneView view, Light light, Real3 u) {
    LightSample s;
    s.wi = Real3(Real(0), Real(1), Real(0));
    s.distance = REAL_MAX;
    s.radiance = Real3(Real(0));
    s.pdf = Real(0);
    s.isDelta = false;
    if (sceneEnvironmentWidth(view) == 0u) return s;
    uint row = environmentRowSearch(view, u.x);
    uint column = environmentColumnSearch(view, row, u.y);
    Real theta = (Real(row) + u.z) / Real(sceneEnvironmentHeight(view)) * PI;
    // The column offset reuses u.y's position inside the chosen column's
    // CDF step, which is uniform there.
    Real lo = sceneEnvironmentColumnCdf(view, row, column);
    Real hi = sceneEnvironmentColumnCdf(view, row, column + 1u);
    Real within = hi > lo ? clamp((u.y - lo) / (hi - lo), Real(0), Real(1)) : Real(0.5);
    Real phi = (Real(column) + within) / Real(sceneEnvironmentWidth(view)) * TWO_PI;
    EnvironmentTexel t;
    t.column = column;
    t.row = row;
    t.sinTheta = sin(theta);
    s.wi = worldFrameOfEnvironmentMap(light, Real3(t.sinTheta * cos(phi), cos(theta), t.sinTheta * sin(phi)));
    s.radiance = light.radiance * sceneEnvironmentTexel(view, column, row);
    // From the texel drawn, not the direction's, so a sample on a texel
    // border keeps the pdf of the radiance it carries.
    s.pdf = environmentTexelPdf(view, t);
    return s;
}

// The analytic lights and the map behind one interface.
SHARED_FN LightSample sceneSampleLight(RenderSceneView view, Light light, Real3 p, Real4 u) {
    if (light.type == LIGHT_ENVIRONMENT_MAP) return sampleEnvironmentMap(view, light, Real3(u.y, u.z, u.w));
    return sampleLight(light, p, Real2(u.y, u.z));
}

SHARED_FN Real sceneLightPdf(RenderSceneView view, Light light, Real3 p, Real3 wi) {
    if (light.type == LIGHT_ENVIRONMENT_MAP) return environmentMapPdf(view, light, wi);
    return lightPdf(light, p, wi);
}

SHARED_FN Real3 sceneLightRadianceAtInfinity(RenderSceneView view, Light light, Real3 wi) {
    if (light.type == LIGHT_ENVIRONMENT_MAP) {
        if (sceneEnvironmentWidth(view) == 0u) return Real3(Real(0));
        EnvironmentTexel t = environmentTexelOf(view, environmentMapFrameOf(light, wi));
        return light.radiance * sceneEnvironmentTexel(view, t.column, t.row);
    }
    return lightRadianceAtInfinity(light, wi);
}
