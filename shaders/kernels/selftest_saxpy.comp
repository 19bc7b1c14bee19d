#version 450
#extension GL_GOOGLE_include_directive : require
// Vulkan core self-test: y = a x + y + OFFSET. The workgroup size and OFFSET
// are specialization constants, a and n push constants.
#include "common/glsl_prelude.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const float OFFSET = 0.0;

layout(set = 0, binding = 0) readonly buffer X { Real x[]; };
layout(set = 0, binding = 1) buffer Y { Real y[]; };
layout(push_constant) uniform Push {
    Real a;
    uint n;
} push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < push.n) y[i] = push.a * x[i] + y[i] + OFFSET;
}
