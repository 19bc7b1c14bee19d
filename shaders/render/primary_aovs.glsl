// The passes (AOVs) a compositor takes from a camera ray's first hit
// (shared GLSL/C++ math; docs/outputs.md): the CPU renderer adds them per
// sample beside the radiance, the GPU's render_shade stores them at round 0
// when the kernels are specialised for AOVs. The film averages them over a
// pixel's samples, so they are filtered as the colour is.

struct PrimaryAovs {
    Real coverage;  // 1: the ray hit hair, a surface or a sphere light; 0: it left the scene
    Real depth;     // camera-space z of the hit (along the view axis); 0 for a miss
    Real3 normal;   // world space, unit, facing the ray; 0 for a miss
    Real3 tangent;  // hair: the fibre's unit tangent, world space; 0 elsewhere
};

// `dir` is the camera ray's direction. On hair the normal is that of the
// fibre's round cross-section where the ray met it: in the fibre frame
// (fibreFrame, z towards the ray's origin across the fibre) it is
// (0, h, sqrt(1 - h^2)) for the offset h across the fibre.
SHARED_FN PrimaryAovs primaryAovs(PinholeCamera camera, Real3 dir, SurfaceHit hit) {
    PrimaryAovs a;
    a.coverage = Real(0);
    a.depth = Real(0);
    a.normal = Real3(Real(0));
    a.tangent = Real3(Real(0));
    if (hit.kind == SURFACE_MISS) return a;
    a.coverage = Real(1);
    a.depth = dot(hit.position - camera.eye, camera.forward);
    if (hit.kind == SURFACE_HAIR) {
        ShadingFrame f = fibreFrame(hit.direction, -dir);
        a.normal = f.y * hit.h + f.z * safeSqrt(Real(1) - hit.h * hit.h);
        a.tangent = hit.direction;
    } else {
        a.normal = dot(hit.direction, dir) <= Real(0) ? hit.direction : -hit.direction;
    }
    return a;
}
