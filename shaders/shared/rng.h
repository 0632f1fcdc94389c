// Counter-based random numbers: every value is a pure hash of (seed, pixel, sample index,
// bounce, dimension), so an image does not depend on the order in which kernels or queues run.
// The mixing follows the structure of xxHash32 for five 32-bit words (multiply by odd primes,
// rotate, final avalanche); uint arithmetic wraps in both GLSL and C++.
#ifndef VKSKEL_SHARED_RNG_H
#define VKSKEL_SHARED_RNG_H

#include "shared/prelude.h"

SHARED_BEGIN

const uint RNG_PRIME_2 = 2246822519u;
const uint RNG_PRIME_3 = 3266489917u;
const uint RNG_PRIME_4 = 668265263u;
const uint RNG_PRIME_5 = 374761393u;

// Rotate left by r bits (0 < r < 32).
SHARED_INLINE uint rng_rotl(uint x, uint r) {
    return (x << r) | (x >> (32u - r));
}

// Absorb one 32-bit word into the running hash.
SHARED_INLINE uint rng_absorb(uint h, uint word) {
    return rng_rotl(h + word * RNG_PRIME_3, 17u) * RNG_PRIME_4;
}

// Final avalanche: every input bit affects every output bit.
SHARED_INLINE uint rng_avalanche(uint h) {
    h ^= h >> 15u;
    h *= RNG_PRIME_2;
    h ^= h >> 13u;
    h *= RNG_PRIME_3;
    h ^= h >> 16u;
    return h;
}

// The 32-bit hash of the five counters.
SHARED_INLINE uint rng_hash(uint seed, uint pixel, uint sample_index, uint bounce, uint dimension) {
    uint h = seed + RNG_PRIME_5 + 20u;
    h = rng_absorb(h, pixel);
    h = rng_absorb(h, sample_index);
    h = rng_absorb(h, bounce);
    h = rng_absorb(h, dimension);
    return rng_avalanche(h);
}

// The top 24 bits as a float in [0, 1): exactly representable, never 1.
SHARED_INLINE float rng_to_float(uint h) {
    return float(h >> 8u) * (1.0f / 16777216.0f);
}

// One uniform number in [0, 1).
SHARED_INLINE float rng_float(uint seed, uint pixel, uint sample_index, uint bounce,
                              uint dimension) {
    return rng_to_float(rng_hash(seed, pixel, sample_index, bounce, dimension));
}

// Two uniform numbers in [0, 1)^2 from dimensions `dimension` and `dimension + 1`.
SHARED_INLINE vec2 rng_float2(uint seed, uint pixel, uint sample_index, uint bounce,
                              uint dimension) {
    return vec2(rng_float(seed, pixel, sample_index, bounce, dimension),
                rng_float(seed, pixel, sample_index, bounce, dimension + 1u));
}

// The counters of one path vertex; `dimension` advances with every number drawn.
struct RngKey {
    uint seed;
    uint pixel;
    uint sample_index;
    uint bounce;
    uint dimension;
};

// A key for the first dimension of a vertex.
SHARED_INLINE RngKey rng_key(uint seed, uint pixel, uint sample_index, uint bounce) {
    RngKey key;
    key.seed = seed;
    key.pixel = pixel;
    key.sample_index = sample_index;
    key.bounce = bounce;
    key.dimension = 0u;
    return key;
}

// The next number of a vertex.
SHARED_INLINE float rng_next(INOUT(RngKey) key) {
    float u = rng_float(key.seed, key.pixel, key.sample_index, key.bounce, key.dimension);
    key.dimension += 1u;
    return u;
}

// The next two numbers of a vertex.
SHARED_INLINE vec2 rng_next2(INOUT(RngKey) key) {
    float a = rng_next(key);
    float b = rng_next(key);
    return vec2(a, b);
}

// The next three numbers of a vertex.
SHARED_INLINE vec3 rng_next3(INOUT(RngKey) key) {
    float a = rng_next(key);
    float b = rng_next(key);
    float c = rng_next(key);
    return vec3(a, b, c);
}

SHARED_END

#endif
