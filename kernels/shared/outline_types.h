/* Outline and fog pass parameters and their per-pixel math, shared by the kernels
 * (kernels/outline.cl, kernels/fog.cl) and the tests' double-precision references: the macros
 * expand for float on the device and for double on the host. Explicit padding, sizes checked. */
#ifndef SEMSHADE_OUTLINE_TYPES_H
#define SEMSHADE_OUTLINE_TYPES_H

#include "shared/cl_compat.h"
#include "shared/schema.h" /* SEMSHADE_FOG_*, SEMSHADE_FLAG_OUTLINE */

/* The three kinds of line, in drawing order from the bottom: a crease under a molecule edge
 * under a region boundary. */
#define SEMSHADE_LINE_CREASE 0u
#define SEMSHADE_LINE_MOLECULE 1u
#define SEMSHADE_LINE_BOUNDARY 2u
#define SEMSHADE_LINE_KINDS 3u

/* levels bits: which region sets draw boundary lines (the atom level draws none: every atom
 * is its own region, which would outline every sphere). */
#define SEMSHADE_OUTLINE_LEVEL_K 1u
#define SEMSHADE_OUTLINE_LEVEL_K1 2u

typedef struct {
    ss_float color[SEMSHADE_LINE_KINDS][4]; /* linear RGB; w unused */
    ss_float width[4];                      /* px, pixelScale applied; per SEMSHADE_LINE_* */
    ss_float opacity[4];
    ss_float fade[4];                   /* depth fade per kind */
    ss_float fadeNear;                  /* view depth of the scene's near end (Å) */
    ss_float fadeInvRange;              /* 1 / (far − near) */
    ss_float creaseJump;                /* Å */
    ss_float t;                         /* level blend: weight of level k+1 */
    ss_float footprint0, footprintPerZ; /* Å per pixel at view depth z: footprint0 + footprintPerZ·z */
    ss_float minSize; /* px: molecules smaller than this draw no molecule lines or creases */
    ss_uint levels;   /* SEMSHADE_OUTLINE_LEVEL_* */
    ss_uint radius;   /* neighbourhood searched: ceil(widest line) pixels */
    ss_uint width_px, height_px, pitch, plane;
    ss_uint pad[3];
} SemshadeOutlineParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeOutlineParams) == 160, "OutlineParams layout");

typedef struct {
    ss_float start;    /* view depth (Å) where fog begins */
    ss_float invRange; /* 1 / (end − start), Å⁻¹ */
    ss_float strength;
    ss_uint mode; /* SEMSHADE_FOG_* */
    ss_uint plane;
    ss_uint pad[3];
} SemshadeFogParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeFogParams) == 32, "FogParams layout");

/* A line lies on the far side of an edge, `width` pixels wide from the edge. A pixel whose
 * centre is `dist` pixels from the centre of the nearer pixel across the edge (so its own
 * centre is dist − ½ from the edge) is covered by the part of its box inside the line:
 * clamp(width − (dist − ½) + ½, 0, 1). Width 1: the adjacent row in full, a diagonal
 * neighbour 0.59. */
#define SEMSHADE_OUTLINE_COVERAGE(width, dist) SEMSHADE_CLAMP01((width) + 1.0f - (dist))

/* Opacity multiplier of a line drawn for a surface at view depth z. */
#define SEMSHADE_OUTLINE_FADE(fade, z, nearZ, invRange)                                                      \
    (1.0f - (fade)*SEMSHADE_CLAMP01(((z) - (nearZ)) * (invRange)))

/* Weight of the molecule and crease lines of a molecule of bounding radius `radius` Å seen at
 * view depth z: 0 below minSize pixels across, 1 from twice that (a crowd of tiny molecules would
 * otherwise turn into a mesh of lines: lipids of a membrane seen from afar). */
#define SEMSHADE_OUTLINE_SIZE_WEIGHT(radius, z, footprint0, footprintPerZ, minSize)                          \
    ((minSize) > 0.0f                                                                                        \
         ? SEMSHADE_CLAMP01(2.0f * (radius) / ((footprint0) + (footprintPerZ) * (z)) / (minSize)-1.0f)       \
         : 1.0f)

/* Fog amount at view depth z (a surface pixel; the background gets none). Exponential:
 * strength · (1 − e^(−3s)), 95 % of the strength at the end. */
#define SEMSHADE_FOG_EXP_RATE 3.0f
#define SEMSHADE_FOG_AMOUNT(mode, z, start, invRange, strength, expf)                                        \
    ((mode) == SEMSHADE_FOG_LINEAR ? (strength)*SEMSHADE_CLAMP01(((z) - (start)) * (invRange))               \
     : (mode) == SEMSHADE_FOG_EXPONENTIAL                                                                    \
         ? (strength) * (1.0f - expf(-SEMSHADE_FOG_EXP_RATE * SEMSHADE_MAX0(((z) - (start)) * (invRange))))  \
         : 0.0f)

#define SEMSHADE_CLAMP01(x) ((x) < 0.0f ? 0.0f : ((x) > 1.0f ? 1.0f : (x)))
#define SEMSHADE_MAX0(x) ((x) < 0.0f ? 0.0f : (x))

#endif
