/* Sphere G-buffer: exact ray–sphere intersection per pixel over tile bins.
 *
 *  1. gbuffer_transform_count: atoms of visible instances → camera-space spheres, their
 *     conservative pixel rectangles, and per (tile, depth slice) counts.
 *  2. (host) exclusive scan of the counts → bin start offsets.
 *  3. gbuffer_bin_fill: sphere indices into their bins.
 *  4. gbuffer_shade: per tile row, LANES pixels at a time, nearest hit front to back over the
 *     depth slices, stopping once every lane has a hit nearer than the next slice.
 *
 * The nearest hit is chosen by (depth, sphere index), so the result does not depend on the
 * order atomics filled the bins: bit-identical run to run. */
#include "shared/gbuffer_types.h"
#include "shared/lanes.h"

/* Pixel-rectangle of a camera-space sphere, inclusive, clamped to the image; x > z means empty. */
static int4 sphere_rect(const SemshadeGBufferParams* P, float4 s) {
    const int4 empty = (int4)(1, 1, 0, 0);
    const float W = (float)P->width, H = (float)P->height;
    float xlo, xhi, ylo, yhi; /* in units of the screen half-extent: [-1, 1] spans the image */
    if (P->orthographic) {
        if (s.z + s.w < P->nearZ) return empty;
        const float hx = P->orthoHalfHeight * P->aspect, hy = P->orthoHalfHeight;
        xlo = (s.x - s.w) / hx;
        xhi = (s.x + s.w) / hx;
        ylo = (s.y - s.w) / hy;
        yhi = (s.y + s.w) / hy;
    } else {
        if (s.z + s.w < P->nearZ) return empty;
        if (s.z - s.w <= P->nearZ) return (int4)(0, 0, (int)P->width - 1, (int)P->height - 1);
        /* Tangent lines from the eye to the circle in the xz (yz) plane: exact bounds of
         * the projected sphere, since z > r here. */
        const float den = s.z * s.z - s.w * s.w;
        const float sqx = s.w * sqrt(s.x * s.x + den);
        const float sqy = s.w * sqrt(s.y * s.y + den);
        const float hx = P->tanHalfFovY * P->aspect, hy = P->tanHalfFovY;
        xlo = (s.x * s.z - sqx) / (den * hx);
        xhi = (s.x * s.z + sqx) / (den * hx);
        ylo = (s.y * s.z - sqy) / (den * hy);
        yhi = (s.y * s.z + sqy) / (den * hy);
    }
    /* Pixel centre x+0.5 maps to ndc 2(x+0.5)/W-1; pad one pixel for rounding. */
    const float fx0 = floor((xlo + 1.0f) * 0.5f * W - 0.5f) - 1.0f;
    const float fx1 = ceil((xhi + 1.0f) * 0.5f * W - 0.5f) + 1.0f;
    const float fy0 = floor((1.0f - yhi) * 0.5f * H - 0.5f) - 1.0f;
    const float fy1 = ceil((1.0f - ylo) * 0.5f * H - 0.5f) + 1.0f;
    if (!(fx1 >= 0.0f && fy1 >= 0.0f && fx0 <= W - 1.0f && fy0 <= H - 1.0f)) return empty;
    return (int4)((int)fmax(fx0, 0.0f), (int)fmax(fy0, 0.0f), (int)fmin(fx1, W - 1.0f), (int)fmin(fy1, H - 1.0f));
}

static uint depth_slice(const SemshadeGBufferParams* P, float4 s) {
    const float f = floor((s.z - s.w - P->sliceZ0) * P->invSliceDepth);
    return (uint)clamp(f, 0.0f, (float)(P->slices - 1));
}

__kernel void gbuffer_transform_count(__global const SemshadeChunk* chunks,
                                      __global const SemshadeVisibleInstance* instances,
                                      __global const float4* atoms, const SemshadeGBufferParams P,
                                      __global float4* spheres, __global int4* rects,
                                      __global uint* binCounts) {
    const uint slot = get_global_id(0);
    if (slot >= P.sphereSlots) return;
    const SemshadeChunk ch = chunks[slot / SEMSHADE_CHUNK];
    const uint j = slot % SEMSHADE_CHUNK;
    float4 s = (float4)(0.0f);
    int4 rect = (int4)(1, 1, 0, 0);
    if (j < ch.count) {
        const SemshadeVisibleInstance vi = instances[ch.visible];
        const float4 a = atoms[vi.atomOffset + ch.firstAtom + j];
        s.x = vi.rot[0] * a.x + vi.rot[1] * a.y + vi.rot[2] * a.z + vi.trans[0];
        s.y = vi.rot[3] * a.x + vi.rot[4] * a.y + vi.rot[5] * a.z + vi.trans[1];
        s.z = vi.rot[6] * a.x + vi.rot[7] * a.y + vi.rot[8] * a.z + vi.trans[2];
        s.w = a.w;
        rect = sphere_rect(&P, s);
    }
    spheres[slot] = s;
    rects[slot] = rect;
    if (rect.x > rect.z || rect.y > rect.w) return;
    const uint slice = depth_slice(&P, s);
    for (int ty = rect.y / SEMSHADE_TILE; ty <= rect.w / SEMSHADE_TILE; ++ty)
        for (int tx = rect.x / SEMSHADE_TILE; tx <= rect.z / SEMSHADE_TILE; ++tx)
            atomic_inc(&binCounts[(ty * P.tilesX + tx) * P.slices + slice]);
}

__kernel void gbuffer_bin_fill(const SemshadeGBufferParams P, __global const float4* spheres,
                               __global const int4* rects, __global uint* cursor, __global uint* entries) {
    const uint slot = get_global_id(0);
    if (slot >= P.sphereSlots) return;
    const int4 rect = rects[slot];
    if (rect.x > rect.z || rect.y > rect.w) return;
    const uint slice = depth_slice(&P, spheres[slot]);
    for (int ty = rect.y / SEMSHADE_TILE; ty <= rect.w / SEMSHADE_TILE; ++ty)
        for (int tx = rect.x / SEMSHADE_TILE; tx <= rect.z / SEMSHADE_TILE; ++tx)
            entries[atomic_inc(&cursor[(ty * P.tilesX + tx) * P.slices + slice])] = slot;
}

/* Output planes are `plane` floats/uints apart: position and normal hold x, y, z planes. */
__kernel void gbuffer_shade(const SemshadeGBufferParams P, __global const float4* spheres,
                            __global const int4* rects, __global const uint* binStart,
                            __global const uint* entries, __global const SemshadeChunk* chunks,
                            __global const SemshadeVisibleInstance* instances,
                            __global const uint* atomColors, const uint plane, __global float* position,
                            __global float* normal, __global float* depth, __global uint* instanceId,
                            __global uint* atomId, __global uint* albedo) {
    const int x0 = (int)get_global_id(0) * SEMSHADE_LANES;
    const int y = (int)get_global_id(1);
    const int tile = (y / SEMSHADE_TILE) * (int)P.tilesX + x0 / SEMSHADE_TILE;
    const float sx = (P.orthographic ? P.orthoHalfHeight : P.tanHalfFovY) * P.aspect;
    const float sy = P.orthographic ? P.orthoHalfHeight : P.tanHalfFovY;

    /* Ray of each lane: perspective o = 0, d = (u, v, 1) so the ray parameter is view z;
     * orthographic o = (u, v, 0), d = (0, 0, 1). */
    const floatL u = (((float)x0 + LANE_IOTA + 0.5f) * (2.0f / (float)P.width) - 1.0f) * sx;
    const float v = (1.0f - ((float)y + 0.5f) * (2.0f / (float)P.height)) * sy;
    const floatL a = u * u + (v * v + 1.0f);
    const floatL invA = 1.0f / a;

    floatL bestT = (floatL)(MAXFLOAT);
    uintL bestIdx = (uintL)(SEMSHADE_BACKGROUND);
    const uint base = (uint)tile * P.slices;
    for (uint s = 0; s < P.slices; ++s) {
        const uint end = binStart[base + s + 1];
        for (uint i = binStart[base + s]; i < end; ++i) {
            const uint idx = entries[i];
            const int4 rc = rects[idx];
            if (y < rc.y || y > rc.w || x0 + SEMSHADE_LANES - 1 < rc.x || x0 > rc.z) continue;
            const float4 sp = spheres[idx];
            const float r2 = sp.w * sp.w;
            floatL t;
            intL valid;
            if (P.orthographic) {
                const floatL dx = u - sp.x;
                const float dy = v - sp.y;
                const floatL disc = (r2 - dy * dy) - dx * dx;
                const floatL h = sqrt(fmax(disc, 0.0f));
                const floatL tn = sp.z - h;
                t = LANE_SEL(sp.z + h, tn, tn >= P.nearZ);
                valid = (disc >= 0.0f) & (t >= P.nearZ);
            } else {
                /* Stable form: the discriminant is r² − |f|², f the offset from the ray's
                 * closest approach to the centre, not b² − a·c, which cancels at grazing
                 * angles; the near root comes from c/q, not (b − h)/a. */
                const floatL b = u * sp.x + (v * sp.y + sp.z);
                const floatL k = b * invA;
                const floatL fx = sp.x - k * u, fy = sp.y - k * v, fz = sp.z - k;
                const floatL disc = r2 - (fx * fx + fy * fy + fz * fz);
                const floatL h = sqrt(fmax(disc, 0.0f) * a);
                const floatL q = b + copysign(h, b);
                const float c = (sp.x * sp.x + sp.y * sp.y + sp.z * sp.z) - r2;
                const floatL t1 = q * invA;
                const floatL t2 = c / q;
                const floatL tn = fmin(t1, t2), tf = fmax(t1, t2);
                t = LANE_SEL(tf, tn, tn >= P.nearZ);
                valid = (disc >= 0.0f) & (q != 0.0f) & (t >= P.nearZ);
            }
            const uintL idxL = (uintL)(idx);
            const intL better = valid & ((t < bestT) | ((t == bestT) & (idxL < bestIdx)));
            bestT = LANE_SEL(bestT, t, better);
            bestIdx = LANE_SEL(bestIdx, idxL, better);
        }
        /* Every sphere of later slices starts at least at the next slice's near depth. */
        const float nextNear = P.sliceZ0 + (float)(s + 1) * P.sliceDepth - 1e-4f * P.sliceDepth;
        if (s + 1 < P.slices && LANE_ALL(bestT < nextNear)) break;
    }

    float bt[SEMSHADE_LANES];
    uint bi[SEMSHADE_LANES];
    STORE_L(bestT, 0, bt);
    STORE_L(bestIdx, 0, bi);
    for (int l = 0; l < SEMSHADE_LANES; ++l) {
        const int x = x0 + l;
        const uint o = (uint)y * P.pitch + (uint)x;
        const uint idx = bi[l];
        if (idx == SEMSHADE_BACKGROUND || x >= (int)P.width || y >= (int)P.height) {
            for (int c = 0; c < 3; ++c) {
                position[o + c * plane] = 0.0f;
                normal[o + c * plane] = 0.0f;
            }
            depth[o] = 0.0f;
            instanceId[o] = SEMSHADE_BACKGROUND;
            atomId[o] = SEMSHADE_BACKGROUND;
            albedo[o] = 0u;
            continue;
        }
        const float t = bt[l];
        const float ul = (((float)x + 0.5f) * (2.0f / (float)P.width) - 1.0f) * sx;
        const float3 p = P.orthographic ? (float3)(ul, v, t) : (float3)(ul * t, v * t, t);
        const float4 sp = spheres[idx];
        float3 n = normalize(p - sp.xyz);
        /* Camera inside the sphere: the far (inner) surface is seen; face it to the viewer. */
        const float3 dir = P.orthographic ? (float3)(0.0f, 0.0f, 1.0f) : (float3)(ul, v, 1.0f);
        if (dot(n, dir) > 0.0f) n = -n;
        const SemshadeChunk ch = chunks[idx / SEMSHADE_CHUNK];
        const SemshadeVisibleInstance vi = instances[ch.visible];
        const uint atom = ch.firstAtom + idx % SEMSHADE_CHUNK;
        position[o] = p.x;
        position[o + plane] = p.y;
        position[o + 2 * plane] = p.z;
        normal[o] = n.x;
        normal[o + plane] = n.y;
        normal[o + 2 * plane] = n.z;
        depth[o] = t;
        instanceId[o] = vi.instanceId;
        atomId[o] = atom;
        albedo[o] = (vi.color >> 24) != 0u ? vi.color : atomColors[vi.atomOffset + atom];
    }
}
