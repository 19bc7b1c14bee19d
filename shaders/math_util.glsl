// Constants and guarded elementary functions. GLSL leaves atan(0, 0), sqrt
// of a negative and asin outside [-1, 1] undefined, and has no expm1/log1p;
// these wrappers make both languages agree at the edges.

const Real PI = Real(3.14159265358979323846);
const Real TWO_PI = Real(6.28318530717958647692);
const Real INV_TWO_PI = Real(0.15915494309189533577);

SHARED_FN Real sqr(Real x) { return x * x; }

SHARED_FN Real safeSqrt(Real x) { return sqrt(max(x, Real(0))); }

SHARED_FN Real safeAsin(Real x) { return asin(clamp(x, Real(-1), Real(1))); }

SHARED_FN Real safeAtan2(Real y, Real x) {
    return (x == Real(0) && y == Real(0)) ? Real(0) : atan(y, x);
}

// exp(x) - 1 accurate near 0 in either precision (Kahan's trick: the
// rounding error of exp(x) cancels in (u - 1) / log(u)).
SHARED_FN Real expm1Accurate(Real x) {
    Real u = exp(x);
    if (u == Real(1)) return x;
    Real um1 = u - Real(1);
    if (um1 == Real(-1)) return Real(-1);
    return um1 * x / log(u);
}

// Angle wrapped into [-pi, pi).
SHARED_FN Real wrapAngle(Real x) {
    return x - TWO_PI * floor((x + PI) * INV_TWO_PI);
}

// Sine and cosine of an angle given by both, so rotations stay exact.
struct SinCos {
    Real s;
    Real c;
};
