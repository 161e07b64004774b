/* Antialiasing by accumulation (progressive refinement with a jittered pixel grid): the
 * parameters of kernels/resolve.cl and the planes of its persistent sums, shared by host and
 * device (explicit padding, size checked). */
#ifndef SEMSHADE_RESOLVE_TYPES_H
#define SEMSHADE_RESOLVE_TYPES_H

#include "shared/cl_compat.h"

/* Planes of the persistent `resolve-sum` buffer. Sums run over frames and over the 3×3
 * neighbours whose samples fall under a pixel's reconstruction filter; w is the filter weight
 * of a sample, a its coverage (1 on a surface, 0 on the background). */
#define SEMSHADE_RESOLVE_DISPLAY 0u  /* 3 planes: Σ w·a·display colour (linear, tone mapped) */
#define SEMSHADE_RESOLVE_HDR 3u      /* 3 planes: Σ w·a·HDR composite */
#define SEMSHADE_RESOLVE_COVERAGE 6u /* Σ w·a */
#define SEMSHADE_RESOLVE_WEIGHT 7u   /* Σ w */
#define SEMSHADE_RESOLVE_MEAN 8u     /* running mean of the pixel's own sample luminance */
#define SEMSHADE_RESOLVE_M2 9u       /* Welford's M2 of that luminance */
#define SEMSHADE_RESOLVE_PLANES 10u

/* Total width in pixels of the Blackman–Harris reconstruction filter (radius 1.5): with
 * jitter in [-0.5, 0.5) every sample it weighs lies in the 3×3 neighbourhood. */
#define SEMSHADE_RESOLVE_FILTER_WIDTH 3.0

typedef struct {
    ss_float filterX[4];    /* weight of the sample of neighbour column dx = -1, 0, 1; [3] unused */
    ss_float filterY[4];    /* the same for rows dy = -1, 0, 1 (down) */
    ss_float background[4]; /* linear, shown as is (not tone mapped) */
    ss_float exposureScale; /* 2^exposure */
    ss_uint toneMapping;
    ss_uint width, height;
    ss_uint pitch, plane;
    ss_uint first;         /* frame 0 of the estimate: the sums start from this frame */
    ss_float welfordScale; /* 1 / (n + 1) for frame n */
} SemshadeResolveParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeResolveParams) == 80, "ResolveParams layout");

#endif
