// Constants and guarded elementary functions. GLSL leaves atan(0, 0), sqrt
// of a negative and asin outside [-1, 1] undefined, has no expm1, and lets
// drivers approximate asin and atan loosely (lavapipe's asin is off by up
// to 4e-4, its atan by 3e-6, while sin and cos are good to 2 ulp); these
// wrappers make both languages agree, to float precision, everywhere.

const Real PI = Real(3.14159265358979323846);
const Real TWO_PI = Real(6.28318530717958647692);
const Real INV_TWO_PI = Real(0.15915494309189533577);

SHARED_FN Real sqr(Real x) { return x * x; }

SHARED_FN Real safeSqrt(Real x) { return sqrt(max(x, Real(0))); }

// asin refined by a Newton step on sin, which the drivers get right. Above
// 1/2 it goes through asin(a) = pi/2 - 2 asin(sqrt((1 - a) / 2)), so the
// step never divides by a cosine near 0.
SHARED_FN Real asinNewtonStep(Real z) {
    Real y = asin(z);
    return y + (z - sin(y)) / cos(y);
}

SHARED_FN Real safeAsin(Real x) {
    Real a = min(abs(x), Real(1));
    Real y = a <= Real(0.5) ? asinNewtonStep(a)
                            : Real(0.5) * PI - Real(2) * asinNewtonStep(sqrt(Real(0.5) * (Real(1) - a)));
    return x < Real(0) ? -y : y;
}

// atan refined by a Newton step on the angle between (x, y) and (cos t, sin t).
SHARED_FN Real safeAtan2(Real y, Real x) {
    if (x == Real(0) && y == Real(0)) return Real(0);
    Real t = atan(y, x);
    Real c = cos(t);
    Real s = sin(t);
    return t + (y * c - x * s) / (x * c + y * s);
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
