#version 450
// Vulkan core self-test: writes the vkCmdDispatchIndirect arguments that
// cover n items with workgroups of localSize.
layout(local_size_x = 1) in;

layout(set = 0, binding = 0) writeonly buffer Args { uint groups[3]; };
layout(push_constant) uniform Push {
    uint n;
    uint localSize;
} push;

void main() {
    groups[0] = (push.n + push.localSize - 1u) / push.localSize;
    groups[1] = 1u;
    groups[2] = 1u;
}
