/* Antialiasing resolve of progressive refinement. Every refined frame renders the whole
 * pipeline on a pixel grid shifted by a subpixel jitter (shared/view.h); this kernel splats
 * the frame's samples into running sums with a reconstruction filter and writes the filtered
 * estimate as the frame's composite and display image.
 *
 * Pixel p's estimate is Σ w·c / Σ w over every frame and every sample whose position lies
 * within the filter around p's centre: the sample of neighbour q sits at q + 0.5 + jitter,
 * so its weight is f(q.x − p.x + jx) · f(q.y − p.y + jy), the same for all pixels of a frame
 * (the host computes the 3 + 3 factors). Background samples count with coverage 0, so the sums
 * give straight colour (Σ w·a·c / Σ w·a) and alpha (Σ w·a / Σ w) as well as the opaque image.
 *
 * One work-item per pixel of the padded plane; it reads only this frame's composite (never
 * another pixel's sums), so there are no races. */
#include "shared/display_encode.h"
#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"
#include "shared/resolve_types.h"

/* Display colour (linear, after exposure and tone curve) of one sample: the kernel's own
 * transform of kernels/composite.cl, background shown as is. */
static float shown(const SemshadeResolveParams* P, float hdr) {
    return tone(P->toneMapping, hdr * P->exposureScale);
}

__kernel void resolve(const SemshadeResolveParams P, __global const float* composite,
                      __global const uint* instanceId, __global const float* outline, const uint hasOutline,
                      __global float* sum, __global const float* srgbEncode, __global const uchar* srgbBucket,
                      __global float* outComposite, __global uint* display) {
    const uint i = get_global_id(0);
    const uint plane = P.plane;
    const int x = (int)(i % P.pitch), y = (int)(i / P.pitch);
    if (x >= (int)P.width || y >= (int)P.height) {
        for (uint c = 0; c < SEMSHADE_RESOLVE_PLANES; ++c)
            sum[i + c * plane] = 0.0f;
        for (uint c = 0; c < 3u; ++c)
            outComposite[i + c * plane] = 0.0f;
        display[i] = 0u;
        return;
    }
    float d[3] = {0.0f, 0.0f, 0.0f}, h[3] = {0.0f, 0.0f, 0.0f};
    float coverage = 0.0f, weight = 0.0f;
    for (int dy = -1; dy <= 1; ++dy) {
        const int qy = y + dy;
        if (qy < 0 || qy >= (int)P.height) continue;
        for (int dx = -1; dx <= 1; ++dx) {
            const int qx = x + dx;
            if (qx < 0 || qx >= (int)P.width) continue;
            const float w = P.filterX[dx + 1] * P.filterY[dy + 1];
            const uint q = (uint)qy * P.pitch + (uint)qx;
            weight += w;
            if (instanceId[q] == SEMSHADE_BACKGROUND) {
                /* An outline drawn over the background (the outer side of a silhouette) covers
                 * its share of the sample with the line's premultiplied colour (outline.cl); the
                 * rest shows the background, as the composite shows it. */
                const float line = hasOutline ? outline[q + 3u * plane] : 0.0f;
                if (line <= 0.0f) continue;
                coverage += w * line;
                for (uint c = 0; c < 3u; ++c) {
                    h[c] += w * outline[q + c * plane];
                    d[c] += w * outline[q + c * plane];
                }
                continue;
            }
            coverage += w;
            for (uint c = 0; c < 3u; ++c) {
                const float v = composite[q + c * plane];
                h[c] += w * v;
                d[c] += w * shown(&P, v);
            }
        }
    }
    /* Welford over the pixel's own sample (display luminance, background included): the
     * host's error estimate of the converging image. */
    const bool bg = instanceId[i] == SEMSHADE_BACKGROUND;
    float own[3];
    for (uint c = 0; c < 3u; ++c)
        own[c] = bg ? composite[i + c * plane] : shown(&P, composite[i + c * plane]); /* bg: as shown */
    const float lum = 0.2126f * own[0] + 0.7152f * own[1] + 0.0722f * own[2];

    float total[SEMSHADE_RESOLVE_PLANES];
    for (uint c = 0; c < 3u; ++c) {
        total[SEMSHADE_RESOLVE_DISPLAY + c] = d[c];
        total[SEMSHADE_RESOLVE_HDR + c] = h[c];
    }
    total[SEMSHADE_RESOLVE_COVERAGE] = coverage;
    total[SEMSHADE_RESOLVE_WEIGHT] = weight;
    if (P.first) {
        total[SEMSHADE_RESOLVE_MEAN] = lum;
        total[SEMSHADE_RESOLVE_M2] = 0.0f;
    } else {
        for (uint c = 0; c < SEMSHADE_RESOLVE_MEAN; ++c)
            total[c] += sum[i + c * plane];
        const float old = sum[i + SEMSHADE_RESOLVE_MEAN * plane];
        const float mean = old + (lum - old) * P.welfordScale;
        total[SEMSHADE_RESOLVE_MEAN] = mean;
        total[SEMSHADE_RESOLVE_M2] = sum[i + SEMSHADE_RESOLVE_M2 * plane] + (lum - old) * (lum - mean);
    }
    for (uint c = 0; c < SEMSHADE_RESOLVE_PLANES; ++c)
        sum[i + c * plane] = total[c];

    /* Opaque estimate: the uncovered part of the filter shows the background. */
    const float wSum = total[SEMSHADE_RESOLVE_WEIGHT];
    const float inv = wSum > 0.0f ? 1.0f / wSum : 0.0f;
    const float uncovered = wSum - total[SEMSHADE_RESOLVE_COVERAGE];
    uint packed = 0xff000000u;
    for (uint c = 0; c < 3u; ++c) {
        const float bgPart = uncovered * P.background[c];
        outComposite[i + c * plane] = (total[SEMSHADE_RESOLVE_HDR + c] + bgPart) * inv;
        packed |= encode_srgb8(srgbEncode, srgbBucket, (total[SEMSHADE_RESOLVE_DISPLAY + c] + bgPart) * inv)
                  << (8 * c);
    }
    display[i] = packed;
}

/* The display image before its 8-bit encode, for outputs deeper than 8 bits and for a
 * transparent background: 4 planes, linear display colour (background included, as the
 * packed display shows it) and alpha, the pixel's coverage. From one frame (coverage 0 or 1): */
__kernel void display_linear_frame(const SemshadeResolveParams P, __global const float* composite,
                                   __global const uint* instanceId, __global const float* outline,
                                   const uint hasOutline, __global float* out) {
    const uint i = get_global_id(0);
    const uint plane = P.plane;
    const bool bg = instanceId[i] == SEMSHADE_BACKGROUND;
    /* A background pixel shows the background with any outline over it (the composite's value
     * there, not tone mapped), and is covered as far as that line covers it. */
    for (uint c = 0; c < 3u; ++c)
        out[i + c * plane] = bg ? composite[i + c * plane] : shown(&P, composite[i + c * plane]);
    out[i + 3u * plane] = bg ? (hasOutline ? outline[i + 3u * plane] : 0.0f) : 1.0f;
}

/* … and from the antialiased estimate's sums (alpha: the filtered coverage). */
__kernel void display_linear_resolved(const SemshadeResolveParams P, __global const float* sum,
                                      __global float* out) {
    const uint i = get_global_id(0);
    const uint plane = P.plane;
    const float wSum = sum[i + SEMSHADE_RESOLVE_WEIGHT * plane];
    const float covered = sum[i + SEMSHADE_RESOLVE_COVERAGE * plane];
    const float inv = wSum > 0.0f ? 1.0f / wSum : 0.0f;
    for (uint c = 0; c < 3u; ++c)
        out[i + c * plane] =
            (sum[i + (SEMSHADE_RESOLVE_DISPLAY + c) * plane] + (wSum - covered) * P.background[c]) * inv;
    out[i + 3u * plane] = covered * inv;
}
