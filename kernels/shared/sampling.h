/* Sample sequences for the hemisphere passes (occlusion, bounce), valid OpenCL C and host C++.
 *
 * Every sample coordinate is a 32-bit fixed-point number u / 2^32 in [0, 1). Keeping the
 * sequence in integers until the last step makes host and device produce bit-identical
 * points (no divisions or transcendental calls whose rounding differs between compilers),
 * so the tests' double-precision references evaluate exactly the same samples:
 *
 *   - Halton points: radical inverses in bases 2, 3, 5 (dimensions 0, 1, 2), computed in
 *     integers (reversed digits r over b^k, then floor(r · 2^32 / b^k));
 *   - the hashed-random alternative (Settings::halton off): a 32-bit hash per (index, dim);
 *   - the Cranley–Patterson rotation (Settings::pixelRotation): a per-pixel offset added
 *     modulo 1, i.e. a wrapping 32-bit addition of fixed-point numbers;
 *   - progressive refinement: frame f uses sequence indices 1 + f·N … (f+1)·N, so frames
 *     accumulated together form one longer Halton run per pixel. Index 0 (the origin in
 *     every dimension) is skipped.
 *
 * Only the final fixed → float conversion (semshade_unit: the top 24 bits, exact) and the
 * direction mapping use floating point. Directions come from Malley's method: a uniform
 * point on the unit disc, lifted to the hemisphere, is cosine-distributed (PBRT 3 §13.6.3).
 * The disc point is polar, r = sqrt(u0), φ = 2π u1, so that a rotation of u1 is a rotation
 * of φ: kernels apply the per-pixel rotation of dimension 1 with the angle-sum identities
 * instead of calling sin/cos per sample and lane (see semshade_malley). */
#ifndef SEMSHADE_SAMPLING_H
#define SEMSHADE_SAMPLING_H

#include "shared/cl_compat.h"

#ifdef __OPENCL_VERSION__
typedef ulong ss_ulong;
#define SS_SQRT sqrt
#define SS_COS cos
#define SS_SIN sin
#else
#include <cmath>
typedef uint64_t ss_ulong;
#define SS_SQRT std::sqrt
#define SS_COS std::cos
#define SS_SIN std::sin
#endif

#define SEMSHADE_TWO_PI_F 6.28318530717958647692f

/* The hashes are written once, as a macro over the integer type, so kernels instantiate the
 * very same functions for vector lanes (SEMSHADE_DEFINE_HASHES(uint16, _l)).
 *   hash:            Wellons' "lowbias32", every input bit affects every output bit;
 *   hash2:           two words;
 *   pixel_hash:      a pixel's identity, computed once per pixel;
 *   rotation:        Cranley–Patterson offset of dimension `dim` for sample set `salt`
 *                    (the near and far radius get independent offsets). */
#define SEMSHADE_DEFINE_HASHES(T, SUFFIX)                                                                    \
    static inline T semshade_hash##SUFFIX(T x) {                                                             \
        x ^= x >> 16;                                                                                        \
        x *= 0x7feb352du;                                                                                    \
        x ^= x >> 15;                                                                                        \
        x *= 0x846ca68bu;                                                                                    \
        x ^= x >> 16;                                                                                        \
        return x;                                                                                            \
    }                                                                                                        \
    static inline T semshade_hash2##SUFFIX(T a, T b) {                                                       \
        return semshade_hash##SUFFIX(a ^ semshade_hash##SUFFIX(b + 0x9e3779b9u));                            \
    }                                                                                                        \
    static inline T semshade_pixel_hash##SUFFIX(T x, T y) {                                                  \
        return semshade_hash2##SUFFIX(x, y);                                                                 \
    }                                                                                                        \
    static inline T semshade_rotation##SUFFIX(T pixelHash, T salt, T dim) {                                  \
        return semshade_hash2##SUFFIX(pixelHash ^ salt, dim);                                                \
    }

SEMSHADE_DEFINE_HASHES(ss_uint, )

/* Cranley–Patterson offset of dimension `dim` for pixel (x, y) and sample set `salt`. */
static inline ss_uint semshade_pixel_rotation(ss_uint x, ss_uint y, ss_uint salt, ss_uint dim) {
    return semshade_rotation(semshade_pixel_hash(x, y), salt, dim);
}

/* Radical inverse of `index` in `base` as fixed point, using at most `digits` digits
 * (base^digits must stay below 2^32, so r << 32 fits in 64 bits). Dropping the higher digits
 * of the index drops the lowest digits of the result, far below the 24 bits kept. */
static inline ss_uint semshade_radical_inverse(ss_uint index, ss_uint base, ss_uint digits) {
    ss_ulong r = 0, d = 1;
    for (ss_uint k = 0; k < digits && index != 0u; ++k) {
        r = r * base + index % base;
        index /= base;
        d *= base;
    }
    return (ss_uint)((r << 32) / d);
}

/* Base 2 is a bit reversal. */
static inline ss_uint semshade_radical_inverse2(ss_uint i) {
    i = (i << 16) | (i >> 16);
    i = ((i & 0x00ff00ffu) << 8) | ((i & 0xff00ff00u) >> 8);
    i = ((i & 0x0f0f0f0fu) << 4) | ((i & 0xf0f0f0f0u) >> 4);
    i = ((i & 0x33333333u) << 2) | ((i & 0xccccccccu) >> 2);
    i = ((i & 0x55555555u) << 1) | ((i & 0xaaaaaaaau) >> 1);
    return i;
}

/* Dimension `dim` (0, 1, 2) of point `index` of the sequence: Halton (bases 2, 3, 5) or, with
 * halton == 0, hashed random numbers. 3^20 and 5^13 are the largest powers below 2^32. */
static inline ss_uint semshade_sequence(ss_uint index, ss_uint dim, ss_uint halton) {
    if (!halton) return semshade_hash2(index, 0x68e31da4u + dim * 0x1b56c4e9u);
    if (dim == 0u) return semshade_radical_inverse2(index);
    if (dim == 1u) return semshade_radical_inverse(index, 3u, 20u);
    return semshade_radical_inverse(index, 5u, 13u);
}

/* Sequence index of sample i (0 ≤ i < count) of frame `frameIndex`. */
static inline ss_uint semshade_sequence_index(ss_uint i, ss_uint count, ss_uint frameIndex) {
    return 1u + frameIndex * count + i;
}

/* Fixed point → float in [0, 1): the top 24 bits, converted exactly. */
static inline ss_float semshade_unit(ss_uint u) {
    return (ss_float)(u >> 8) * (1.0f / 16777216.0f);
}

/* Subpixel offset (pixels, in [-0.5, 0.5)) of the pixel grid in refined frame `frame`, axis
 * `dim` (0: x, 1: y): Halton point `frame` in bases 2 and 3, shifted by 1/2 modulo 1 and
 * centred, so frame 0 samples the pixel centres (a plain frame's grid) and any run of frames
 * covers the pixel evenly. The shift is exact in fixed point (wrap-around is the modulo). */
static inline ss_float semshade_pixel_jitter(ss_uint frame, ss_uint dim) {
    const ss_uint h = dim == 0u ? semshade_radical_inverse2(frame) : semshade_radical_inverse(frame, 3u, 20u);
    return semshade_unit(h + 0x80000000u) - 0.5f;
}

/* Malley's method: disc point (sqrt(u0) cos φ, sqrt(u0) sin φ), φ = 2π u1, lifted to
 * z = sqrt(1 − u0). The result is cosine-distributed about +z: pdf cosθ / π. 1 − u0 ≥ 2^-24,
 * so z > 0 and the direction is never tangent. */
static inline void semshade_malley(ss_float u0, ss_float u1, ss_float* x, ss_float* y, ss_float* z) {
    const ss_float r = SS_SQRT(u0);
    const ss_float phi = SEMSHADE_TWO_PI_F * u1;
    *x = r * SS_COS(phi);
    *y = r * SS_SIN(phi);
    *z = SS_SQRT(1.0f - u0);
}

#endif
