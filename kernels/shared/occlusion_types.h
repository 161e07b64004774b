/* Occlusion and bounce pass data shared by host and device: parameter structs with explicit
 * padding (no float3: 16 bytes in OpenCL C) checked by size on the host, the sample-table
 * entry, and, for OpenCL C only, the per-lane gather helpers both kernels use. */
#ifndef SEMSHADE_OCCLUSION_TYPES_H
#define SEMSHADE_OCCLUSION_TYPES_H

#include "shared/cl_compat.h"
#include "shared/frame_layout.h"
#include "shared/view.h"

/* Rotation salts (semshade_pixel_rotation) of the three sample sets: the near and far radius
 * share the table's points but get independent per-pixel rotations. */
#define SEMSHADE_SALT_NEAR 0x0a3c5e71u
#define SEMSHADE_SALT_FAR 0x5b7d9f13u
#define SEMSHADE_SALT_BOUNCE 0x2f4e6d8bu

/* One hemisphere sample, shared by every pixel before its rotation: dimensions 0 and 2 as
 * fixed point (rotated per pixel by a wrapping add), dimension 1 as the angle φ = 2π u1
 * (rotated per pixel by the angle-sum identities). Built on the host from sampling.h. */
typedef struct {
    ss_uint u0; /* radius² of the disc point (Malley) */
    ss_uint u2; /* distance fraction λ along the direction (occlusion only) */
    ss_float cosPhi, sinPhi;
} SemshadeSample;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeSample) == 16, "Sample layout");

typedef struct {
    SemshadeView view;
    ss_uint samples;    /* per radius; 0 → V = 1 and the analytic environment */
    ss_uint semantic;   /* 0: no region test (regions still say who casts: 0 never does) */
    ss_uint levelShift; /* one-level kernel: 0 (level k) or 16 (level k+1) */
    ss_uint rotate;     /* per-pixel Cranley–Patterson rotation on/off */
    ss_float nearRadius, farRadius;
    ss_float bias;     /* Å a surface must be in front of a sample to occlude it */
    ss_float strength; /* V' = 1 − s (1 − V) */
    ss_float t;        /* two-level kernel: result = (1 − t) level k + t level k+1 */
    ss_float ambient;  /* environment intensity */
    ss_float pad0, pad1;
    ss_float sky[4]; /* linear RGB, [3] unused */
    ss_float ground[4];
} SemshadeOcclusionParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeOcclusionParams) == 128, "OcclusionParams layout");

typedef struct {
    SemshadeView view;
    ss_uint samples; /* directions per pixel */
    ss_uint steps;   /* fixed steps along each direction */
    ss_uint semantic;
    ss_uint rotate;
    ss_float stepLength; /* bounceRadius / steps */
    ss_float thickness;  /* a depth-buffer surface hides at most this much behind itself */
    ss_float bias;       /* and must be at least this much in front of the step point */
    ss_float area;       /* A_s = π R² / samples, the patch a sender stands for */
    ss_float strength;
    ss_float t; /* level blend, as for occlusion */
    ss_float pad0, pad1;
    ss_float lightDir[3][4];   /* key, fill, back: unit, view space, towards the light */
    ss_float lightColor[3][4]; /* colour × intensity */
} SemshadeBounceParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeBounceParams) == 192, "BounceParams layout");

#ifdef __OPENCL_VERSION__
#include "shared/lanes.h"

/* Per-lane gathers: lane l reads element idx[l]. PoCL turns the explicit component list into
 * 16 scalar loads feeding one vector, which keeps the rest of the sample loop in float16
 * (docs/ARCHITECTURE.md, "Speed on PoCL"); with one lane they are plain loads. */
#if SEMSHADE_LANES == 16
#define SS_CONVERT_FLOATL convert_float16
#define SS_LANES16(F)                                                                                        \
    (F(0), F(1), F(2), F(3), F(4), F(5), F(6), F(7), F(8), F(9), F(a), F(b), F(c), F(d), F(e), F(f))
#define SS_GATHER_AT(k) buf[idx.s##k]
#define SS_GATHER_Q(k) q[idx.s##k]
static inline floatL semshade_gather_float(__global const float* buf, intL idx) {
    return (float16)SS_LANES16(SS_GATHER_AT);
}
static inline uintL semshade_gather_uint(__global const uint* buf, intL idx) {
    return (uint16)SS_LANES16(SS_GATHER_AT);
}
/* depthRegion: one 8-byte load per lane gives depth bits and both regions. */
static inline void semshade_gather_depth_region(__global const uint2* buf, intL idx, uintL* bits,
                                                uintL* regions) {
    /* As 64-bit words, split once: per-component gathers made LLVM assemble two vectors
     * from the same sixteen loads with ~100 shuffles, most of the sample loop. */
    __global const ulong* q = (__global const ulong*)buf;
    const ulong16 v = (ulong16)SS_LANES16(SS_GATHER_Q);
    *bits = convert_uint16(v);
    *regions = convert_uint16(v >> 32);
}
/* Contiguous load of LANES pixels starting at `o` (a multiple of 16). */
static inline void semshade_load_depth_region(__global const uint2* buf, uint o, uintL* bits,
                                              uintL* regions) {
    const uint16 a = vload16(0, (__global const uint*)(buf + o));
    const uint16 b = vload16(1, (__global const uint*)(buf + o));
    *bits = (uint16)(a.even, b.even);
    *regions = (uint16)(a.odd, b.odd);
}
#else
#define SS_CONVERT_FLOATL convert_float
static inline floatL semshade_gather_float(__global const float* buf, intL idx) {
    return buf[idx];
}
static inline uintL semshade_gather_uint(__global const uint* buf, intL idx) {
    return buf[idx];
}
static inline void semshade_gather_depth_region(__global const uint2* buf, intL idx, uintL* bits,
                                                uintL* regions) {
    const uint2 v = buf[idx];
    *bits = v.x;
    *regions = v.y;
}
static inline void semshade_load_depth_region(__global const uint2* buf, uint o, uintL* bits,
                                              uintL* regions) {
    const uint2 v = buf[o];
    *bits = v.x;
    *regions = v.y;
}
#endif

/* semshade_unit for every lane: top 24 bits, exact. */
static inline floatL semshade_unit_l(uintL u) {
    return SS_CONVERT_FLOATL(u >> 8) * (1.0f / 16777216.0f);
}

/* Lane-generic 0/1 from a lane mask (LANE_SEL semantics). */
#define SS_MASK_F(m) LANE_SEL((floatL)(0.0f), (floatL)(1.0f), (m))

/* Orthonormal tangent frame (t, b, n) of a unit normal, branch-free (Duff et al. 2017,
 * "Building an orthonormal basis, revisited"); the host references use the same formula. */
static inline void semshade_basis_l(floatL nx, floatL ny, floatL nz, floatL* tx, floatL* ty, floatL* tz,
                                    floatL* bx, floatL* by, floatL* bz) {
    const floatL sg = copysign((floatL)(1.0f), nz);
    const floatL a = -1.0f / (sg + nz);
    const floatL b = nx * ny * a;
    *tx = 1.0f + sg * nx * nx * a;
    *ty = sg * b;
    *tz = -sg * nx;
    *bx = b;
    *by = sg + ny * ny * a;
    *bz = -ny;
}
#endif

#endif
