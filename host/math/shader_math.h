// The shared shader math (shaders/shared_math.glsl for the BSDF and
// sampling, shaders/shared_geometry.glsl for curves and the BVH), compiled
// as C++ in both precisions: hairvk::f32 matches the GPU kernels,
// hairvk::f64 is the accuracy reference. The buffer accessors the shared
// geometry declares are defined over the host-side views of
// math/bvh_records.h (math/geometry_access.h).
#pragma once

#include "math/bvh_records.h"
#include "math/glsl_prelude.h"

namespace hairvk::f32 {
HAIRVK_GLSL_TYPES(float)
#include "shared_math.glsl"
#include "shared_geometry.glsl"
#include "math/geometry_access.h"
}  // namespace hairvk::f32

namespace hairvk::f64 {
HAIRVK_GLSL_TYPES(double)
#include "shared_math.glsl"
#include "shared_geometry.glsl"
#include "math/geometry_access.h"
}  // namespace hairvk::f64
