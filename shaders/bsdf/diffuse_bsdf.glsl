// Lambertian reflection (shared GLSL/C++ math), in a local frame whose +z is
// the surface normal on the side of wo. Opaque: nothing below the surface.

struct DiffuseScatter {
    Real3 projected;  // f |wi.z|
    Real pdf;
};

SHARED_FN DiffuseScatter diffuseEvaluate(Real3 reflectance, Real3 wo, Real3 wi) {
    DiffuseScatter s;
    bool sameSide = wo.z > Real(0) && wi.z > Real(0);
    s.projected = sameSide ? reflectance * (wi.z * INV_PI) : Real3(Real(0));
    s.pdf = sameSide ? wi.z * INV_PI : Real(0);
    return s;
}

struct DiffuseSample {
    Real3 wi;
    Real3 weight;  // f |wi.z| / pdf = reflectance
    Real pdf;
};

SHARED_FN DiffuseSample diffuseSample(Real3 reflectance, Real2 u) {
    DiffuseSample s;
    s.wi = sampleCosineHemisphere(u);
    s.pdf = s.wi.z * INV_PI;
    s.weight = s.pdf > Real(0) ? reflectance : Real3(Real(0));
    return s;
}
