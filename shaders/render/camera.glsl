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
