/* Sphere G-buffer: exact ray–sphere intersection per pixel over tile bins.
 *
 *  1. gbuffer_transform_count: one work-item per chunk of up to SEMSHADE_CHUNK atoms of one
 *     instance (a float16 vector on CPUs) → camera-space spheres with conservative pixel
 *     rectangles, stored per chunk, and one place in the (tile, depth slice) bin of every
 *     tile the chunk's rectangles span.
 *  2. (host) exclusive scan of the counts → bin start offsets.
 *  3. gbuffer_bin_fill: the chunk's index into those places.
 *  4. gbuffer_shade: one work-item per tile on CPUs (16 lanes × 16 rows; one pixel on GPUs)
 *     walks the tile's bins front to back, reads each binned chunk's spheres in a row and
 *     intersects each only with the rows its rectangle covers, skipping rows where every lane
 *     it covers already has a hit nearer than the next slice; the tile stops once every lane
 *     of every row has.
 *
 * Bins hold chunks, not spheres: an instance's atoms are close together, so a chunk spans few
 * tiles, and binning it costs one atomic and one 4-byte entry per tile instead of one per
 * (sphere, tile) with the sphere copied in. Scattering 32-byte sphere entries into bins was
 * most of the binning time; spheres now stay where the transform wrote them, in the order
 * shade reads them. The atomic's return value is the chunk's place, so fill needs none, except
 * for the rare chunk spanning more than SEMSHADE_BIN_LIST tiles (overflow counters). Chunks
 * run in screen order (the host sorts them by the bin of their instance's centre).
 *
 * The nearest hit is chosen by (depth, sphere slot), so the result does not depend on the
 * order atomics filled the bins: bit-identical run to run. */
#include "shared/gbuffer_types.h"
#include "shared/lanes.h"
#include "shared/view.h"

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

/* Pixel rectangles of LANES camera-space spheres, inclusive, clamped to the image; off screen
 * or covering no pixel centre: x0 = 0xffff > x1, which every column test rejects.
 *
 * Tight: the pixels whose centres the projected disc may cover, widened only by a bound on the
 * float error of the bounds (plus 0.01 px). Shade intersects each sphere with every row of its
 * rectangle, and LOD spheres are about a pixel across, so the one-pixel padding this replaced
 * tripled their rows. */
static void sphere_rects(const SemshadeGBufferParams* P, floatL x, floatL y, floatL z, floatL r, intL* x0,
                         intL* y0, intL* x1, intL* y1) {
    const float W = (float)P->view.width, H = (float)P->view.height;
    floatL xlo, xhi, ylo, yhi; /* in units of the screen half-extent: [-1, 1] spans the image */
    floatL ex, ey;             /* error bounds of those, same units */
    intL cut;                  /* reaches the near plane: may cover any pixel */
    /* ~16 ulps per operand magnitude: the bounds take a handful of roundings each. */
    const float eps = 16.0f * FLT_EPSILON;
    const float hx = P->view.sx, hy = P->view.sy;
    if (P->view.orthographic) {
        xlo = (x - r) / hx;
        xhi = (x + r) / hx;
        ylo = (y - r) / hy;
        yhi = (y + r) / hy;
        ex = eps * (fabs(x) + r) / hx;
        ey = eps * (fabs(y) + r) / hy;
        cut = (intL)(0);
    } else {
        cut = z - r <= P->view.nearZ;
        /* Tangent lines from the eye to the circle in the xz (yz) plane: exact bounds of the
         * projected sphere where z > r (the other lanes take the whole image below). */
        const floatL den = fmax(z * z - r * r, FLT_MIN);
        const floatL sqx = r * sqrt(x * x + den);
        const floatL sqy = r * sqrt(y * y + den);
        xlo = (x * z - sqx) / (den * hx);
        xhi = (x * z + sqx) / (den * hx);
        ylo = (y * z - sqy) / (den * hy);
        yhi = (y * z + sqy) / (den * hy);
        /* Numerators round relative to |xz| + sq; the denominator z² − r² relative to
         * (z² + r²), which scales the whole quotient. */
        const floatL rel = eps * (z * z + r * r) / den;
        ex = eps * (fabs(x * z) + sqx) / (den * hx) + rel * (fabs(x * z) + sqx) / (den * hx);
        ey = eps * (fabs(y * z) + sqy) / (den * hy) + rel * (fabs(y * z) + sqy) / (den * hy);
    }
    /* Pixel p's sample p + 0.5 + jitter lies at (ndc + 1) W / 2: the first and last samples
     * inside (subtracting a zero jitter is exact). */
    const floatL mx = ex * 0.5f * W + 0.01f, my = ey * 0.5f * H + 0.01f;
    const float jx = P->view.jitterX, jy = P->view.jitterY;
    floatL fx0 = ceil(((xlo + 1.0f) * 0.5f * W - 0.5f - mx) - jx);
    floatL fx1 = floor(((xhi + 1.0f) * 0.5f * W - 0.5f + mx) - jx);
    floatL fy0 = ceil(((1.0f - yhi) * 0.5f * H - 0.5f - my) - jy);
    floatL fy1 = floor(((1.0f - ylo) * 0.5f * H - 0.5f + my) - jy);
    fx0 = LANE_SEL(fx0, (floatL)(0.0f), cut);
    fy0 = LANE_SEL(fy0, (floatL)(0.0f), cut);
    fx1 = LANE_SEL(fx1, (floatL)(W - 1.0f), cut);
    fy1 = LANE_SEL(fy1, (floatL)(H - 1.0f), cut);
    /* Comparisons are false on NaN: such a lane is off screen. */
    const intL on = (z + r >= P->view.nearZ) & (fx1 >= 0.0f) & (fy1 >= 0.0f) & (fx0 <= W - 1.0f) &
                    (fy0 <= H - 1.0f) & (fx0 <= fx1) & (fy0 <= fy1);
    *x0 = LANE_SEL((intL)(0xffff), CONVERT_INTL(fmax(fx0, 0.0f)), on);
    *y0 = LANE_SEL((intL)(0), CONVERT_INTL(fmax(fy0, 0.0f)), on);
    *x1 = LANE_SEL((intL)(0), CONVERT_INTL(fmin(fx1, W - 1.0f)), on);
    *y1 = LANE_SEL((intL)(0), CONVERT_INTL(fmin(fy1, H - 1.0f)), on);
}

/* Depth slice of a sphere's near extent: every hit on it lies at or beyond the slice's start. */
static intL depth_slices(const SemshadeGBufferParams* P, floatL z, floatL r) {
    const floatL f = floor((z - r - P->sliceZ0) * P->invSliceDepth);
    return CONVERT_INTL(clamp(f, 0.0f, (float)(P->slices - 1)));
}

/* Camera-space spheres of atoms [base, base + LANES) of a chunk. */
static void chunk_spheres(const SemshadeChunk* ch, const SemshadeVisibleInstance* vi,
                          __global const float4* atoms, uint base, floatL* x, floatL* y, floatL* z,
                          floatL* r) {
    floatL ax, ay, az;
    load_atoms(atoms + vi->atomOffset + ch->firstAtom + base, &ax, &ay, &az, r);
    *x = vi->rot[0] * ax + vi->rot[1] * ay + vi->rot[2] * az + vi->trans[0];
    *y = vi->rot[3] * ax + vi->rot[4] * ay + vi->rot[5] * az + vi->trans[1];
    *z = vi->rot[6] * ax + vi->rot[7] * ay + vi->rot[8] * az + vi->trans[2];
}

/* Sphere j of chunk c goes to [c * SEMSHADE_CHUNK + j] of spheres (camera-space centre and
 * radius) and rects (x0 | x1 << 16, y0 | y1 << 16: its conservative pixel rectangle,
 * inclusive, clamped to the image; x0 > x1 off screen), in work order: written and read as
 * streams. Shade reads a rectangle first, the sphere only where it overlaps; slot and ids
 * come from the chunk. binCounts holds 2 × bins counters: listed places, then overflow. */
__kernel void gbuffer_transform_count(__global const SemshadeChunk* chunks,
                                      __global const SemshadeVisibleInstance* instances,
                                      __global const float4* atoms, const SemshadeGBufferParams P,
                                      __global float4* spheres, __global uint2* rects,
                                      __global SemshadeBinList* lists, __global uint* binCounts) {
    const uint c = get_global_id(0);
    if (c >= P.chunks) return;
    const SemshadeChunk ch = chunks[c];
    const SemshadeVisibleInstance vi = instances[ch.visible];
    int bx0 = 0xffff, by0 = 0xffff, bx1 = -1, by1 = -1, slice = (int)P.slices - 1;
    for (uint base = 0; base < ch.count; base += SEMSHADE_LANES) {
        floatL x, y, z, r;
        chunk_spheres(&ch, &vi, atoms, base, &x, &y, &z, &r);
        intL rx0, ry0, rx1, ry1;
        sphere_rects(&P, x, y, z, r, &rx0, &ry0, &rx1, &ry1);
        float sx[SEMSHADE_LANES], sy[SEMSHADE_LANES], sz[SEMSHADE_LANES], sr[SEMSHADE_LANES];
        int lx0[SEMSHADE_LANES], ly0[SEMSHADE_LANES], lx1[SEMSHADE_LANES], ly1[SEMSHADE_LANES];
        int sl[SEMSHADE_LANES];
        STORE_L(x, 0, sx);
        STORE_L(y, 0, sy);
        STORE_L(z, 0, sz);
        STORE_L(r, 0, sr);
        STORE_L(rx0, 0, lx0);
        STORE_L(ry0, 0, ly0);
        STORE_L(rx1, 0, lx1);
        STORE_L(ry1, 0, ly1);
        STORE_L(depth_slices(&P, z, r), 0, sl);
        const uint n = min((uint)SEMSHADE_LANES, ch.count - base);
        for (uint l = 0; l < n; ++l) {
            const uint at = c * SEMSHADE_CHUNK + base + l;
            spheres[at] = (float4)(sx[l], sy[l], sz[l], sr[l]);
            rects[at] = (uint2)((uint)lx0[l] | (uint)lx1[l] << 16, (uint)ly0[l] | (uint)ly1[l] << 16);
            if (lx0[l] > lx1[l]) continue;
            /* The chunk's box, and the slice of its nearest sphere: every sphere of the chunk
             * starts at or beyond that slice, which keeps the early-out exact. */
            bx0 = min(bx0, lx0[l]);
            by0 = min(by0, ly0[l]);
            bx1 = max(bx1, lx1[l]);
            by1 = max(by1, ly1[l]);
            slice = min(slice, sl[l]);
        }
    }
    SemshadeBinList L;
    L.size = 0;
    if (bx1 >= 0) {
        const int tx0 = bx0 / SEMSHADE_TILE, tx1 = bx1 / SEMSHADE_TILE;
        const int ty0 = by0 / SEMSHADE_TILE, ty1 = by1 / SEMSHADE_TILE;
        L.tilesX = (uint)tx0 | (uint)tx1 << 16;
        L.tilesY = (uint)ty0 | (uint)ty1 << 16;
        L.slice = (uint)slice;
        __global uint* overflow = binCounts + P.tilesX * P.tilesY * P.slices;
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) {
                const uint bin = (uint)(ty * (int)P.tilesX + tx) * P.slices + (uint)slice;
                if (L.size < SEMSHADE_BIN_LIST)
                    L.offset[L.size] = atomic_inc(&binCounts[bin]);
                else
                    atomic_inc(&overflow[bin]);
                L.size++;
            }
    }
    lists[c] = L;
}

/* A bin holds its listed places from binStart, then its overflow places from the cursor the
 * host set past them. */
__kernel void gbuffer_bin_fill(const SemshadeGBufferParams P, __global const SemshadeBinList* lists,
                               __global const uint* binStart, __global uint* overflowCursor,
                               __global uint* entries) {
    const uint c = get_global_id(0);
    if (c >= P.chunks) return;
    const SemshadeBinList L = lists[c];
    if (L.size == 0) return;
    uint k = 0;
    for (int ty = (int)(L.tilesY & 0xffffu); ty <= (int)(L.tilesY >> 16); ++ty)
        for (int tx = (int)(L.tilesX & 0xffffu); tx <= (int)(L.tilesX >> 16); ++tx, ++k) {
            const uint bin = (uint)(ty * (int)P.tilesX + tx) * P.slices + L.slice;
            entries[k < SEMSHADE_BIN_LIST ? binStart[bin] + L.offset[k] : atomic_inc(&overflowCursor[bin])] =
                c;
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

/* A whole row segment at once. `o` is a multiple of SEMSHADE_LANES (pitch and x0 are), so a
 * vector-typed store is aligned: one 64-byte store, where vstore16 became four. */
#define ROW_STORE(T, v, o, p) (*(__global T*)((p) + (o)) = (v))

/* The multiscale scheme's atom level: a packed sRGB colour with Oklab L, a and b scaled by s,
 * which is its linear RGB scaled by s³ (Oklab is the cube root of a linear map): the hue is
 * kept. A result brighter than the gamut is scaled back as a whole, never clipped per channel. */
static uint scale_oklab(uint c, float s) {
    float rgb[3];
    for (int k = 0; k < 3; ++k) {
        const float e = (float)((c >> (8 * k)) & 0xffu) / 255.0f;
        rgb[k] = e <= 0.04045f ? e / 12.92f : pow((e + 0.055f) / 1.055f, 2.4f);
    }
    float m = s * s * s;
    const float top = fmax(fmax(rgb[0], rgb[1]), rgb[2]) * m;
    if (top > 1.0f) m /= top;
    uint out = c & 0xff000000u;
    for (int k = 0; k < 3; ++k) {
        const float v = clamp(rgb[k] * m, 0.0f, 1.0f);
        const float e = v <= 0.0031308f ? 12.92f * v : 1.055f * pow(v, 1.0f / 2.4f) - 0.055f;
        out |= (uint)clamp((int)rint(e * 255.0f), 0, 255) << (8 * k);
    }
    return out;
}

/* Writes one row's LANES pixels from their nearest hits (sphere indices, BACKGROUND if none):
 * per-lane gathers of the winners, then whole-vector math and one vector store per plane
 * (scalar stores into ten planes were a fifth of the shade time). */
static void write_row(const SemshadeGBufferParams* P, __global const SemshadeChunk* chunks,
                      __global const float4* spheres, __global const SemshadeVisibleInstance* instances,
                      __global const uint* atomColors, __global const uint* sphereAtom,
                      __global const float* atomShade, uint plane, int x0, int y, floatL u, float v,
                      floatL bestT, uintL bestIdx, __global float* position, __global float* normal,
                      __global float* depth, __global uint* instanceId, __global uint* atomId,
                      __global uint* albedo) {
    const uint o = (uint)y * P->view.pitch + (uint)x0;
    const floatL zero = (floatL)(0.0f);
    const uintL bg = (uintL)(SEMSHADE_BACKGROUND);
    /* Padding lanes and rows stay background: rectangles are clamped to the image. */
    const intL hit = bestIdx != bg;
    if (!LANE_ANY(hit)) { /* a background row: most rows of most frames */
        ROW_STORE(floatL, zero, o, position);
        ROW_STORE(floatL, zero, o + plane, position);
        ROW_STORE(floatL, zero, o + 2 * plane, position);
        ROW_STORE(floatL, zero, o, normal);
        ROW_STORE(floatL, zero, o + plane, normal);
        ROW_STORE(floatL, zero, o + 2 * plane, normal);
        ROW_STORE(floatL, zero, o, depth);
        ROW_STORE(uintL, bg, o, instanceId);
        ROW_STORE(uintL, bg, o, atomId);
        ROW_STORE(uintL, (uintL)(0u), o, albedo);
        return;
    }
    uint bi[SEMSHADE_LANES], inst[SEMSHADE_LANES], atom[SEMSHADE_LANES], col[SEMSHADE_LANES];
    float cx[SEMSHADE_LANES], cy[SEMSHADE_LANES], cz[SEMSHADE_LANES];
    STORE_L(bestIdx, 0, bi);
    for (int l = 0; l < SEMSHADE_LANES; ++l) {
        const uint idx = bi[l];
        inst[l] = atom[l] = SEMSHADE_BACKGROUND;
        col[l] = 0u;
        cx[l] = cy[l] = cz[l] = 0.0f;
        if (idx == SEMSHADE_BACKGROUND) continue;
        const SemshadeChunk ch = chunks[idx / SEMSHADE_CHUNK];
        const SemshadeVisibleInstance vi = instances[ch.visible];
        const float4 sp = spheres[idx];
        cx[l] = sp.x;
        cy[l] = sp.y;
        cz[l] = sp.z;
        inst[l] = vi.instanceId;
        /* The sphere's place in its level; the id is the template atom it is (level 0) or
         * stands for (a cluster's representative member). */
        const uint sphere = vi.atomOffset + ch.firstAtom + idx % SEMSHADE_CHUNK;
        atom[l] = sphereAtom[sphere];
        const bool own = (vi.color >> 24) != 0u;
        col[l] = own ? vi.color : atomColors[sphere];
        if (own && P->atomShadeWeight > 0.0f)
            col[l] = scale_oklab(vi.color, 1.0f + P->atomShadeWeight * (atomShade[sphere] - 1.0f));
    }
    const floatL t = bestT;
    const floatL px = P->view.orthographic ? u : u * t, py = P->view.orthographic ? (floatL)(v) : v * t;
    const floatL dx = px - LOAD_L(0, cx), dy = py - LOAD_L(0, cy), dz = t - LOAD_L(0, cz);
    const floatL len = sqrt(dx * dx + dy * dy + dz * dz);
    floatL nx = dx / len, ny = dy / len, nz = dz / len;
    /* Camera inside the sphere: the far (inner) surface is seen; face it to the viewer. */
    const floatL facing = P->view.orthographic ? nz : nx * u + (ny * v + nz);
    const floatL flip = LANE_SEL((floatL)(1.0f), (floatL)(-1.0f), facing > 0.0f);
    nx *= flip;
    ny *= flip;
    nz *= flip;
    ROW_STORE(floatL, LANE_SEL(zero, px, hit), o, position);
    ROW_STORE(floatL, LANE_SEL(zero, py, hit), o + plane, position);
    ROW_STORE(floatL, LANE_SEL(zero, t, hit), o + 2 * plane, position);
    ROW_STORE(floatL, LANE_SEL(zero, nx, hit), o, normal);
    ROW_STORE(floatL, LANE_SEL(zero, ny, hit), o + plane, normal);
    ROW_STORE(floatL, LANE_SEL(zero, nz, hit), o + 2 * plane, normal);
    ROW_STORE(floatL, LANE_SEL(zero, t, hit), o, depth);
    ROW_STORE(uintL, LANE_SEL(bg, LOAD_L(0, inst), hit), o, instanceId);
    ROW_STORE(uintL, LANE_SEL(bg, LOAD_L(0, atom), hit), o, atomId);
    ROW_STORE(uintL, LANE_SEL((uintL)(0u), LOAD_L(0, col), hit), o, albedo);
}

/* Bit l set where lane l of the mask is true. */
static uint lane_bits(intL m) {
#if SEMSHADE_LANES == 16
    const uint16 b =
        as_uint16(m) & (uint16)(1u << 0, 1u << 1, 1u << 2, 1u << 3, 1u << 4, 1u << 5, 1u << 6, 1u << 7,
                                1u << 8, 1u << 9, 1u << 10, 1u << 11, 1u << 12, 1u << 13, 1u << 14, 1u << 15);
    const uint8 o8 = b.lo | b.hi;
    const uint4 o4 = o8.lo | o8.hi;
    const uint2 o2 = o4.lo | o4.hi;
    return o2.x | o2.y;
#else
    return m ? 1u : 0u;
#endif
}

/* Output planes are `plane` floats/uints apart: position and normal hold x, y, z planes. */
__kernel void gbuffer_shade(const SemshadeGBufferParams P, __global const uint* binStart,
                            __global const uint* entries, __global const SemshadeChunk* chunks,
                            __global const float4* spheres, __global const uint2* rects,
                            __global const SemshadeVisibleInstance* instances,
                            __global const uint* atomColors, __global const uint* sphereAtom,
                            __global const float* atomShade, const uint plane, __global float* position,
                            __global float* normal, __global float* depth, __global uint* instanceId,
                            __global uint* atomId, __global uint* albedo) {
    const int x0 = (int)get_global_id(0) * SEMSHADE_LANES;
    const int y0 = (int)get_global_id(1) * SHADE_ROWS;
    const int tile = (y0 / SEMSHADE_TILE) * (int)P.tilesX + x0 / SEMSHADE_TILE;
    const float sx = P.view.sx, sy = P.view.sy;

    /* Ray of each lane: perspective o = 0, d = (u, v, 1) so the ray parameter is view z;
     * orthographic o = (u, v, 0), d = (0, 0, 1). */
    const floatL u = SEMSHADE_PIXEL_U(float, (float)x0 + LANE_IOTA, P.view.width, sx, P.view.jitterX);
    float vRow[SHADE_ROWS];
    floatL aRow[SHADE_ROWS], invARow[SHADE_ROWS], bestT[SHADE_ROWS];
    uintL bestSlot[SHADE_ROWS], bestEntry[SHADE_ROWS]; /* ties go to the smaller slot */
    for (int row = 0; row < SHADE_ROWS; ++row) {
        const float v = SEMSHADE_PIXEL_V(float, (float)(y0 + row), P.view.height, sy, P.view.jitterY);
        vRow[row] = v;
        aRow[row] = u * u + (v * v + 1.0f);
        invARow[row] = 1.0f / aRow[row];
        bestT[row] = (floatL)(MAXFLOAT);
        bestSlot[row] = (uintL)(SEMSHADE_BACKGROUND);
        bestEntry[row] = (uintL)(SEMSHADE_BACKGROUND);
    }
    /* Per row, the lanes whose hit is nearer than any later slice can start (bit l: lane l);
     * padding lanes and rows outside the image count as settled, since no sphere reaches them.
     * A sphere skips the rows where every lane it covers is settled: at the silhouette of a
     * structure, rows with background lanes never settle as a whole, but the spheres behind
     * the structure cover only settled lanes. */
    const uint allLanes = SEMSHADE_LANES == 32 ? 0xffffffffu : (1u << SEMSHADE_LANES) - 1u;
    const int inImage = clamp((int)P.view.width - x0, 0, SEMSHADE_LANES);
    const uint padLanes = allLanes & ~(inImage == 32 ? 0xffffffffu : (1u << inImage) - 1u);
    uint settled[SHADE_ROWS];
    uint open = 0; /* rows with a lane not yet settled */
    for (int row = 0; row < SHADE_ROWS; ++row) {
        settled[row] = y0 + row < (int)P.view.height ? padLanes : allLanes;
        if (settled[row] != allLanes) open |= 1u << row;
    }

    const uint base = (uint)tile * P.slices;
    for (uint s = 0; s < P.slices && open != 0u; ++s) {
        const uint end = binStart[base + s + 1];
        for (uint i = binStart[base + s]; i < end; ++i) {
            const uint c = entries[i];
            const SemshadeChunk ch = chunks[c];
            for (uint j = 0; j < ch.count; ++j) {
                /* The chunk overlaps the tile; each of its spheres may or may not. */
                const uint at = c * SEMSHADE_CHUNK + j;
                const uint2 rc = rects[at];
                const int c0 = max((int)(rc.x & 0xffffu), x0) - x0;
                const int c1 = min((int)(rc.x >> 16), x0 + SEMSHADE_LANES - 1) - x0;
                if (c0 > c1) continue;
                /* Lanes c0..c1 of the work-item's row. */
                const uint lanes = (allLanes >> (SEMSHADE_LANES - 1 - (c1 - c0))) << c0;
                const int r0 = max((int)(rc.y & 0xffffu), y0) - y0;
                const int r1 = min((int)(rc.y >> 16), y0 + SHADE_ROWS - 1) - y0;
                const float4 sp = spheres[at];
                const float r2 = sp.w * sp.w;
                const float cc = (sp.x * sp.x + sp.y * sp.y + sp.z * sp.z) - r2;
                const uintL slotL = (uintL)(ch.firstSlot + j), entryL = (uintL)(at);
                for (int row = r0; row <= r1; ++row) {
                    if ((lanes & ~settled[row]) == 0u) continue;
                    const floatL bt = bestT[row];
                    const float v = vRow[row];
                    floatL t;
                    intL valid;
                    /* Branch-free on purpose: skipping the square root and division for
                     * rows that miss, or whose lanes all have nearer hits, made shade 1.5-2×
                     * slower on PoCL (the any/all tests mispredict). */
                    if (P.view.orthographic) {
                        const floatL dx = u - sp.x;
                        const float dy = v - sp.y;
                        const floatL disc = (r2 - dy * dy) - dx * dx;
                        const floatL h = sqrt(fmax(disc, 0.0f));
                        const floatL tn = sp.z - h;
                        t = LANE_SEL(sp.z + h, tn, tn >= P.view.nearZ);
                        valid = (disc >= 0.0f) & (t >= P.view.nearZ);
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
                        const floatL t2 = cc / q;
                        const floatL tn = fmin(t1, t2), tf = fmax(t1, t2);
                        t = LANE_SEL(tf, tn, tn >= P.view.nearZ);
                        valid = (disc >= 0.0f) & (q != 0.0f) & (t >= P.view.nearZ);
                    }
                    const uintL bs = bestSlot[row];
                    const intL better = valid & ((t < bt) | ((t == bt) & (slotL < bs)));
                    bestT[row] = LANE_SEL(bt, t, better);
                    bestSlot[row] = LANE_SEL(bs, slotL, better);
                    bestEntry[row] = LANE_SEL(bestEntry[row], entryL, better);
                }
            }
        }
        /* Every sphere of later slices starts at least at the next slice's near depth, up to
         * float rounding of its slice and of its hit depth: hence the margin, absolute for
         * the slice arithmetic, relative (~8 ulps) for depths far beyond the slice size. */
        const float next = P.sliceZ0 + (float)(s + 1) * P.sliceDepth;
        const float nextNear = next - 1e-4f * P.sliceDepth - 1e-6f * fabs(next);
        for (int row = 0; row < SHADE_ROWS; ++row) {
            settled[row] |= lane_bits(bestT[row] < nextNear);
            if (settled[row] == allLanes) open &= ~(1u << row);
        }
    }

    for (int row = 0; row < SHADE_ROWS; ++row)
        write_row(&P, chunks, spheres, instances, atomColors, sphereAtom, atomShade, plane, x0, y0 + row, u,
                  vRow[row], bestT[row], bestEntry[row], position, normal, depth, instanceId, atomId, albedo);
}
