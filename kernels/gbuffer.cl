/* Sphere G-buffer: exact ray–sphere intersection per pixel over tile bins.
 *
 *  1. gbuffer_transform_count: one work-item per chunk of up to SEMSHADE_CHUNK atoms of one
 *     instance (a float16 vector on CPUs) → camera-space spheres, their conservative pixel
 *     rectangles and depth slices, and per (tile, depth slice) counts.
 *  2. (host) exclusive scan of the counts → bin start offsets.
 *  3. gbuffer_bin_fill: the spheres again, copied into their bins as 32-byte entries.
 *  4. gbuffer_shade: one work-item per tile on CPUs (16 lanes × 16 rows; one pixel on GPUs)
 *     streams through the tile's bins front to back, intersecting each sphere only with the
 *     rows its rectangle covers; a row stops once every lane has a hit nearer than the next
 *     slice, the tile once every row has.
 *
 * Chunks run in screen order (the host sorts them by the bin of their instance's centre), so
 * neighbouring work-items append to the same bins.
 *
 * Atoms of a chunk lie close together and fall into few bins, so counting sums a chunk's
 * entries per distinct bin and spends one atomic per bin instead of one per entry (atomics
 * were most of the binning time); its return value is the chunk's range in the bin, so fill
 * needs no atomics. Bins past a short list are counted per entry in separate overflow
 * counters, stored after the bin's listed entries, so totals and ranges stay exact.
 *
 * The nearest hit is chosen by (depth, sphere slot), so the result does not depend on the
 * order atomics filled the bins: bit-identical run to run. */
#include "shared/gbuffer_types.h"
#include "shared/lanes.h"

/* Loads SEMSHADE_LANES consecutive atoms (xyz, radius), deinterleaved. Reads whole vectors:
 * the host pads the atom array so the last chunk may read past its end. */
static void load_atoms(__global const float4* p, floatL* x, floatL* y, floatL* z, floatL* r) {
#if SEMSHADE_LANES == 16
    __global const float* f = (__global const float*)p;
    const float16 v0 = vload16(0, f), v1 = vload16(1, f), v2 = vload16(2, f), v3 = vload16(3, f);
    *x = (float16)(v0.s048c, v1.s048c, v2.s048c, v3.s048c);
    *y = (float16)(v0.s159d, v1.s159d, v2.s159d, v3.s159d);
    *z = (float16)(v0.s26ae, v1.s26ae, v2.s26ae, v3.s26ae);
    *r = (float16)(v0.s37bf, v1.s37bf, v2.s37bf, v3.s37bf);
#else
    const float4 a = *p;
    *x = a.x;
    *y = a.y;
    *z = a.z;
    *r = a.w;
#endif
}

/* Pixel rectangles of LANES camera-space spheres, inclusive, clamped to the image; x0 > x1
 * means not on screen. */
static void sphere_rects(const SemshadeGBufferParams* P, floatL x, floatL y, floatL z, floatL r, intL* x0,
                         intL* y0, intL* x1, intL* y1) {
    const float W = (float)P->width, H = (float)P->height;
    floatL xlo, xhi, ylo, yhi; /* in units of the screen half-extent: [-1, 1] spans the image */
    intL cut;                  /* reaches the near plane: may cover any pixel */
    if (P->orthographic) {
        const float hx = P->orthoHalfHeight * P->aspect, hy = P->orthoHalfHeight;
        xlo = (x - r) / hx;
        xhi = (x + r) / hx;
        ylo = (y - r) / hy;
        yhi = (y + r) / hy;
        cut = (intL)(0);
    } else {
        cut = z - r <= P->nearZ;
        /* Tangent lines from the eye to the circle in the xz (yz) plane: exact bounds of the
         * projected sphere where z > r (the other lanes take the whole image below). */
        const floatL den = fmax(z * z - r * r, FLT_MIN);
        const floatL sqx = r * sqrt(x * x + den);
        const floatL sqy = r * sqrt(y * y + den);
        const float hx = P->tanHalfFovY * P->aspect, hy = P->tanHalfFovY;
        xlo = (x * z - sqx) / (den * hx);
        xhi = (x * z + sqx) / (den * hx);
        ylo = (y * z - sqy) / (den * hy);
        yhi = (y * z + sqy) / (den * hy);
    }
    /* Pixel centre x+0.5 maps to ndc 2(x+0.5)/W-1; pad one pixel for rounding. */
    floatL fx0 = floor((xlo + 1.0f) * 0.5f * W - 0.5f) - 1.0f;
    floatL fx1 = ceil((xhi + 1.0f) * 0.5f * W - 0.5f) + 1.0f;
    floatL fy0 = floor((1.0f - yhi) * 0.5f * H - 0.5f) - 1.0f;
    floatL fy1 = ceil((1.0f - ylo) * 0.5f * H - 0.5f) + 1.0f;
    fx0 = LANE_SEL(fx0, (floatL)(0.0f), cut);
    fy0 = LANE_SEL(fy0, (floatL)(0.0f), cut);
    fx1 = LANE_SEL(fx1, (floatL)(W - 1.0f), cut);
    fy1 = LANE_SEL(fy1, (floatL)(H - 1.0f), cut);
    /* Comparisons are false on NaN: such a lane is off screen. */
    const intL on = (z + r >= P->nearZ) & (fx1 >= 0.0f) & (fy1 >= 0.0f) & (fx0 <= W - 1.0f) & (fy0 <= H - 1.0f);
    *x0 = LANE_SEL((intL)(1), CONVERT_INTL(fmax(fx0, 0.0f)), on);
    *y0 = LANE_SEL((intL)(0), CONVERT_INTL(fmax(fy0, 0.0f)), on);
    *x1 = LANE_SEL((intL)(0), CONVERT_INTL(fmin(fx1, W - 1.0f)), on);
    *y1 = LANE_SEL((intL)(0), CONVERT_INTL(fmin(fy1, H - 1.0f)), on);
}

/* Depth slice of a sphere's near extent: every hit on it lies at or beyond the slice's start. */
static intL depth_slices(const SemshadeGBufferParams* P, floatL z, floatL r) {
    const floatL f = floor((z - r - P->sliceZ0) * P->invSliceDepth);
    return CONVERT_INTL(clamp(f, 0.0f, (float)(P->slices - 1)));
}

/* Camera-space spheres of atoms [base, base + LANES) of a chunk. Count and fill both call
 * this; fill bins by the rectangles count stored, so the two agree by construction. */
static void chunk_spheres(const SemshadeChunk* ch, const SemshadeVisibleInstance* vi,
                          __global const float4* atoms, uint base, floatL* x, floatL* y, floatL* z,
                          floatL* r) {
    floatL ax, ay, az;
    load_atoms(atoms + vi->atomOffset + ch->firstAtom + base, &ax, &ay, &az, r);
    *x = vi->rot[0] * ax + vi->rot[1] * ay + vi->rot[2] * az + vi->trans[0];
    *y = vi->rot[3] * ax + vi->rot[4] * ay + vi->rot[5] * az + vi->trans[1];
    *z = vi->rot[6] * ax + vi->rot[7] * ay + vi->rot[8] * az + vi->trans[2];
}

/* Adds one entry to `bin`: true when listed, false when the list is full and the bin is not
 * on it. A bin's entries are either all listed or all not, since lists never shrink. */
static bool list_add(SemshadeBinList* L, uint bin) {
    uint k = 0;
    while (k < L->size && L->bin[k] != bin) ++k;
    if (k < L->size) {
        L->offset[k]++;
        return true;
    }
    if (L->size == SEMSHADE_BIN_LIST) return false;
    L->bin[k] = bin;
    L->offset[k] = 1;
    L->size++;
    return true;
}

static uint list_find(const SemshadeBinList* L, uint bin) {
    uint k = 0;
    while (k < L->size && L->bin[k] != bin) ++k;
    return k;
}

static uint2 rect_of(__global const uint2* rects, uint at, int* x0, int* y0, int* x1, int* y1) {
    const uint2 rc = rects[at];
    *x0 = (int)(rc.x & 0xffffu);
    *x1 = (int)(rc.x >> 16);
    *y0 = (int)(rc.y & 0xffffu);
    *y1 = (int)(rc.y >> 16);
    return rc;
}

/* For atom j of chunk c, at c * SEMSHADE_CHUNK + j (in work order, so both kernels stream):
 * rects = (x0 | x1 << 16, y0 | y1 << 16), its pixel rectangle; sliceOf, its depth slice.
 * binCounts holds 2 × bins counters: listed entries, then overflow entries. */
__kernel void gbuffer_transform_count(__global const SemshadeChunk* chunks,
                                      __global const SemshadeVisibleInstance* instances,
                                      __global const float4* atoms, const SemshadeGBufferParams P,
                                      __global uint2* rects, __global uchar* sliceOf,
                                      __global SemshadeBinList* lists, __global uint* binCounts) {
    const uint c = get_global_id(0);
    if (c >= P.chunks) return;
    const SemshadeChunk ch = chunks[c];
    const SemshadeVisibleInstance vi = instances[ch.visible];
    __global uint* overflow = binCounts + P.tilesX * P.tilesY * P.slices;
    SemshadeBinList L;
    L.size = 0;
    for (uint base = 0; base < ch.count; base += SEMSHADE_LANES) {
        floatL x, y, z, r;
        chunk_spheres(&ch, &vi, atoms, base, &x, &y, &z, &r);
        intL rx0, ry0, rx1, ry1;
        sphere_rects(&P, x, y, z, r, &rx0, &ry0, &rx1, &ry1);
        int bx0[SEMSHADE_LANES], by0[SEMSHADE_LANES], bx1[SEMSHADE_LANES], by1[SEMSHADE_LANES];
        int sl[SEMSHADE_LANES];
        STORE_L(rx0, 0, bx0);
        STORE_L(ry0, 0, by0);
        STORE_L(rx1, 0, bx1);
        STORE_L(ry1, 0, by1);
        STORE_L(depth_slices(&P, z, r), 0, sl);
        const uint n = min((uint)SEMSHADE_LANES, ch.count - base);
        for (uint l = 0; l < n; ++l) {
            const uint at = c * SEMSHADE_CHUNK + base + l;
            rects[at] = (uint2)((uint)bx0[l] | (uint)bx1[l] << 16, (uint)by0[l] | (uint)by1[l] << 16);
            sliceOf[at] = (uchar)sl[l];
            if (bx0[l] > bx1[l]) continue;
            for (int ty = by0[l] / SEMSHADE_TILE; ty <= by1[l] / SEMSHADE_TILE; ++ty)
                for (int tx = bx0[l] / SEMSHADE_TILE; tx <= bx1[l] / SEMSHADE_TILE; ++tx) {
                    const uint bin = (uint)(ty * (int)P.tilesX + tx) * P.slices + (uint)sl[l];
                    if (!list_add(&L, bin)) atomic_inc(&overflow[bin]);
                }
        }
    }
    /* One atomic per listed bin reserves the chunk's range in it: fill needs no atomics there. */
    for (uint k = 0; k < L.size; ++k) L.offset[k] = atomic_add(&binCounts[L.bin[k]], L.offset[k]);
    lists[c] = L;
}

/* Bin entries carry the sphere itself, so the shade loop streams through its bins instead of
 * gathering spheres at random (that gather's cache misses were a third of the shade time).
 * A bin holds its listed entries from binStart, then its overflow entries from the cursor
 * the host set past them. */
__kernel void gbuffer_bin_fill(__global const SemshadeChunk* chunks,
                               __global const SemshadeVisibleInstance* instances,
                               __global const float4* atoms, const SemshadeGBufferParams P,
                               __global const uint2* rects, __global const uchar* sliceOf,
                               __global const SemshadeBinList* lists, __global const uint* binStart,
                               __global uint* overflowCursor, __global SemshadeSphere* entries) {
    const uint c = get_global_id(0);
    if (c >= P.chunks) return;
    const SemshadeChunk ch = chunks[c];
    const SemshadeVisibleInstance vi = instances[ch.visible];
    SemshadeBinList L = lists[c];
    for (uint k = 0; k < L.size; ++k) L.offset[k] += binStart[L.bin[k]];
    for (uint base = 0; base < ch.count; base += SEMSHADE_LANES) {
        floatL x, y, z, r;
        chunk_spheres(&ch, &vi, atoms, base, &x, &y, &z, &r);
        float sx[SEMSHADE_LANES], sy[SEMSHADE_LANES], sz[SEMSHADE_LANES], sr[SEMSHADE_LANES];
        STORE_L(x, 0, sx);
        STORE_L(y, 0, sy);
        STORE_L(z, 0, sz);
        STORE_L(r, 0, sr);
        const uint n = min((uint)SEMSHADE_LANES, ch.count - base);
        for (uint l = 0; l < n; ++l) {
            int x0, y0, x1, y1;
            const uint at = c * SEMSHADE_CHUNK + base + l;
            const uint2 rc = rect_of(rects, at, &x0, &y0, &x1, &y1);
            if (x0 > x1) continue;
            SemshadeSphere e;
            e.x = sx[l];
            e.y = sy[l];
            e.z = sz[l];
            e.r = sr[l];
            e.rectX = rc.x;
            e.rectY = rc.y;
            e.visible = ch.visible;
            e.slot = ch.firstSlot + base + l;
            const uint slice = sliceOf[at];
            for (int ty = y0 / SEMSHADE_TILE; ty <= y1 / SEMSHADE_TILE; ++ty)
                for (int tx = x0 / SEMSHADE_TILE; tx <= x1 / SEMSHADE_TILE; ++tx) {
                    const uint bin = (uint)(ty * (int)P.tilesX + tx) * P.slices + slice;
                    const uint k = list_find(&L, bin);
                    entries[k < L.size ? L.offset[k]++ : atomic_inc(&overflowCursor[bin])] = e;
                }
        }
    }
}

/* Rows one shade work-item owns: a whole tile on CPUs, so each bin entry is read once per
 * tile, not once per row (reading and rejecting entries cost more than intersecting them);
 * one row on GPUs, where a work-item is a pixel. */
#if SEMSHADE_LANES == SEMSHADE_TILE
#define SHADE_ROWS SEMSHADE_TILE
#else
#define SHADE_ROWS 1
#endif

/* Writes one row's LANES pixels from their nearest hits (entry indices, BACKGROUND if none):
 * per-lane gathers of the winners, then whole-vector math and one vector store per plane
 * (scalar stores into ten planes were a fifth of the shade time). */
static void write_row(const SemshadeGBufferParams* P, __global const SemshadeSphere* entries,
                      __global const SemshadeVisibleInstance* instances, __global const uint* atomColors,
                      uint plane, int x0, int y, floatL u, float v, floatL bestT, uintL bestIdx,
                      __global float* position, __global float* normal, __global float* depth,
                      __global uint* instanceId, __global uint* atomId, __global uint* albedo) {
    uint bi[SEMSHADE_LANES], inst[SEMSHADE_LANES], atom[SEMSHADE_LANES], col[SEMSHADE_LANES];
    float cx[SEMSHADE_LANES], cy[SEMSHADE_LANES], cz[SEMSHADE_LANES];
    STORE_L(bestIdx, 0, bi);
    for (int l = 0; l < SEMSHADE_LANES; ++l) {
        const uint idx = bi[l];
        inst[l] = atom[l] = SEMSHADE_BACKGROUND;
        col[l] = 0u;
        cx[l] = cy[l] = cz[l] = 0.0f;
        if (idx == SEMSHADE_BACKGROUND) continue;
        __global const SemshadeSphere* e = entries + idx;
        const SemshadeVisibleInstance vi = instances[e->visible];
        cx[l] = e->x;
        cy[l] = e->y;
        cz[l] = e->z;
        inst[l] = vi.instanceId;
        atom[l] = e->slot - vi.firstSlot;
        col[l] = (vi.color >> 24) != 0u ? vi.color : atomColors[vi.atomOffset + atom[l]];
    }
    /* Padding lanes and rows stay background: rectangles are clamped to the image. */
    const intL hit = bestIdx != (uintL)(SEMSHADE_BACKGROUND);
    const floatL t = bestT;
    const floatL px = P->orthographic ? u : u * t, py = P->orthographic ? (floatL)(v) : v * t;
    const floatL dx = px - LOAD_L(0, cx), dy = py - LOAD_L(0, cy), dz = t - LOAD_L(0, cz);
    const floatL len = sqrt(dx * dx + dy * dy + dz * dz);
    floatL nx = dx / len, ny = dy / len, nz = dz / len;
    /* Camera inside the sphere: the far (inner) surface is seen; face it to the viewer. */
    const floatL facing = P->orthographic ? nz : nx * u + (ny * v + nz);
    const floatL flip = LANE_SEL((floatL)(1.0f), (floatL)(-1.0f), facing > 0.0f);
    nx *= flip;
    ny *= flip;
    nz *= flip;
    const floatL zero = (floatL)(0.0f);
    const uint o = (uint)y * P->pitch + (uint)x0;
    STORE_L(LANE_SEL(zero, px, hit), o, position);
    STORE_L(LANE_SEL(zero, py, hit), o + plane, position);
    STORE_L(LANE_SEL(zero, t, hit), o + 2 * plane, position);
    STORE_L(LANE_SEL(zero, nx, hit), o, normal);
    STORE_L(LANE_SEL(zero, ny, hit), o + plane, normal);
    STORE_L(LANE_SEL(zero, nz, hit), o + 2 * plane, normal);
    STORE_L(LANE_SEL(zero, t, hit), o, depth);
    const uintL bg = (uintL)(SEMSHADE_BACKGROUND);
    STORE_L(LANE_SEL(bg, LOAD_L(0, inst), hit), o, instanceId);
    STORE_L(LANE_SEL(bg, LOAD_L(0, atom), hit), o, atomId);
    STORE_L(LANE_SEL((uintL)(0u), LOAD_L(0, col), hit), o, albedo);
}

/* Output planes are `plane` floats/uints apart: position and normal hold x, y, z planes. */
__kernel void gbuffer_shade(const SemshadeGBufferParams P, __global const uint* binStart,
                            __global const SemshadeSphere* entries,
                            __global const SemshadeVisibleInstance* instances,
                            __global const uint* atomColors, const uint plane, __global float* position,
                            __global float* normal, __global float* depth, __global uint* instanceId,
                            __global uint* atomId, __global uint* albedo) {
    const int x0 = (int)get_global_id(0) * SEMSHADE_LANES;
    const int y0 = (int)get_global_id(1) * SHADE_ROWS;
    const int tile = (y0 / SEMSHADE_TILE) * (int)P.tilesX + x0 / SEMSHADE_TILE;
    const float sx = (P.orthographic ? P.orthoHalfHeight : P.tanHalfFovY) * P.aspect;
    const float sy = P.orthographic ? P.orthoHalfHeight : P.tanHalfFovY;

    /* Ray of each lane: perspective o = 0, d = (u, v, 1) so the ray parameter is view z;
     * orthographic o = (u, v, 0), d = (0, 0, 1). */
    const floatL u = (((float)x0 + LANE_IOTA + 0.5f) * (2.0f / (float)P.width) - 1.0f) * sx;
    float vRow[SHADE_ROWS];
    floatL aRow[SHADE_ROWS], invARow[SHADE_ROWS], bestT[SHADE_ROWS];
    uintL bestSlot[SHADE_ROWS], bestEntry[SHADE_ROWS]; /* ties go to the smaller slot */
    for (int row = 0; row < SHADE_ROWS; ++row) {
        const float v = (1.0f - ((float)(y0 + row) + 0.5f) * (2.0f / (float)P.height)) * sy;
        vRow[row] = v;
        aRow[row] = u * u + (v * v + 1.0f);
        invARow[row] = 1.0f / aRow[row];
        bestT[row] = (floatL)(MAXFLOAT);
        bestSlot[row] = (uintL)(SEMSHADE_BACKGROUND);
        bestEntry[row] = (uintL)(SEMSHADE_BACKGROUND);
    }
    /* Rows whose every lane already has a hit nearer than any later slice can start. */
    const uint allRows = SHADE_ROWS == 32 ? 0xffffffffu : (1u << SHADE_ROWS) - 1u;
    uint done = 0;

    const uint base = (uint)tile * P.slices;
    for (uint s = 0; s < P.slices && done != allRows; ++s) {
        const uint end = binStart[base + s + 1];
        for (uint i = binStart[base + s]; i < end; ++i) {
            __global const SemshadeSphere* e = entries + i;
#if SEMSHADE_LANES < SEMSHADE_TILE
            /* A tile's entries overlap the tile, not necessarily this work-item's columns. */
            const uint rx = e->rectX;
            if (x0 + SEMSHADE_LANES - 1 < (int)(rx & 0xffffu) || x0 > (int)(rx >> 16)) continue;
#endif
            const uint ry = e->rectY;
            const int r0 = max((int)(ry & 0xffffu), y0) - y0;
            const int r1 = min((int)(ry >> 16), y0 + SHADE_ROWS - 1) - y0;
            const float4 sp = vload4(0, (__global const float*)e);
            const float r2 = sp.w * sp.w;
            const float c = (sp.x * sp.x + sp.y * sp.y + sp.z * sp.z) - r2;
            const uintL slotL = (uintL)(e->slot), entryL = (uintL)(i);
            for (int row = r0; row <= r1; ++row) {
                if ((done >> row) & 1u) continue;
                const float v = vRow[row];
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
                    const floatL a = aRow[row];
                    const floatL b = u * sp.x + (v * sp.y + sp.z);
                    const floatL k = b * invARow[row];
                    const floatL fx = sp.x - k * u, fy = sp.y - k * v, fz = sp.z - k;
                    const floatL disc = r2 - (fx * fx + fy * fy + fz * fz);
                    const floatL h = sqrt(fmax(disc, 0.0f) * a);
                    const floatL q = b + copysign(h, b);
                    const floatL t1 = q * invARow[row];
                    const floatL t2 = c / q;
                    const floatL tn = fmin(t1, t2), tf = fmax(t1, t2);
                    t = LANE_SEL(tf, tn, tn >= P.nearZ);
                    valid = (disc >= 0.0f) & (q != 0.0f) & (t >= P.nearZ);
                }
                const floatL bt = bestT[row];
                const uintL bs = bestSlot[row];
                const intL better = valid & ((t < bt) | ((t == bt) & (slotL < bs)));
                bestT[row] = LANE_SEL(bt, t, better);
                bestSlot[row] = LANE_SEL(bs, slotL, better);
                bestEntry[row] = LANE_SEL(bestEntry[row], entryL, better);
            }
        }
        /* Every sphere of later slices starts at least at the next slice's near depth, up to
         * float rounding of its slice and of its hit depth: hence the margin, absolute for
         * the slice arithmetic, relative (~8 ulps) for depths far beyond the slice size. */
        const float next = P.sliceZ0 + (float)(s + 1) * P.sliceDepth;
        const float nextNear = next - 1e-4f * P.sliceDepth - 1e-6f * fabs(next);
        for (int row = 0; row < SHADE_ROWS; ++row)
            if (LANE_ALL(bestT[row] < nextNear)) done |= 1u << row;
    }

    for (int row = 0; row < SHADE_ROWS; ++row)
        write_row(&P, entries, instances, atomColors, plane, x0, y0 + row, u, vRow[row], bestT[row], bestEntry[row],
                  position, normal, depth, instanceId, atomId, albedo);
}
