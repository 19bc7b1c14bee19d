// Frames, direction sampling and multiple importance sampling for the path
// tracer (shared GLSL/C++ math, see docs/conventions.md).

const Real FOUR_PI = Real(12.56637061435917295384);
const Real INV_PI = Real(0.31830988618379067154);

SHARED_FN Real luminance(Real3 c) { return dot(c, LUMINANCE_WEIGHTS); }

// An orthonormal frame; directions go to local coordinates (x, y, z) and back.
struct ShadingFrame {
    Real3 x;
    Real3 y;
    Real3 z;
};

SHARED_FN Real3 frameToLocal(ShadingFrame f, Real3 w) { return Real3(dot(w, f.x), dot(w, f.y), dot(w, f.z)); }

SHARED_FN Real3 frameToWorld(ShadingFrame f, Real3 w) { return f.x * w.x + f.y * w.y + f.z * w.z; }

// A frame with z = n (unit), branch-free apart from the sign (Duff et al. 2017).
SHARED_FN ShadingFrame frameAroundNormal(Real3 n) {
    Real signZ = n.z >= Real(0) ? Real(1) : Real(-1);
    Real a = Real(-1) / (signZ + n.z);
    Real b = n.x * n.y * a;
    ShadingFrame f;
    f.x = Real3(Real(1) + signZ * n.x * n.x * a, signZ * b, -signZ * n.x);
    f.y = Real3(b, signZ + n.y * n.y * a, -n.y);
    f.z = n;
    return f;
}

// The hair BSDF's frame at a fibre hit (docs/conventions.md): x along the
// unit tangent, z the part of wo (unit, towards the viewer) perpendicular to
// the tangent, y = z cross x. In this frame phi_o = pi/2 and the hit lies at
// h * radius along y, so the h that goes with it is -CurveHit.h (see
// hairOffsetInFrame). wo along the tangent leaves z undefined; any
// perpendicular will do, since h is then 0.
SHARED_FN ShadingFrame fibreFrame(Real3 tangent, Real3 wo) {
    Real3 across = wo - tangent * dot(wo, tangent);
    Real acrossLength = length(across);
    ShadingFrame f;
    f.x = tangent;
    if (acrossLength > REAL_EPSILON) {
        f.z = across / acrossLength;
        f.y = cross(f.z, f.x);
    } else {
        ShadingFrame around = frameAroundNormal(tangent);
        f.y = around.x;
        f.z = around.y;
    }
    return f;
}

// curve_intersect.glsl measures h along cross(ray dir, tangent), which is
// -y of fibreFrame; the BSDF wants the offset along +y.
SHARED_FN Real hairOffsetInFrame(Real curveHitH) { return -curveHitH; }

SHARED_FN Real3 sampleUniformSphere(Real2 u) {
    Real z = Real(1) - Real(2) * u.x;
    Real r = safeSqrt((Real(1) - z) * (Real(1) + z));
    Real phi = TWO_PI * u.y;
    return Real3(r * cos(phi), r * sin(phi), z);
}

// Cosine-weighted about +z (pdf cos / pi), by the polar map of the disc.
SHARED_FN Real3 sampleCosineHemisphere(Real2 u) {
    Real r = sqrt(u.x);
    Real phi = TWO_PI * u.y;
    return Real3(r * cos(phi), r * sin(phi), safeSqrt(Real(1) - u.x));
}

// Uniform over the cone about +z with 1 - cos(half angle) = oneMinusCosMax.
// Written in 1 - cos so that the sun's 0.27 degree cone (1 - cos = 1e-5)
// keeps its precision in float.
SHARED_FN Real3 sampleUniformCone(Real2 u, Real oneMinusCosMax) {
    Real oneMinusCos = u.x * oneMinusCosMax;
    Real sinTheta = safeSqrt(oneMinusCos * (Real(2) - oneMinusCos));
    Real phi = TWO_PI * u.y;
    return Real3(sinTheta * cos(phi), sinTheta * sin(phi), Real(1) - oneMinusCos);
}

SHARED_FN Real uniformConePdf(Real oneMinusCosMax) { return Real(1) / (TWO_PI * oneMinusCosMax); }

// Whether unit w lies in the cone of unit axis with 1 - cos(half angle) =
// oneMinusCosMax: 1 - cos = |w - axis|^2 / 2, free of cancellation.
SHARED_FN bool insideCone(Real3 w, Real3 axis, Real oneMinusCosMax) {
    Real3 d = w - axis;
    return Real(0.5) * dot(d, d) <= oneMinusCosMax;
}

// Veach's power heuristic (beta = 2) for the strategy with pdf a against b,
// written with the smaller over the larger so that no square overflows.
SHARED_FN Real powerHeuristic(Real a, Real b) {
    if (a <= Real(0)) return Real(0);
    if (b <= Real(0)) return Real(1);
    if (a >= b) {
        Real r = b / a;
        return Real(1) / (Real(1) + r * r);
    }
    Real r = a / b;
    return r * r / (Real(1) + r * r);
}
