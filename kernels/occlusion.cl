/* Semantic screen-space directional occlusion (paper §3, Fig. 3; Ritschel et al. 2009).
 *
 * Per pixel x with normal n, for each radius R ∈ {near, far}: N cosine-distributed hemisphere
 * directions ω_i (sampling.h, rotated per pixel) and sample points q_i = x + λ_i R ω_i. Each
 * q_i is projected; ONE 8-byte gather of depthRegion at its pixel gives the surface depth d
 * there and both region ids (position is never gathered). q_i is occluded iff
 *
 *     q_i is in front of the eye and on screen,
 *     bias < q_i.z − d < R          (surface closer to the viewer, range-checked),
 *     region(q_i) ≠ 0               (0: background or casts-occlusion off),
 *     region(q_i) ≠ region(x)       (semantic only; at the evaluated level).
 *
 * V_R = unoccluded / N (cosine-weighted visibility: Malley already carries the cosine), and
 * V = V_near · V_far. Directional light: environment L(ω) = A · lerp(ground, sky, (1 + ω_y)/2)
 * gathered over the unoccluded NEAR directions, times V_far (the far radius darkens the
 * near-scale directional light as a scalar; sampling the environment twice would only add
 * noise). L is linear in ω_y, so only the unoccluded count and Σω_y are accumulated and RGB is
 * formed once at the end. Unoccluded, its expectation is A · lerp(ground, sky, 1/2 + n_y/3)
 * (E[ω] = 2/3 n for cosine-distributed ω): the "analytic environment" used for pixels that do
 * not receive occlusion, for samples = 0, and as the s = 0 end of the strength blend
 * V' = 1 − s(1 − V), rgb' = env + s(rgb − env).
 *
 * Background and padding: V = 1, rgb = 0 (the composite paints the background colour).
 *
 * Two compile-time variants: occlusion_one_level evaluates the region set selected by
 * levelShift; with -DSEMSHADE_TWO_LEVELS=1, occlusion_two_levels evaluates levels k and k+1 in
 * the same sample loop (same gathers) and blends the final results with t.
 *
 * One work-item shades SEMSHADE_LANES consecutive pixels of a row (float16 on CPU devices,
 * scalar per pixel on GPUs). */
#include "shared/lanes.h"
#include "shared/occlusion_types.h"
#include "shared/sampling.h"

#ifndef SEMSHADE_TWO_LEVELS
#define SEMSHADE_TWO_LEVELS 0
#endif

SEMSHADE_DEFINE_HASHES(uintL, _l)

/* What a work-item knows about its receiving pixels. */
typedef struct {
    floatL px, py, pz;                         /* view-space position rebuilt from depth */
    floatL tx, ty, tz, bx, by, bz, nx, ny, nz; /* tangent frame */
    uintL selfK, selfK1; /* own 16-bit regions; 0x10000 (never equal) with the region test off */
} Receiver;

/* Unoccluded samples of one radius and their Σ ω_y, per evaluated level. */
typedef struct {
    floatL visK, sumYK;
#if SEMSHADE_TWO_LEVELS
    floatL visK1, sumYK1;
#endif
} Tally;

/* Per-lane Cranley–Patterson rotation of one sample set. */
typedef struct {
    uintL rho0, rho2;  /* added to dimensions 0 and 2 */
    floatL cosA, sinA; /* dimension 1, as the angle 2π ρ1 */
} Rotation;

static inline Rotation pixel_rotation(const SemshadeOcclusionParams* P, uintL pixelHash, uint salt) {
    Rotation r;
    if (!P->rotate) {
        r.rho0 = r.rho2 = (uintL)(0u);
        r.cosA = (floatL)(1.0f);
        r.sinA = (floatL)(0.0f);
        return r;
    }
    const uintL s = (uintL)(salt);
    r.rho0 = semshade_rotation_l(pixelHash, s, (uintL)(0u));
    r.rho2 = semshade_rotation_l(pixelHash, s, (uintL)(2u));
    const floatL a = SEMSHADE_TWO_PI_F * semshade_unit_l(semshade_rotation_l(pixelHash, s, (uintL)(1u)));
    r.cosA = cos(a);
    r.sinA = sin(a);
    return r;
}

static inline void sample_radius(const SemshadeOcclusionParams* P, __global const SemshadeSample* table,
                                 __global const uint2* depthRegion, const Receiver* x, const Rotation* rot,
                                 float radius, Tally* out) {
    const float W = (float)P->view.width, H = (float)P->view.height;
    const float halfW = 0.5f * W, halfH = 0.5f * H, kx = halfW / P->view.sx, ky = halfH / P->view.sy;
    const int pitch = (int)P->view.pitch;
    const floatL zero = (floatL)(0.0f);
    for (uint i = 0; i < P->samples; ++i) {
        const SemshadeSample s = table[i];
        /* Malley: disc radius² u0, angle φ + α via the angle sums, lift z = sqrt(1 − u0). */
        const floatL r2 = semshade_unit_l(rot->rho0 + s.u0);
        const floatL rd = sqrt(r2), h = sqrt(1.0f - r2);
        const floatL c = s.cosPhi * rot->cosA - s.sinPhi * rot->sinA;
        const floatL sn = s.sinPhi * rot->cosA + s.cosPhi * rot->sinA;
        const floatL dx = rd * c, dy = rd * sn;
        const floatL wx = x->tx * dx + x->bx * dy + x->nx * h;
        const floatL wy = x->ty * dx + x->by * dy + x->ny * h;
        const floatL wz = x->tz * dx + x->bz * dy + x->nz * h;
        const floatL dist = radius * semshade_unit_l(rot->rho2 + s.u2);
        const floatL qx = x->px + dist * wx, qy = x->py + dist * wy, qz = x->pz + dist * wz;

        /* Off-screen or behind the eye: unoccluded. Masked lanes gather pixel 0. */
        const floatL iz = P->view.orthographic ? (floatL)(1.0f) : 1.0f / qz;
        const floatL fx = SEMSHADE_SCREEN_X(halfW, kx, qx, iz, P->view.jitterX);
        const floatL fy = SEMSHADE_SCREEN_Y(halfH, ky, qy, iz, P->view.jitterY);
        const intL inside = (qz > P->view.nearZ) & (fx >= 0.0f) & (fx < W) & (fy >= 0.0f) & (fy < H);
        const intL ix = CONVERT_INTL(LANE_SEL(zero, fx, inside));
        const intL iy = CONVERT_INTL(LANE_SEL(zero, fy, inside));
        uintL bits, regions;
        semshade_gather_depth_region(depthRegion, iy * pitch + ix, &bits, &regions);
        const floatL delta = qz - AS_FLOATL(bits);
        const intL geom = inside & (delta > P->bias) & (delta < radius);

#if SEMSHADE_TWO_LEVELS
        const uintL rk = regions & 0xffffu, rk1 = regions >> 16;
        const intL visK = (geom & (rk != 0u) & (rk != x->selfK)) == 0;
        const intL visK1 = (geom & (rk1 != 0u) & (rk1 != x->selfK1)) == 0;
        out->visK += SS_MASK_F(visK);
        out->sumYK += LANE_SEL(zero, wy, visK);
        out->visK1 += SS_MASK_F(visK1);
        out->sumYK1 += LANE_SEL(zero, wy, visK1);
#else
        const uintL rk = (regions >> P->levelShift) & 0xffffu;
        const intL visK = (geom & (rk != 0u) & (rk != x->selfK)) == 0;
        out->visK += SS_MASK_F(visK);
        out->sumYK += LANE_SEL(zero, wy, visK);
#endif
    }
}

/* Visibility and directional RGB of one level from its near and far tallies. */
static inline void resolve(const SemshadeOcclusionParams* P, floatL visNear, floatL sumYNear, floatL visFar,
                           floatL* v, floatL* r, floatL* g, floatL* b) {
    const float invN = 1.0f / (float)P->samples;
    const floatL vFar = visFar * invN;
    *v = visNear * invN * vFar;
    const floatL scale = P->ambient * invN * vFar;
    *r = scale *
         (visNear * (0.5f * (P->ground[0] + P->sky[0])) + sumYNear * (0.5f * (P->sky[0] - P->ground[0])));
    *g = scale *
         (visNear * (0.5f * (P->ground[1] + P->sky[1])) + sumYNear * (0.5f * (P->sky[1] - P->ground[1])));
    *b = scale *
         (visNear * (0.5f * (P->ground[2] + P->sky[2])) + sumYNear * (0.5f * (P->sky[2] - P->ground[2])));
}

#if SEMSHADE_TWO_LEVELS
__kernel void occlusion_two_levels(
#else
__kernel void occlusion_one_level(
#endif
    const SemshadeOcclusionParams P, __global const SemshadeSample* table, const uint plane,
    __global const uint2* depthRegion, __global const uint* flags, __global const float* normal,
    __global float* occlusion) {
    const int x0 = (int)get_global_id(0) * SEMSHADE_LANES;
    const int y = (int)get_global_id(1);
    const uint o = (uint)y * P.view.pitch + (uint)x0;
    const floatL xf = (float)x0 + LANE_IOTA;
    const floatL zero = (floatL)(0.0f), one = (floatL)(1.0f);

    uintL bits, regions;
    semshade_load_depth_region(depthRegion, o, &bits, &regions);
    const uintL fl = LOAD_L(o, flags);
    Receiver x;
    x.nx = LOAD_L(o, normal);
    x.ny = LOAD_L(o + plane, normal);
    x.nz = LOAD_L(o + 2 * plane, normal);

    intL surface = (xf < (float)P.view.width) & (bits != SEMSHADE_FAR_DEPTH_BITS);
    if (y >= (int)P.view.height) surface = (intL)(0);
    const intL receives = surface & ((fl & SEMSHADE_FLAG_RECEIVES_OCCLUSION) != 0u);

    /* The unoccluded environment's expectation (see the header comment). */
    const floatL lerpA = 0.5f + x.ny * (1.0f / 3.0f);
    const floatL envR = LANE_SEL(zero, P.ambient * (P.ground[0] + (P.sky[0] - P.ground[0]) * lerpA), surface);
    const floatL envG = LANE_SEL(zero, P.ambient * (P.ground[1] + (P.sky[1] - P.ground[1]) * lerpA), surface);
    const floatL envB = LANE_SEL(zero, P.ambient * (P.ground[2] + (P.sky[2] - P.ground[2]) * lerpA), surface);

    floatL v = one, r = envR, g = envG, b = envB;
    if (P.samples > 0u && LANE_ANY(receives)) {
        const floatL u = SEMSHADE_PIXEL_U(float, xf, P.view.width, P.view.sx, P.view.jitterX);
        const float vv = SEMSHADE_PIXEL_V(float, (float)y, P.view.height, P.view.sy, P.view.jitterY);
        x.pz = AS_FLOATL(bits);
        x.px = P.view.orthographic ? u : u * x.pz;
        x.py = P.view.orthographic ? (floatL)(vv) : vv * x.pz;
        semshade_basis_l(x.nx, x.ny, x.nz, &x.tx, &x.ty, &x.tz, &x.bx, &x.by, &x.bz);
        const uintL off = (uintL)(0x10000u);
#if SEMSHADE_TWO_LEVELS
        x.selfK = P.semantic ? (regions & 0xffffu) : off;
        x.selfK1 = P.semantic ? (regions >> 16) : off;
#else
        x.selfK = P.semantic ? ((regions >> P.levelShift) & 0xffffu) : off;
#endif
        const uintL pixelHash = semshade_pixel_hash_l(AS_UINTL(CONVERT_INTL(xf)), (uintL)((uint)y));
        const Rotation rotNear = pixel_rotation(&P, pixelHash, SEMSHADE_SALT_NEAR);
        const Rotation rotFar = pixel_rotation(&P, pixelHash, SEMSHADE_SALT_FAR);

        Tally tn, tf;
        tn.visK = tn.sumYK = tf.visK = tf.sumYK = zero;
#if SEMSHADE_TWO_LEVELS
        tn.visK1 = tn.sumYK1 = tf.visK1 = tf.sumYK1 = zero;
#endif
        sample_radius(&P, table, depthRegion, &x, &rotNear, P.nearRadius, &tn);
        sample_radius(&P, table, depthRegion, &x, &rotFar, P.farRadius, &tf);

        floatL vo, ro, go, bo;
        resolve(&P, tn.visK, tn.sumYK, tf.visK, &vo, &ro, &go, &bo);
#if SEMSHADE_TWO_LEVELS
        floatL v1, r1, g1, b1;
        resolve(&P, tn.visK1, tn.sumYK1, tf.visK1, &v1, &r1, &g1, &b1);
        /* (1 − t) a + t b: exactly a at t = 0 and exactly b at t = 1. */
        const float t0 = 1.0f - P.t;
        vo = t0 * vo + P.t * v1;
        ro = t0 * ro + P.t * r1;
        go = t0 * go + P.t * g1;
        bo = t0 * bo + P.t * b1;
#endif
        const float s = P.strength;
        v = LANE_SEL(one, 1.0f - s * (1.0f - vo), receives);
        r = LANE_SEL(envR, envR + s * (ro - envR), receives);
        g = LANE_SEL(envG, envG + s * (go - envG), receives);
        b = LANE_SEL(envB, envB + s * (bo - envB), receives);
    }
    STORE_L(r, o, occlusion);
    STORE_L(g, o + plane, occlusion);
    STORE_L(b, o + 2 * plane, occlusion);
    STORE_L(v, o + 3 * plane, occlusion);
}
