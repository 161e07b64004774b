/* Screen-space key-light shadows (kernels/shadow_march.cl): parameters and the per-pixel start
 * jitter, shared by the kernel, ShadowMarchPass and the host reference in the tests.
 *
 * From each receiving pixel the march visits
 *
 *   s_i = p₀ + L · (i + j) · stepLength,   i = 0 .. steps − 1,  j ∈ [0, 1) per pixel,
 *
 * p₀ being the pixel's surface point raised slightly above its surface. A step is blocked iff
 * the depth-buffer surface z_b at its pixel satisfies bias < s.z − z_b < thickness, that pixel
 * casts shadows and (semantic) its region at the level differs from the receiver's. The start
 * height above the surface and the bias are a fixed number of pixel footprints (the width of
 * one pixel at the point's depth), so self-shadowing stays away at every zoom and view angle:
 * a point that high above its own surface cannot read that surface as in front of it through
 * depth quantisation, whatever the surface's slope (ShadowMarchPass.hpp gives the bound).
 * The start is raised along the pixel's view ray where that takes at most
 * SEMSHADE_SHADOW_MAX_RAY_OFFSET footprints, along the normal for the rest (shadow_march.cl). */
#ifndef SEMSHADE_SHADOW_TYPES_H
#define SEMSHADE_SHADOW_TYPES_H

#include "shared/cl_compat.h"
#include "shared/view.h"

/* Longest start offset along the view ray, in pixel footprints: beyond it the parallax of the
 * moved start would shift the shadow itself. */
#define SEMSHADE_SHADOW_MAX_RAY_OFFSET 4.0f

/* Region test modes. */
#define SEMSHADE_SHADOW_PLAIN 0u      /* no region test: any caster blocks */
#define SEMSHADE_SHADOW_ONE_LEVEL 1u  /* one region set (the regionK argument) */
#define SEMSHADE_SHADOW_TWO_LEVELS 2u /* both sets, blended (1 − t)·level k + t·level k+1 */

typedef struct {
    SemshadeView view;
    ss_float light[4];      /* unit vector toward the key light, view space; [3] unused */
    ss_float stepLength;    /* Å between steps: max distance / steps */
    ss_float thickness;     /* Å a depth-buffer surface is assumed to extend behind itself */
    ss_float footprint0;    /* Å one pixel spans at depth 0 (orthographic: at every depth) */
    ss_float footprintPerZ; /* Å one pixel spans per Å of depth (perspective) */
    ss_float biasPixels;    /* bias = biasPixels · footprint(step depth) */
    ss_float offsetPixels;  /* start height = offsetPixels · footprint(receiver depth) */
    ss_float t;             /* blend of the two levels (TWO_LEVELS only) */
    ss_float pad0;
    ss_uint steps; /* ≥ 1 */
    ss_uint plane; /* plane stride of position and normal */
    ss_uint mode;  /* SEMSHADE_SHADOW_* */
    ss_uint seed;  /* frame index: decorrelates the jitter between frames */
} SemshadeShadowParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeShadowParams) == 112, "ShadowParams layout");

/* Start jitter hash of pixel (x, y) and a seed into `h`; the same statements on uint and on
 * uint16 lanes (and on the host), so the test reference reproduces the kernel's steps exactly.
 * The jitter is (h >> 8) / 2^24 ∈ [0, 1): exact in float. */
#define SEMSHADE_SHADOW_HASH(h, x, y, seed)                                                                  \
    do {                                                                                                     \
        (h) = (x)*0x8da6b343u ^ (y)*0xd8163841u ^ (seed)*0xcb1ab31fu;                                        \
        (h) ^= (h) >> 16;                                                                                    \
        (h) *= 0x7feb352du;                                                                                  \
        (h) ^= (h) >> 15;                                                                                    \
        (h) *= 0x846ca68bu;                                                                                  \
        (h) ^= (h) >> 16;                                                                                    \
    } while (0)
#define SEMSHADE_SHADOW_JITTER_SCALE (1.0f / 16777216.0f)

#endif
