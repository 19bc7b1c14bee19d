// The path tracer's shared math (shaders/shared_render.glsl) as C++, in
// both precisions, next to the rest of the shared math (shader_math.h):
// hairvk::f32 is what the GPU renderer runs, hairvk::f64 the reference.
#pragma once

#include "math/scene_records.h"
#include "math/shader_math.h"

namespace hairvk::f32 {
#include "shared_render.glsl"
#include "math/scene_access.h"
}  // namespace hairvk::f32

namespace hairvk::f64 {
#include "shared_render.glsl"
#include "math/scene_access.h"
}  // namespace hairvk::f64
