/* Key-light shadows by a screen-space march of the depth buffer (the paper's ⊗9, [Val14]):
 * hierarchy-aware, so a region's own detail does not shadow itself. Parameters and the step
 * rule: kernels/shared/shadow_types.h.
 *
 * One work-item marches SEMSHADE_LANES pixels of a row together. A lane stops when it is
 * blocked (at both levels, in two-level mode), when its step leaves the screen, or when the
 * step reaches the eye plane: a projected ray leaves the (convex) screen once and never comes
 * back, so a stopped lane is final and unblocked. The work-item ends when every lane has
 * stopped. Flags and regions of a step's pixels are read only when some lane's depth test
 * passed: most steps cost one gather.
 *
 * Output per pixel: 1 blocked, 0 lit (or a blend of the two levels' answers with t); 0 on
 * pixels that do not receive shadows, on background and on the padding. The bilateral blur
 * turns the jittered binary answer into soft shadows. */
#include "shared/frame_layout.h"
#include "shared/lanes.h"
#include "shared/shadow_types.h"

#if SEMSHADE_LANES == 16
#define LANE_IOTA_INT ((intL)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#define LANE_FALSE ((intL)(0))
#define CONVERT_FLOATL convert_float16
#define CONVERT_UINTL convert_uint16
#else
#define LANE_IOTA_INT 0
#define LANE_FALSE 0
#define CONVERT_FLOATL convert_float
#define CONVERT_UINTL convert_uint
#endif

/* p[i] per lane. Every index is in bounds (stopped lanes read their own pixel), so the loads
 * need no mask; written as one vector literal, which PoCL compiles to straight-line loads
 * (2.5× faster in this kernel than a loop through a private array). */
#if SEMSHADE_LANES == 16
#define GATHER_L(T, p, i)                                                                                    \
    ((T)((p)[(i).s0], (p)[(i).s1], (p)[(i).s2], (p)[(i).s3], (p)[(i).s4], (p)[(i).s5], (p)[(i).s6],          \
         (p)[(i).s7], (p)[(i).s8], (p)[(i).s9], (p)[(i).sa], (p)[(i).sb], (p)[(i).sc], (p)[(i).sd],          \
         (p)[(i).se], (p)[(i).sf]))
#else
#define GATHER_L(T, p, i) ((p)[i])
#endif

/* Blocks lanes of `cand` whose step pixel casts shadows and (region modes) lies in another
 * region than the receiver; updates the level-k and level-k+1 answers. */
static void test_casters(const SemshadeShadowParams* P, intL cand, intL index, __global const uint* flags,
                         __global const uint* regionK, __global const uint* regionK1, uintL ownK, uintL ownK1,
                         intL* blockedK, intL* blockedK1) {
    const uintL fb = GATHER_L(uintL, flags, index);
    const intL casts = cand & ((fb & SEMSHADE_FLAG_CASTS_SHADOW) != 0u);
    if (P->mode == SEMSHADE_SHADOW_PLAIN) {
        *blockedK |= casts;
    } else {
        *blockedK |= casts & (GATHER_L(uintL, regionK, index) != ownK);
        if (P->mode == SEMSHADE_SHADOW_TWO_LEVELS)
            *blockedK1 |= casts & (GATHER_L(uintL, regionK1, index) != ownK1);
    }
}

/* regionK is the receiver's (and casters') region buffer of the evaluated level in ONE_LEVEL
 * mode, level k in TWO_LEVELS mode; regionK1 is read only in TWO_LEVELS mode. */
__kernel void shadow_march(const SemshadeShadowParams P, __global const float* position,
                           __global const float* normal, __global const float* depth,
                           __global const uint* flags, __global const uint* regionK,
                           __global const uint* regionK1, __global float* shadow) {
    const int x0 = (int)get_global_id(0) * SEMSHADE_LANES;
    const int y = (int)get_global_id(1);
    const int pitch = (int)P.view.pitch;
    const int o = y * pitch + x0;
    const intL x = x0 + LANE_IOTA_INT;
    const float W = (float)P.view.width, H = (float)P.view.height;

    const floatL z = LOAD_L(o, depth);
    const uintL ownFlags = LOAD_L(o, flags);
    /* (intL)(y): a scalar comparison yields 1, not the all-bits mask vector lanes need. */
    intL alive = (x < (int)P.view.width) & ((intL)(y) < (int)P.view.height) & (z > 0.0f) &
                 ((ownFlags & SEMSHADE_FLAG_RECEIVES_SHADOW) != 0u);
    intL blockedK = LANE_FALSE, blockedK1 = LANE_FALSE;

    if (LANE_ANY(alive)) {
        const uint plane = P.plane;
        const floatL nx = LOAD_L(o, normal), ny = LOAD_L(o, normal + plane),
                     nz = LOAD_L(o, normal + 2 * plane);
        /* Start `lift` (offsetPixels footprints) above the surface, against self-shadowing. Raised
         * along the pixel's own view ray, the start still projects onto its own pixel, so it can
         * never land on a neighbouring silhouette (a dark fringe around every object with a
         * frontal light); only at grazing angles, where the ray would need more than
         * SEMSHADE_SHADOW_MAX_RAY_OFFSET footprints to gain that height, does the rest go along
         * the normal. */
        const floatL fp = P.footprint0 + P.footprintPerZ * z;
        const floatL lift = P.offsetPixels * fp;
        const floatL px0 = LOAD_L(o, position), py0 = LOAD_L(o, position + plane),
                     pz0 = LOAD_L(o, position + 2 * plane);
        floatL rx = (floatL)(0.0f), ry = (floatL)(0.0f), rz = (floatL)(1.0f);
        if (!P.view.orthographic) {
            const floatL inv = rsqrt(px0 * px0 + py0 * py0 + pz0 * pz0);
            rx = px0 * inv;
            ry = py0 * inv;
            rz = pz0 * inv;
        }
        const floatL cosView = fmax(-(nx * rx + ny * ry + nz * rz), 0.0f);
        const floatL along = fmin(lift, SEMSHADE_SHADOW_MAX_RAY_OFFSET * fp * cosView);
        const floatL alongRay = along / fmax(cosView, 1e-6f); /* 0 when cosView is 0 */
        const floatL alongNormal = lift - along;
        const floatL sx0 = px0 - alongRay * rx + alongNormal * nx;
        const floatL sy0 = py0 - alongRay * ry + alongNormal * ny;
        const floatL sz0 = pz0 - alongRay * rz + alongNormal * nz;
        const uintL ownK = P.mode != SEMSHADE_SHADOW_PLAIN ? LOAD_L(o, regionK) : (uintL)(0u);
        const uintL ownK1 = P.mode == SEMSHADE_SHADOW_TWO_LEVELS ? LOAD_L(o, regionK1) : (uintL)(0u);
        uintL h;
        SEMSHADE_SHADOW_HASH(h, CONVERT_UINTL(x), (uint)y, P.seed);
        const floatL jitter = CONVERT_FLOATL(h >> 8u) * SEMSHADE_SHADOW_JITTER_SCALE;
        /* Perspective steps at or behind the eye stop; orthographic ones at the view plane. */
        const float zMin = P.view.orthographic ? P.view.nearZ : fmax(P.view.nearZ, 1e-6f);
        const float Lx = P.light[0], Ly = P.light[1], Lz = P.light[2];
        const float halfW = 0.5f * W, halfH = 0.5f * H, kx = halfW / P.view.sx, ky = halfH / P.view.sy;

        for (uint i = 0; i < P.steps; ++i) {
            const floatL s = ((float)i + jitter) * P.stepLength;
            const floatL px = sx0 + Lx * s, py = sy0 + Ly * s, pz = sz0 + Lz * s;
            /* One reciprocal per step for both coordinates. */
            const floatL inv = P.view.orthographic ? (floatL)(1.0f) : 1.0f / fmax(pz, 1e-6f);
            const floatL fx = SEMSHADE_SCREEN_X(halfW, kx, px, inv, P.view.jitterX);
            const floatL fy = SEMSHADE_SCREEN_Y(halfH, ky, py, inv, P.view.jitterY);
            alive &= (pz >= zMin) & (fx >= 0.0f) & (fx < W) & (fy >= 0.0f) & (fy < H);
            if (!LANE_ANY(alive)) break;
            /* Stopped lanes read their own pixel: always in bounds. */
            const intL ix = CONVERT_INTL(clamp(fx, 0.0f, W - 1.0f)),
                       iy = CONVERT_INTL(clamp(fy, 0.0f, H - 1.0f));
            const intL index = LANE_SEL(o + x - x0, iy * pitch + ix, alive);
            const floatL dz = pz - GATHER_L(floatL, depth, index);
            const floatL bias = P.biasPixels * (P.footprint0 + P.footprintPerZ * pz);
            const intL cand = alive & (dz > bias) & (dz < P.thickness);
            if (LANE_ANY(cand))
                test_casters(&P, cand, index, flags, regionK, regionK1, ownK, ownK1, &blockedK, &blockedK1);
            alive &= ~(P.mode == SEMSHADE_SHADOW_TWO_LEVELS ? blockedK & blockedK1 : blockedK);
        }
    }

    const floatL bk = LANE_SEL((floatL)(0.0f), (floatL)(1.0f), blockedK);
    const floatL bk1 = LANE_SEL((floatL)(0.0f), (floatL)(1.0f), blockedK1);
    STORE_L(P.mode == SEMSHADE_SHADOW_TWO_LEVELS ? (1.0f - P.t) * bk + P.t * bk1 : bk, o, shadow);
}
