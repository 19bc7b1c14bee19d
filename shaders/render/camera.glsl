// Pinhole camera (shared GLSL/C++ math).

struct PinholeCamera {
    Real3 eye;
    Real3 forward;  // unit, towards the target
    Real3 right;    // half the film's width at distance 1
    Real3 up;       // half the film's height at distance 1
};

// vfov is the full vertical field of view in radians; aspect = width / height.
// up need not be perpendicular to the view direction, only not parallel.
SHARED_FN PinholeCamera pinholeCameraLookAt(Real3 eye, Real3 target, Real3 up, Real vfov, Real aspect) {
    PinholeCamera c;
    c.eye = eye;
    c.forward = normalize(target - eye);
    Real3 rightDir = normalize(cross(c.forward, up));
    Real3 upDir = cross(rightDir, c.forward);
    Real halfHeight = tan(Real(0.5) * vfov);
    c.right = rightDir * (halfHeight * aspect);
    c.up = upDir * halfHeight;
    return c;
}

// Unit direction through film position (0, 0) = top left .. (1, 1) = bottom right.
SHARED_FN Real3 pinholeCameraRay(PinholeCamera c, Real2 film) {
    Real3 d = c.forward + c.right * (Real(2) * film.x - Real(1)) + c.up * (Real(1) - Real(2) * film.y);
    return normalize(d);
}

// Pixel filters, applied by importance sampling: each camera ray goes
// through the pixel centre plus an offset drawn from the filter, with weight
// 1 (the filters are positive and sampled exactly), so the film keeps plain
// averages. All are separable, f(x) f(y), over a support of
// pixelFilterSupport(width) pixels centred on the pixel; the width means
// what Cycles' film filter width means (intern/cycles/scene/film.cpp), so a
// scene's filter matches Blender's of the same name and width:
//   PIXEL_FILTER_BOX              uniform over the width (1 = the pixel).
//   PIXEL_FILTER_GAUSSIAN         exp(-x^2 / (2 sigma^2)) with sigma = width / 4,
//                                 Cycles' sigma, cut at 3 sigma (support 1.5 x
//                                 width). Cycles cuts at 6 sigma; the 0.27%
//                                 of its weight per axis beyond 3 sigma is
//                                 left out, so that float keeps the tails'
//                                 CDF exact.
//   PIXEL_FILTER_BLACKMAN_HARRIS  the 4-term Blackman-Harris window over
//                                 [-width, width] (support 2 x width;
//                                 Cycles' default, width 1.5).
const uint PIXEL_FILTER_BOX = 0u;
const uint PIXEL_FILTER_GAUSSIAN = 1u;
const uint PIXEL_FILTER_BLACKMAN_HARRIS = 2u;

// Blackman-Harris coefficients (Harris 1978): w(t) = a0 - a1 cos(2 pi t) +
// a2 cos(4 pi t) - a3 cos(6 pi t) for t in [0, 1]; its integral is a0.
const Real BLACKMAN_HARRIS_A0 = Real(0.35875);
const Real BLACKMAN_HARRIS_A1 = Real(0.48829);
const Real BLACKMAN_HARRIS_A2 = Real(0.14128);
const Real BLACKMAN_HARRIS_A3 = Real(0.01168);

// erf by Abramowitz and Stegun 7.1.26 (absolute error <= 1.5e-7), x >= 0.
SHARED_FN Real erfNonNegative(Real x) {
    Real t = Real(1) / (Real(1) + Real(0.3275911) * x);
    Real poly = t * (Real(0.254829592) +
                     t * (Real(-0.284496736) + t * (Real(1.421413741) + t * (Real(-1.453152027) + t * Real(1.061405429)))));
    return Real(1) - poly * exp(-x * x);
}

// The whole support of a filter of this width, in pixels.
SHARED_FN Real pixelFilterSupport(uint pixelFilter, Real width) {
    if (pixelFilter == PIXEL_FILTER_GAUSSIAN) return Real(1.5) * width;
    if (pixelFilter == PIXEL_FILTER_BLACKMAN_HARRIS) return Real(2) * width;
    return width;
}

// The filter's normalised CDF and density over t in [0, 1/2], the lower
// half of [0, 1] = the support (both filters are symmetric).
struct FilterCdfValue {
    Real cdf;
    Real density;
};

SHARED_FN FilterCdfValue pixelFilterLowerHalf(uint pixelFilter, Real t) {
    FilterCdfValue v;
    if (pixelFilter == PIXEL_FILTER_GAUSSIAN) {
        // x / sigma = 6 (t - 1/2); CDF from the cut at -3 sigma.
        Real s = Real(6) * (Real(0.5) - t) / sqrt(Real(2));
        Real norm = erfNonNegative(Real(3) / sqrt(Real(2)));
        v.cdf = Real(0.5) * (norm - erfNonNegative(s)) / norm;
        v.density = Real(6) / sqrt(TWO_PI) * exp(-s * s) / norm;
    } else {
        Real a = TWO_PI * t;
        v.cdf = (BLACKMAN_HARRIS_A0 * t - BLACKMAN_HARRIS_A1 * sin(a) / TWO_PI +
                 BLACKMAN_HARRIS_A2 * sin(Real(2) * a) / (Real(2) * TWO_PI) -
                 BLACKMAN_HARRIS_A3 * sin(Real(3) * a) / (Real(3) * TWO_PI)) /
                BLACKMAN_HARRIS_A0;
        v.density = (BLACKMAN_HARRIS_A0 - BLACKMAN_HARRIS_A1 * cos(a) + BLACKMAN_HARRIS_A2 * cos(Real(2) * a) -
                     BLACKMAN_HARRIS_A3 * cos(Real(3) * a)) /
                    BLACKMAN_HARRIS_A0;
    }
    return v;
}

// t in [0, 1] distributed as the filter, from u in [0, 1): the CDF inverted
// by Newton's method kept inside a shrinking bracket (bisection when a step
// leaves it). The lower half is solved and mirrored, so both tails keep
// float precision.
SHARED_FN Real samplePixelFilter1D(uint pixelFilter, Real u) {
    if (pixelFilter == PIXEL_FILTER_BOX) return u;
    bool upper = u > Real(0.5);
    Real target = upper ? Real(1) - u : u;
    Real lo = Real(0);
    Real hi = Real(0.5);
    Real t = Real(0.5) * target + Real(0.125);
    for (int i = 0; i < 24; ++i) {
        FilterCdfValue v = pixelFilterLowerHalf(pixelFilter, t);
        Real error = v.cdf - target;
        if (error > Real(0)) hi = t; else lo = t;
        Real step = v.density > Real(0) ? error / v.density : REAL_MAX;
        Real next = t - step;
        if (!(next >= lo && next <= hi)) {
            next = Real(0.5) * (lo + hi);
        } else if (abs(step) <= Real(4) * REAL_EPSILON * max(t, Real(1e-4))) {
            t = next;
            break;
        }
        t = next;
    }
    return upper ? Real(1) - t : t;
}

// The film position offset from the pixel centre, in pixels.
SHARED_FN Real2 samplePixelFilter(uint pixelFilter, Real width, Real2 u) {
    return (Real2(samplePixelFilter1D(pixelFilter, u.x), samplePixelFilter1D(pixelFilter, u.y)) - Real2(Real(0.5))) *
           pixelFilterSupport(pixelFilter, width);
}
