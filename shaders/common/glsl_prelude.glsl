// GLSL side of the single-source shader math: the names that
// host/math/glsl_prelude.h gives C++. Kernels include this first.
#ifndef GLSL_PRELUDE_GLSL
#define GLSL_PRELUDE_GLSL

#define SHARED_FN
#define Real float
#define Real2 vec2
#define Real3 vec3
#define Real4 vec4
const Real REAL_EPSILON = 1.1920929e-7;
const Real REAL_MAX = 3.4028235e38;

#endif
