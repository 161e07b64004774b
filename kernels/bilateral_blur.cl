/* Separable bilateral blur of SEMSHADE_BLUR_PLANES float planes (compile-time, 1..4), guided
 * by the G-buffer's linear depth and normal: blur_horizontal, then blur_vertical on its output.
 * Weights: kernels/shared/blur_types.h.
 *
 * One work-item blurs SEMSHADE_LANES pixels of a row. The horizontal pass reads each tap as one
 * unaligned vector load at x0 + d (docs/ARCHITECTURE.md, "Speed on PoCL": 5–12× faster than
 * per-pixel loops);
 * work-items whose taps would leave the row [0, width) take a per-lane gather with clamped
 * indices and a validity mask instead, so no read leaves the image. The vertical pass reads
 * whole aligned rows and skips rows outside [0, height), so it needs no slow path. Every pixel
 * of the padded plane is written: outside the image and on background the input is copied. */
#include "shared/blur_types.h"
#include "shared/lanes.h"

#ifndef SEMSHADE_BLUR_PLANES
#define SEMSHADE_BLUR_PLANES 1
#endif
#if SEMSHADE_BLUR_PLANES < 1 || SEMSHADE_BLUR_PLANES > SEMSHADE_BLUR_MAX_PLANES
#error "SEMSHADE_BLUR_PLANES must be 1..4"
#endif

#if SEMSHADE_LANES == 16
#define LOADU_L(p, i) vload16(0, (p) + (i))
#define LANE_IOTA_INT ((intL)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#define LANE_TRUE ((intL)(-1)) /* comparison results: all bits set where true */
#else
#define LOADU_L(p, i) ((p)[i])
#define LANE_IOTA_INT 0
#define LANE_TRUE 1
#endif

/* p[base + ix] per lane; ix must already lie inside the row. */
static floatL gather_row(__global const float* p, int base, intL ix) {
#if SEMSHADE_LANES == 16
    int idx[16];
    float v[16];
    vstore16(ix, 0, idx);
    for (int l = 0; l < 16; ++l)
        v[l] = p[base + idx[l]];
    return vload16(0, v);
#else
    return p[base + ix];
#endif
}

/* The centre pixels of one work-item and their running sums. */
typedef struct {
    floatL z, invZ, nx, ny, nz;
    intL valid; /* receives: inside the image and not background */
    floatL sum;
    floatL acc[SEMSHADE_BLUR_PLANES];
} BlurCentre;

static void blur_centre(BlurCentre* c, const SemshadeBlurParams* P, __global const float* depth,
                        __global const float* normal, __global const float* src, int offset, intL x, int y) {
    c->z = LOAD_L(offset, depth);
    c->nx = LOAD_L(offset, normal);
    c->ny = LOAD_L(offset, normal + P->plane);
    c->nz = LOAD_L(offset, normal + 2 * P->plane);
    /* (intL)(y): a scalar comparison yields 1, not the all-bits mask vector lanes need. */
    c->valid = (x < (int)P->width) & ((intL)(y) < (int)P->height) & (c->z > 0.0f);
    /* Background lanes divide by 1, not 0: their weights are masked anyway. */
    c->invZ = 1.0f / LANE_SEL((floatL)(1.0f), c->z, c->valid);
    /* The centre's own weight is exactly 1: the sum never falls below it. */
    c->sum = (floatL)(1.0f);
    for (int k = 0; k < SEMSHADE_BLUR_PLANES; ++k)
        c->acc[k] = LOAD_L(offset, src + k * P->plane);
}

/* x^n for a uniform n ≥ 1 by repeated squaring: exact enough, and no log2/exp2 pair. */
static floatL pow_int(floatL x, int n) {
    floatL r = (floatL)(1.0f);
    for (; n > 0; n >>= 1) {
        if (n & 1) r *= x;
        x *= x;
    }
    return r;
}

/* Adds one tap whose guide values and inputs are already loaded; `ok` says which lanes' tap
 * pixel lies inside the image. */
static void blur_tap(BlurCentre* c, const SemshadeBlurParams* P, float d2, floatL z, floatL nx, floatL ny,
                     floatL nz, const floatL* v, intL ok) {
    const floatL dzRel = (z - c->z) * c->invZ;
    floatL w = exp2(SEMSHADE_BLUR_LOG2_WEIGHT(P, d2, dzRel));
    intL m = c->valid & ok & (z > 0.0f);
    if (P->normalPower != 0.0f) {
        const floatL cosN = c->nx * nx + c->ny * ny + c->nz * nz;
        m &= cosN > 0.0f;
        if (P->normalPowerInt > 0)
            w *= pow_int(cosN, P->normalPowerInt);
        else
            w *= exp2(P->normalPower * log2(fmax(cosN, FLT_MIN)));
    }
    /* Below SEMSHADE_BLUR_MIN_WEIGHT a weight is exactly 0: no denormal bleeding across
     * silhouettes, and the same answer whether or not the lanes flush denormals. */
    m &= w > SEMSHADE_BLUR_MIN_WEIGHT;
    w = LANE_SEL((floatL)(0.0f), w, m);
    c->sum += w;
    /* Select, not w·v: a masked pixel may hold anything (NaN included) and 0·NaN is NaN. */
    for (int k = 0; k < SEMSHADE_BLUR_PLANES; ++k)
        c->acc[k] += LANE_SEL((floatL)(0.0f), w * v[k], m);
}

static void blur_store(const BlurCentre* c, const SemshadeBlurParams* P, __global float* dst, int offset) {
    for (int k = 0; k < SEMSHADE_BLUR_PLANES; ++k)
        STORE_L(LANE_SEL(c->acc[k], c->acc[k] / c->sum, c->valid), offset, dst + k * P->plane);
}

__kernel void blur_horizontal(const SemshadeBlurParams P, __global const float* depth,
                              __global const float* normal, __global const float* src, __global float* dst) {
    const int x0 = (int)get_global_id(0) * SEMSHADE_LANES;
    const int y = (int)get_global_id(1);
    const int row = y * (int)P.pitch;
    const intL x = x0 + LANE_IOTA_INT;
    BlurCentre c;
    blur_centre(&c, &P, depth, normal, src, row + x0, x, y);
    if (LANE_ANY(c.valid)) {
        const int R = P.radius, W = (int)P.width;
        const bool fast = x0 - R >= 0 && x0 + SEMSHADE_LANES - 1 + R < W;
        for (int d = -R; d <= R; ++d) {
            if (d == 0) continue;
            floatL z, nx, ny, nz, v[SEMSHADE_BLUR_PLANES];
            intL ok;
            if (fast) {
                const int o = row + x0 + d;
                z = LOADU_L(depth, o);
                nx = LOADU_L(normal, o);
                ny = LOADU_L(normal + P.plane, o);
                nz = LOADU_L(normal + 2 * P.plane, o);
                for (int k = 0; k < SEMSHADE_BLUR_PLANES; ++k)
                    v[k] = LOADU_L(src + k * P.plane, o);
                ok = LANE_TRUE;
            } else {
                const intL xq = x + d;
                ok = (xq >= 0) & (xq < W);
                const intL ix = clamp(xq, 0, W - 1);
                z = gather_row(depth, row, ix);
                nx = gather_row(normal, row, ix);
                ny = gather_row(normal + P.plane, row, ix);
                nz = gather_row(normal + 2 * P.plane, row, ix);
                for (int k = 0; k < SEMSHADE_BLUR_PLANES; ++k)
                    v[k] = gather_row(src + k * P.plane, row, ix);
            }
            blur_tap(&c, &P, (float)(d * d), z, nx, ny, nz, v, ok);
        }
    }
    blur_store(&c, &P, dst, row + x0);
}

__kernel void blur_vertical(const SemshadeBlurParams P, __global const float* depth,
                            __global const float* normal, __global const float* src, __global float* dst) {
    const int x0 = (int)get_global_id(0) * SEMSHADE_LANES;
    const int y = (int)get_global_id(1);
    const int pitch = (int)P.pitch;
    const intL x = x0 + LANE_IOTA_INT;
    BlurCentre c;
    blur_centre(&c, &P, depth, normal, src, y * pitch + x0, x, y);
    if (LANE_ANY(c.valid)) {
        const int R = P.radius, H = (int)P.height;
        const int d0 = max(-R, -y), d1 = min(R, H - 1 - y);
        for (int d = d0; d <= d1; ++d) {
            if (d == 0) continue;
            const int o = (y + d) * pitch + x0;
            floatL v[SEMSHADE_BLUR_PLANES];
            for (int k = 0; k < SEMSHADE_BLUR_PLANES; ++k)
                v[k] = LOAD_L(o, src + k * P.plane);
            blur_tap(&c, &P, (float)(d * d), LOAD_L(o, depth), LOAD_L(o, normal), LOAD_L(o, normal + P.plane),
                     LOAD_L(o, normal + 2 * P.plane), v, LANE_TRUE);
        }
    }
    blur_store(&c, &P, dst, y * pitch + x0);
}
