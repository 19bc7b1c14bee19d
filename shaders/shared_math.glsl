// Every file of math shared by the GPU kernels and the C++ reference, in
// dependency order. Shared files carry no include guards of their own
// because C++ includes this list once per precision (host/shader_math.h);
// kernels include this file once, after glsl_prelude.glsl.
#include "math_util.glsl"
#include "rng.glsl"
#include "hair_bsdf.glsl"
#include "render_sampling.glsl"
#include "camera.glsl"
#include "lights.glsl"
#include "diffuse_bsdf.glsl"
