/* One indirect bounce in screen space (Ritschel et al. 2009 §3.2), with the semantic rules.
 *
 * Per receiving pixel x (normal n): M cosine-distributed directions ω (sampling.h, rotated per
 * pixel like the occlusion samples). Along each, S fixed steps of h = R / S: step point
 * q_k = x + k h ω is projected and depthRegion read there (one 8-byte gather). The FIRST step
 * whose depth-buffer surface is in front of it, bias < q_k.z − d < bias + h (a surface is
 * assumed one step thick), ends the search; that pixel is the sender. It contributes
 *
 *     albedo_s (sRGB → linear) · E_s · F,    E_s = Σ_{key, fill, back} colour · max(0, n_s · l)
 *     F = A_s cosθ_s cosθ_r / (π d² + A_s),  A_s = π R² / M
 *
 * (albedo_s decoded through the host's 256-entry table; E_s: unshadowed Lambert, in the composite's units, no
 * 1/π), if it may: its region is not 0 (it casts occlusion) and, with the region test, differs from the
 * receiver's at the level; levels k and k+1 are blended by weighting the contribution (1 − t) ok_k + t ok_k1,
 * which costs nothing since the geometric search is shared. A rejected sender still ends the search: the
 * direction is blocked, just not lit. F is evaluated as (A_s / (π d² + A_s)) · (cosθ_s cosθ_r), with the
 * cosines from the unnormalised offset v (n·v)(−n_s·v)/|v|²: both factors stay in [0, 1] and finite as d → 0.
 * The sum over the M directions (not the mean: A_s already splits the disc of radius R among them) times
 * bounceStrength is written as 3 planes of linear RGB; the composite multiplies by the receiver's albedo.
 * Background, padding and pixels that do not receive occlusion get 0. */
#include "shared/lanes.h"
#include "shared/occlusion_types.h"
#include "shared/sampling.h"

SEMSHADE_DEFINE_HASHES(uintL, _l)

/* Linear albedo channel from the host's decode table (pow per channel was most of the pass
 * where many directions find a sender). */
static inline floatL channel(__global const float* srgbDecode, uintL rgba, uint shift) {
    return semshade_gather_float(srgbDecode, AS_INTL((rgba >> shift) & 0xffu));
}

__kernel void bounce(const SemshadeBounceParams P, __global const SemshadeSample* table, const uint plane,
                     __global const uint2* depthRegion, __global const uint* flags,
                     __global const float* normal, __global const uint* albedo,
                     __global const float* srgbDecode, __global float* bounceOut) {
    const int x0 = (int)get_global_id(0) * SEMSHADE_LANES;
    const int y = (int)get_global_id(1);
    const uint o = (uint)y * P.view.pitch + (uint)x0;
    const floatL xf = (float)x0 + LANE_IOTA;
    const floatL zero = (floatL)(0.0f);
    const float W = (float)P.view.width, H = (float)P.view.height;

    uintL bits, regions;
    semshade_load_depth_region(depthRegion, o, &bits, &regions);
    const uintL fl = LOAD_L(o, flags);
    intL receives =
        (xf < W) & (bits != SEMSHADE_FAR_DEPTH_BITS) & ((fl & SEMSHADE_FLAG_RECEIVES_OCCLUSION) != 0u);
    if (y >= (int)P.view.height) receives = (intL)(0);

    floatL accR = zero, accG = zero, accB = zero;
    if (P.samples > 0u && P.steps > 0u && LANE_ANY(receives)) {
        const floatL nx = LOAD_L(o, normal), ny = LOAD_L(o + plane, normal),
                     nz = LOAD_L(o + 2 * plane, normal);
        floatL tx, ty, tz, bx, by, bz;
        semshade_basis_l(nx, ny, nz, &tx, &ty, &tz, &bx, &by, &bz);
        const floatL u = SEMSHADE_PIXEL_U(float, xf, W, P.view.sx, P.view.jitterX);
        const float vv = SEMSHADE_PIXEL_V(float, (float)y, H, P.view.sy, P.view.jitterY);
        const floatL pz = AS_FLOATL(bits);
        const floatL px = P.view.orthographic ? u : u * pz;
        const floatL py = P.view.orthographic ? (floatL)(vv) : vv * pz;
        const uintL off = (uintL)(0x10000u);
        const uintL selfK = P.semantic ? (regions & 0xffffu) : off;
        const uintL selfK1 = P.semantic ? (regions >> 16) : off;

        uintL rho0 = (uintL)(0u);
        floatL cosA = (floatL)(1.0f), sinA = zero;
        if (P.rotate) {
            const uintL ph = semshade_pixel_hash_l(AS_UINTL(CONVERT_INTL(xf)), (uintL)((uint)y));
            const uintL salt = (uintL)(SEMSHADE_SALT_BOUNCE);
            rho0 = semshade_rotation_l(ph, salt, (uintL)(0u));
            const floatL a = SEMSHADE_TWO_PI_F * semshade_unit_l(semshade_rotation_l(ph, salt, (uintL)(1u)));
            cosA = cos(a);
            sinA = sin(a);
        }
        const float halfW = 0.5f * W, halfH = 0.5f * H, kx = halfW / P.view.sx, ky = halfH / P.view.sy;
        const int pitch = (int)P.view.pitch;

        for (uint m = 0; m < P.samples; ++m) {
            const SemshadeSample s = table[m];
            const floatL r2 = semshade_unit_l(rho0 + s.u0);
            const floatL rd = sqrt(r2), h = sqrt(1.0f - r2);
            const floatL dx = rd * (s.cosPhi * cosA - s.sinPhi * sinA);
            const floatL dy = rd * (s.sinPhi * cosA + s.cosPhi * sinA);
            const floatL wx = tx * dx + bx * dy + nx * h;
            const floatL wy = ty * dx + by * dy + ny * h;
            const floatL wz = tz * dx + bz * dy + nz * h;

            /* March until every receiving lane has met a surface. */
            intL found = (intL)(0);
            intL hitX = (intL)(0), hitY = (intL)(0);
            uintL hitBits = (uintL)(0u), hitRegions = (uintL)(0u);
            for (uint k = 1; k <= P.steps; ++k) {
                const float dist = (float)k * P.stepLength;
                const floatL qx = px + dist * wx, qy = py + dist * wy, qz = pz + dist * wz;
                const floatL iz = P.view.orthographic ? (floatL)(1.0f) : 1.0f / qz;
                const floatL fx = SEMSHADE_SCREEN_X(halfW, kx, qx, iz, P.view.jitterX);
                const floatL fy = SEMSHADE_SCREEN_Y(halfH, ky, qy, iz, P.view.jitterY);
                const intL inside = (qz > P.view.nearZ) & (fx >= 0.0f) & (fx < W) & (fy >= 0.0f) & (fy < H);
                const intL ix = CONVERT_INTL(LANE_SEL(zero, fx, inside));
                const intL iy = CONVERT_INTL(LANE_SEL(zero, fy, inside));
                uintL b, r;
                semshade_gather_depth_region(depthRegion, iy * pitch + ix, &b, &r);
                const floatL delta = qz - AS_FLOATL(b);
                const intL hit = (found == 0) & inside & (delta > P.bias) & (delta < P.bias + P.thickness);
                hitX = LANE_SEL(hitX, ix, hit);
                hitY = LANE_SEL(hitY, iy, hit);
                hitBits = LANE_SEL(hitBits, b, hit);
                hitRegions = LANE_SEL(hitRegions, r, hit);
                found |= hit;
                if (LANE_ALL(found | (receives == 0))) break;
            }

            const uintL rk = hitRegions & 0xffffu, rk1 = hitRegions >> 16;
            const intL okK = receives & found & (rk != 0u) & (rk != selfK);
            const intL okK1 = receives & found & (rk1 != 0u) & (rk1 != selfK1);
            const floatL w = (1.0f - P.t) * SS_MASK_F(okK) + P.t * SS_MASK_F(okK1);
            if (!LANE_ANY(w > 0.0f)) continue;

            /* The sender: position rebuilt from depth at its pixel centre, normal, albedo. */
            const intL hidx = hitY * pitch + hitX;
            const floatL snx = semshade_gather_float(normal, hidx);
            const floatL sny = semshade_gather_float(normal + plane, hidx);
            const floatL snz = semshade_gather_float(normal + 2 * plane, hidx);
            const uintL rgba = semshade_gather_uint(albedo, hidx);
            const floatL sd = AS_FLOATL(hitBits);
            const floatL su = SEMSHADE_PIXEL_U(float, SS_CONVERT_FLOATL(hitX), W, P.view.sx, P.view.jitterX);
            const floatL sv = SEMSHADE_PIXEL_V(float, SS_CONVERT_FLOATL(hitY), H, P.view.sy, P.view.jitterY);
            const floatL vx = (P.view.orthographic ? su : su * sd) - px;
            const floatL vy = (P.view.orthographic ? sv : sv * sd) - py;
            const floatL vz = sd - pz;
            const floatL dd = vx * vx + vy * vy + vz * vz;
            const floatL cr = fmax(nx * vx + ny * vy + nz * vz, 0.0f);
            const floatL cs = fmax(-(snx * vx + sny * vy + snz * vz), 0.0f);
            const floatL ff = P.area / fmax(M_PI_F * dd + P.area, 1e-30f) * (cr * cs / fmax(dd, 1e-30f));

            floatL eR = zero, eG = zero, eB = zero;
            for (int l = 0; l < 3; ++l) {
                const floatL c =
                    fmax(snx * P.lightDir[l][0] + sny * P.lightDir[l][1] + snz * P.lightDir[l][2], 0.0f);
                eR += c * P.lightColor[l][0];
                eG += c * P.lightColor[l][1];
                eB += c * P.lightColor[l][2];
            }
            /* Select, not multiply by 0: lanes without a sender may hold anything. */
            const intL ok = w > 0.0f;
            const floatL k = w * ff;
            accR += LANE_SEL(zero, k * channel(srgbDecode, rgba, 0) * eR, ok);
            accG += LANE_SEL(zero, k * channel(srgbDecode, rgba, 8) * eG, ok);
            accB += LANE_SEL(zero, k * channel(srgbDecode, rgba, 16) * eB, ok);
        }
    }
    STORE_L(P.strength * accR, o, bounceOut);
    STORE_L(P.strength * accG, o + plane, bounceOut);
    STORE_L(P.strength * accB, o + 2 * plane, bounceOut);
}
