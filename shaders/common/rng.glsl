// Stateless random numbers: every number is fixed by (pixel or query,
// sample index, dimension, seed), so the GPU and the CPU draw identical
// sequences and renders with different seeds are independent.
//
// Two samplers draw four numbers at a time:
//   SAMPLER_INDEPENDENT  the pcg4d hash of Jarzynski and Olano, "Hash
//                        Functions for GPU Rendering" (JCGT 2020).
//   SAMPLER_SOBOL        Owen-scrambled Sobol points, padded in 2D pairs
//                        (Burley 2020, "Practical Hash-based Owen
//                        Scrambling"): the pairs (y, z) and (x, w) are each
//                        the first two Sobol dimensions (a (0, 2)-sequence)
//                        at an index shuffled by a nested uniform scramble
//                        and with values Owen scrambled, both seeded by a
//                        hash of (pixel, dimension, seed, pair). So every
//                        aligned block of 2^k of a pixel's samples has one
//                        point in each elementary interval of area 2^-k of
//                        either pair, for every k, and pairs of different
//                        dimensions are decorrelated as independent ones.

const uint SAMPLER_INDEPENDENT = 0u;
const uint SAMPLER_SOBOL = 1u;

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

// 32 random bits as a number in [0, 1) with 24 bits, exact in both precisions.
SHARED_FN Real unitFromBits(uint bits) { return Real(bits >> 8u) * Real(1.0 / 16777216.0); }

SHARED_FN Real4 uniform4(uvec4 counter) {
    uvec4 bits = pcg4d(counter);
    return Real4(unitFromBits(bits.x), unitFromBits(bits.y), unitFromBits(bits.z), unitFromBits(bits.w));
}

// Burley's hash of a bit-reversed value: each output bit depends only on the
// input bits at and below it (additions and multiplications by even
// constants carry upwards only), so on reversed bits it flips each bit by a
// hash of the bits above it, which is Owen scrambling. The constants are
// the paper's.
SHARED_FN uint owenHashReversed(uint reversed, uint seed) {
    uint x = reversed + seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// Nested uniform (Owen) scrambling of 32 bits, most significant bit first.
SHARED_FN uint owenScramble(uint bits, uint seed) {
    return bitfieldReverse(owenHashReversed(bitfieldReverse(bits), seed));
}

// The second Sobol dimension (primitive polynomial x + 1, m_1 = 1, Joe and
// Kuo's first entry): direction numbers v_1 = 2^31, v_k = v_(k-1) ^
// (v_(k-1) >> 1). The first dimension is the bit-reversed index.
SHARED_FN uint sobolSecondDimension(uint index) {
    uint bits = 0u;
    uint direction = 0x80000000u;
    for (uint i = index; i != 0u; i >>= 1u) {
        if ((i & 1u) != 0u) bits ^= direction;
        direction ^= direction >> 1u;
    }
    return bits;
}

// One Owen-scrambled (0, 2)-sequence point: sample `index` of the sequence
// that `seeds` (shuffle, first and second value scramble) pick.
SHARED_FN Real2 scrambledSobolPair(uint index, uvec3 seeds) {
    uint shuffled = owenScramble(index, seeds.x);
    // The first dimension is bitfieldReverse(shuffled): scrambled, its two reversals cancel.
    return Real2(unitFromBits(bitfieldReverse(owenHashReversed(shuffled, seeds.y))),
                 unitFromBits(owenScramble(sobolSecondDimension(shuffled), seeds.z)));
}

// Four numbers of `dimension` (a group of four) for sample `index` of
// pixel or query `stream`: (y, z) one stratified pair, (x, w) another.
SHARED_FN Real4 sample4(uint samplerKind, uint stream, uint index, uint dimension, uint seed) {
    if (samplerKind == SAMPLER_INDEPENDENT) return uniform4(uvec4(stream, index, dimension, seed));
    uvec4 first = pcg4d(uvec4(stream, dimension, seed, 0x51ab01u));
    uvec4 second = pcg4d(uvec4(stream, dimension, seed, 0x51ab02u));
    Real2 yz = scrambledSobolPair(index, uvec3(first.x, first.y, first.z));
    Real2 xw = scrambledSobolPair(index, uvec3(second.x, second.y, second.z));
    return Real4(xw.x, yz.x, yz.y, xw.y);
}
