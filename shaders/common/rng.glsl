// Counter-based random numbers: the pcg4d hash of Jarzynski and Olano,
// "Hash Functions for GPU Rendering" (JCGT 2020). Stateless, so a path's
// numbers depend only on (pixel/query, sample, bounce, dimension) and the
// GPU and CPU draw identical sequences.

SHARED_FN uvec4 pcg4d(uvec4 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v ^= v >> 16u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

// Four uniform numbers in [0, 1) with 24 bits each, the same in both precisions.
SHARED_FN Real4 uniform4(uvec4 counter) {
    return Real4(pcg4d(counter) >> 8u) * Real(1.0 / 16777216.0);
}
