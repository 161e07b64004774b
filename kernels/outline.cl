/* Semantic outlines: per pixel, the lines of three kinds that cover it, composited into one
 * premultiplied colour (3 planes) and coverage (plane 3) for the composite.
 *
 * An edge is a pair of pixels p (this one) and q (a neighbour within the widest line) where q
 * is nearer (a surface in front of p, or any surface when p is background) and q's region has
 * the outline flag. The line belongs to q's silhouette and is drawn on p, the far side, so an
 * edge gets one line, not one on each side. Kinds:
 *   boundary — q's region at the active level differs from p's (levels k and k+1 evaluated
 *              separately and blended by t, so a coarse level's lines fade out as it hands over);
 *   molecule — q's instance differs from p's;
 *   crease   — q is in front of p by more than creaseJump Å.
 * Molecule lines and creases are weighted by q's molecule's size on screen (minSize).
 * Each kind takes the largest coverage over its edges (shared/outline_types.h), times the depth
 * fade of q, the outlined surface. One work-item per pixel, scalar code (the PoCL work-group
 * vectorizer widens it, as for the composite). */
#include "shared/gbuffer_types.h"
#include "shared/outline_types.h"

/* q in front of p; equal depths (a rare float tie) go to the smaller id, so exactly one side
 * of the edge draws. */
static bool nearer(float zq, float zp, bool bgP, uint idq, uint idp) {
    return bgP || zq < zp || (zq == zp && idq < idp);
}

__kernel void outline(const SemshadeOutlineParams P, __global const float* depth,
                      __global const uint* instanceId, __global const uint* regionK,
                      __global const uint* regionK1, __global const uint* flags,
                      __global const float* instanceRadius, __global float* outline) {
    const uint i = get_global_id(0);
    const uint x = i % P.pitch, y = i / P.pitch;
    float cover[SEMSHADE_LINE_KINDS] = {0.0f, 0.0f, 0.0f};
    float coverK1 = 0.0f; /* boundary coverage at level k+1; cover[BOUNDARY] holds level k */
    if (x < P.width_px && y < P.height_px) {
        const uint instP = instanceId[i];
        const bool bgP = instP == SEMSHADE_BACKGROUND;
        const float zp = depth[i];
        const uint rkP = regionK[i], rk1P = regionK1[i];
        const int r = (int)P.radius;
        const float reach = P.width[SEMSHADE_LINE_BOUNDARY] > P.width[SEMSHADE_LINE_MOLECULE]
                                ? P.width[SEMSHADE_LINE_BOUNDARY]
                                : P.width[SEMSHADE_LINE_MOLECULE];
        const float reachAll =
            (reach > P.width[SEMSHADE_LINE_CREASE] ? reach : P.width[SEMSHADE_LINE_CREASE]) + 1.0f;
        for (int dy = -r; dy <= r; ++dy) {
            const int qy = (int)y + dy;
            if (qy < 0 || qy >= (int)P.height_px) continue;
            for (int dx = -r; dx <= r; ++dx) {
                const int qx = (int)x + dx;
                if (qx < 0 || qx >= (int)P.width_px || (dx == 0 && dy == 0)) continue;
                const float dist = sqrt((float)(dx * dx + dy * dy));
                if (dist >= reachAll) continue;
                const uint q = (uint)qy * P.pitch + (uint)qx;
                const uint instQ = instanceId[q];
                if (instQ == SEMSHADE_BACKGROUND || (flags[q] & SEMSHADE_FLAG_OUTLINE) == 0u) continue;
                const float zq = depth[q];
                const float size = SEMSHADE_OUTLINE_SIZE_WEIGHT(instanceRadius[instQ], zq, P.footprint0,
                                                                P.footprintPerZ, P.minSize);
                float c, f;
                if (instQ != instP && nearer(zq, zp, bgP, instQ, instP)) {
                    c = SEMSHADE_OUTLINE_COVERAGE(P.width[SEMSHADE_LINE_MOLECULE], dist) * size;
                    f = SEMSHADE_OUTLINE_FADE(P.fade[SEMSHADE_LINE_MOLECULE], zq, P.fadeNear, P.fadeInvRange);
                    cover[SEMSHADE_LINE_MOLECULE] = fmax(cover[SEMSHADE_LINE_MOLECULE], c * f);
                }
                const float cb =
                    SEMSHADE_OUTLINE_COVERAGE(P.width[SEMSHADE_LINE_BOUNDARY], dist) *
                    SEMSHADE_OUTLINE_FADE(P.fade[SEMSHADE_LINE_BOUNDARY], zq, P.fadeNear, P.fadeInvRange);
                const uint rkQ = regionK[q], rk1Q = regionK1[q];
                if ((P.levels & SEMSHADE_OUTLINE_LEVEL_K) && rkQ != rkP && nearer(zq, zp, bgP, rkQ, rkP))
                    cover[SEMSHADE_LINE_BOUNDARY] = fmax(cover[SEMSHADE_LINE_BOUNDARY], cb);
                if ((P.levels & SEMSHADE_OUTLINE_LEVEL_K1) && rk1Q != rk1P && nearer(zq, zp, bgP, rk1Q, rk1P))
                    coverK1 = fmax(coverK1, cb);
                if (!bgP && zp - zq > P.creaseJump) {
                    c = SEMSHADE_OUTLINE_COVERAGE(P.width[SEMSHADE_LINE_CREASE], dist) * size;
                    f = SEMSHADE_OUTLINE_FADE(P.fade[SEMSHADE_LINE_CREASE], zq, P.fadeNear, P.fadeInvRange);
                    cover[SEMSHADE_LINE_CREASE] = fmax(cover[SEMSHADE_LINE_CREASE], c * f);
                }
            }
        }
    }
    /* Blend the two levels' boundaries with the regions' t; then "over" from the bottom kind up. */
    cover[SEMSHADE_LINE_BOUNDARY] = (1.0f - P.t) * cover[SEMSHADE_LINE_BOUNDARY] + P.t * coverK1;
    float rgb[3] = {0.0f, 0.0f, 0.0f}, alpha = 0.0f;
    for (uint k = 0; k < SEMSHADE_LINE_KINDS; ++k) {
        const float a = P.opacity[k] * cover[k];
        for (uint c = 0; c < 3u; ++c)
            rgb[c] = P.color[k][c] * a + rgb[c] * (1.0f - a);
        alpha = a + alpha * (1.0f - a);
    }
    for (uint c = 0; c < 3u; ++c)
        outline[i + c * P.plane] = rgb[c];
    outline[i + 3u * P.plane] = alpha;
}
