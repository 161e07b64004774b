/* Separable bilateral blur (kernels/bilateral_blur.cl): parameters and the weight formula,
 * shared by the kernel, BilateralBlurPass and the double-precision test reference.
 *
 * Weight of neighbour q for centre c, at pixel offset d along the pass's axis:
 *
 *   w = exp(-d² / 2σs²) · exp(-((z_q − z_c) / (σ_rel · z_c))²) · max(0, n_q·n_c)^p,  σs = R/2
 *
 * evaluated as one exp2 of the summed log2 spatial and depth terms times the normal term, which
 * is a few multiplications for integer p (the presets' 8) and an exp2/log2 pair otherwise.
 * The centre's own weight is exactly 1, so a neighbourhood whose other weights all vanish
 * returns the centre value (never 0/0). Background pixels (depth 0, or outside the image)
 * neither receive (their output is the input) nor contribute (weight 0). */
#ifndef SEMSHADE_BLUR_TYPES_H
#define SEMSHADE_BLUR_TYPES_H

#include "shared/cl_compat.h"

/* Largest plane count one launch blurs (occlusion has 4). */
#define SEMSHADE_BLUR_MAX_PLANES 4

typedef struct {
    ss_uint width, height; /* image size; pixels outside are background */
    ss_uint pitch, plane;  /* row length and plane stride of every buffer (floats) */
    ss_int radius;         /* taps −radius..radius along the axis */
    ss_float spatialLog2;  /* −log2(e) / (2σs²): log2 spatial weight per d² */
    ss_float depthLog2;    /* −log2(e) / σ_rel²: log2 depth weight per (Δz / z_c)² */
    ss_float normalPower;  /* p ≥ 0; 0 switches the normal term off (weight 1) */
    ss_int normalPowerInt; /* p when it is an integer in 1..SEMSHADE_BLUR_MAX_INT_POWER, else −1 */
    ss_uint pad[3];
} SemshadeBlurParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeBlurParams) == 48, "BlurParams layout");

/* Integer exponents up to this are evaluated by repeated squaring. */
#define SEMSHADE_BLUR_MAX_INT_POWER 128

/* Weights below this (2^-64) are 0: far below float resolution of any sum that includes the
 * centre's weight 1, and keeps silhouettes exactly sharp whether or not denormals flush. */
#define SEMSHADE_BLUR_MIN_WEIGHT 5.42101086e-20f

/* log2 of a neighbour's spatial × depth weight: a macro so the kernel applies it to float16
 * lanes and the host reference to double, from one definition. `d2` is d², `dzRel` is
 * (z_q − z_c) / z_c. The normal term max(0, n_q·n_c)^p multiplies exp2 of it. */
#define SEMSHADE_BLUR_LOG2_WEIGHT(P, d2, dzRel)                                                              \
    ((P)->spatialLog2 * (d2) + (P)->depthLog2 * ((dzRel) * (dzRel)))

#endif
