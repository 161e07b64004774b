/* Composite (the paper's last pass): three-point lighting, only the key light shadowed, plus
 * the environment light from semantic SSDO (or SSAO's scalar visibility multiplied onto all
 * lighting), plus one bounce; exposure, tone mapping and sRGB encoding for display. */
#include "shared/composite_types.h"
#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"

/* sRGB conversions through tables the host computes in double (pow per channel dominated
 * this kernel on PoCL): decode[256] maps a code to linear; encode[k] (k = 0..254) is the
 * linear value halfway between codes k and k+1, so the code of x is the number of entries
 * below it — a branchless 8-step binary search that rounds exactly. */
static uint encode_srgb8(__global const float* encode, float x) {
    uint code = 0;
    for (uint step = 128; step > 0; step >>= 1)
        if (code + step - 1 < 255u && x > encode[code + step - 1]) code += step;
    return code;
}
static uint pack_display(__global const float* encode, float3 c) {
    return encode_srgb8(encode, c.x) | encode_srgb8(encode, c.y) << 8 | encode_srgb8(encode, c.z) << 16 | 0xff000000u;
}
static float3 lambert(const SemshadeLight* l, float3 n) {
    const float3 d = (float3)(l->direction[0], l->direction[1], l->direction[2]);
    return fmax(dot(n, d), 0.0f) * (float3)(l->radiance[0], l->radiance[1], l->radiance[2]);
}
static float tone(uint op, float x) {
    if (op == SEMSHADE_TONE_ACES) return semshade_tone_aces(x);
    if (op == SEMSHADE_TONE_REINHARD) return x / (1.0f + x);
    return clamp(x, 0.0f, 1.0f);
}

__kernel void composite(const SemshadeCompositeParams P, __global const float* normal,
                        __global const uint* albedo, __global const uint* instanceId,
                        __global const float* occlusion, __global const float* bounce,
                        __global const float* shadow, __global const float* srgbDecode,
                        __global const float* srgbEncode, __global float* composite, __global uint* display) {
    const uint i = get_global_id(0);
    const uint plane = P.plane;
    float3 c;
    if (instanceId[i] == SEMSHADE_BACKGROUND) {
        c = (float3)(P.background[0], P.background[1], P.background[2]);
        composite[i] = c.x;
        composite[i + plane] = c.y;
        composite[i + 2 * plane] = c.z;
        /* The background is a chosen display colour: not exposed or tone mapped. */
        display[i] = pack_display(srgbEncode, c);
        return;
    }
    const float3 n = (float3)(normal[i], normal[i + plane], normal[i + 2 * plane]);
    const uint a8 = albedo[i];
    const float3 a = (float3)(srgbDecode[a8 & 255u], srgbDecode[a8 >> 8 & 255u], srgbDecode[a8 >> 16 & 255u]);
    const float blocked = (P.inputs & SEMSHADE_HAS_SHADOW) ? shadow[i] : 0.0f;
    const float3 direct = lambert(&P.key, n) * (1.0f - P.shadowStrength * blocked) + lambert(&P.fill, n) +
                          lambert(&P.back, n);
    /* Unoccluded environment seen by the normal: ground → sky by its up component. */
    const float3 sky = (float3)(P.sky[0], P.sky[1], P.sky[2]), ground = (float3)(P.ground[0], P.ground[1], P.ground[2]);
    const float3 env = mix(ground, sky, 0.5f + 0.5f * n.y);
    const bool occ = (P.inputs & SEMSHADE_HAS_OCCLUSION) != 0u;
    if (P.mode == SEMSHADE_MODE_SSAO) {
        const float v = occ ? occlusion[i + 3 * plane] : 1.0f;
        c = a * (direct + env) * v;
    } else if (P.mode == SEMSHADE_MODE_FLAT || !occ) {
        c = a * (direct + env);
    } else {
        const float3 dirEnv = (float3)(occlusion[i], occlusion[i + plane], occlusion[i + 2 * plane]);
        c = a * (direct + dirEnv);
    }
    if (P.inputs & SEMSHADE_HAS_BOUNCE) c += a * (float3)(bounce[i], bounce[i + plane], bounce[i + 2 * plane]);
    c = fmax(c, 0.0f);
    composite[i] = c.x;
    composite[i + plane] = c.y;
    composite[i + 2 * plane] = c.z;
    const float3 e = c * P.exposureScale;
    display[i] = pack_display(srgbEncode, (float3)(tone(P.toneMapping, e.x), tone(P.toneMapping, e.y),
                                                   tone(P.toneMapping, e.z)));
}
