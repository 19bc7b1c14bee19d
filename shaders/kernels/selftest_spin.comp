#version 450
// Vulkan core self-test: each invocation runs `steps` dependent xorshift
// steps (which no compiler can fold), so a large dispatch outlasts a short
// timeout. lavapipe stops all loops of an invocation once they have run
// 65535 iterations in total, so keep steps below that and scale the
// workgroup count instead.
layout(local_size_x = 64) in;

layout(set = 0, binding = 0) buffer State { uint state; };
layout(push_constant) uniform Push {
    uint steps;
} push;

void main() {
    uint x = gl_GlobalInvocationID.x | 1u;
    for (uint i = 0u; i < push.steps; ++i) {
        x ^= x << 13u;
        x ^= x >> 17u;
        x ^= x << 5u;
    }
    atomicXor(state, x);
}
