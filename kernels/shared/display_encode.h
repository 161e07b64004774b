/* OpenCL only: the display transform shared by the composite and the antialiasing resolve
 * (kernels/composite.cl, kernels/resolve.cl): tone curves and the exactly rounded sRGB encode. */
#ifndef SEMSHADE_DISPLAY_ENCODE_H
#define SEMSHADE_DISPLAY_ENCODE_H

#include "shared/composite_types.h"

#ifdef __OPENCL_VERSION__
/* sRGB conversions through tables the host computes in double (pow per channel dominated
 * this kernel on PoCL). decode[256]: code → linear. encode[k], k = 0..254: the linear value
 * halfway between codes k and k+1, so the right code of x is the number of entries below x.
 * bucket[4096]: the code at the lower edge of bucket ⌊√x · 4095⌋; a bucket spans less than one
 * code (√ spacing follows sRGB's), so one comparison finishes an exactly rounded encode. */
static uint encode_srgb8(__global const float* encode, __global const uchar* bucket, float x) {
    x = clamp(x, 0.0f, 1.0f);
    uint code = bucket[(uint)(sqrt(x) * 4095.0f)];
    code += (code < 255u && x > encode[min(code, 254u)]) ? 1u : 0u;
    return code;
}

static float tone(uint op, float x) {
    const float aces = semshade_tone_aces(x);
    return op == SEMSHADE_TONE_ACES ? aces
                                    : (op == SEMSHADE_TONE_REINHARD ? x / (1.0f + x) : clamp(x, 0.0f, 1.0f));
}

#endif /* __OPENCL_VERSION__ */

#endif
