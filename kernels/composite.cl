/* Composite (the paper's last pass): three-point lighting, only the key light shadowed, plus
 * the environment light from semantic SSDO (or SSAO's scalar visibility multiplied onto all
 * lighting), plus one bounce; exposure, tone mapping and sRGB encoding for display. When their
 * passes ran, depth cueing (toward the background colour) and then the outlines are laid over
 * in linear colour, on both the HDR composite and the tone-mapped value before its encode. */
#include "shared/composite_types.h"
#include "shared/display_encode.h"
#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"

/* Written as scalar channel arithmetic, without float3 values or branches on data beyond
 * selects: PoCL's work-group vectorizer then runs it 8-16 pixels wide (docs/ARCHITECTURE.md,
 * "Speed on PoCL"). */
static float lambert(const SemshadeLight* l, float nx, float ny, float nz) {
    return fmax(nx * l->direction[0] + ny * l->direction[1] + nz * l->direction[2], 0.0f);
}

__kernel void composite(const SemshadeCompositeParams P, __global const float* normal,
                        __global const uint* albedo, __global const uint* instanceId,
                        __global const float* occlusion, __global const float* bounce,
                        __global const float* shadow, __global const float* fog,
                        __global const float* outline, __global const float* srgbDecode,
                        __global const float* srgbEncode, __global const uchar* srgbBucket,
                        __global float* composite, __global uint* display) {
    const uint i = get_global_id(0);
    const uint plane = P.plane;
    const bool bg = instanceId[i] == SEMSHADE_BACKGROUND;
    const float nx = normal[i], ny = normal[i + plane], nz = normal[i + 2 * plane];
    const uint a8 = albedo[i];
    const float blocked = (P.inputs & SEMSHADE_HAS_SHADOW) ? shadow[i] : 0.0f;
    const float key = lambert(&P.key, nx, ny, nz) * (1.0f - P.shadowStrength * blocked);
    const float fill = lambert(&P.fill, nx, ny, nz), back = lambert(&P.back, nx, ny, nz);
    const bool occ = (P.inputs & SEMSHADE_HAS_OCCLUSION) != 0u;
    const bool ssao = P.mode == SEMSHADE_MODE_SSAO,
               directional = occ && !ssao && P.mode != SEMSHADE_MODE_FLAT;
    const float v = (occ && ssao) ? occlusion[i + 3 * plane] : 1.0f;
    /* Unoccluded environment seen by the normal: ground → sky by its up component. */
    const float up = 0.5f + 0.5f * ny;
    const bool fogged = (P.inputs & SEMSHADE_HAS_FOG) != 0u,
               outlined = (P.inputs & SEMSHADE_HAS_OUTLINE) != 0u;
    const float fogAmount = fogged ? fog[i] : 0.0f;
    const float lineCover = outlined ? outline[i + 3 * plane] : 0.0f;
#define SEMSHADE_CHANNEL(c)                                                                                  \
    {                                                                                                        \
        const float a = srgbDecode[(a8 >> (8 * c)) & 255u];                                                  \
        const float direct =                                                                                 \
            key * P.key.radiance[c] + fill * P.fill.radiance[c] + back * P.back.radiance[c];                 \
        const float env = directional ? occlusion[i + c * plane] : mix(P.ground[c], P.sky[c], up);           \
        float value = a * (direct + env) * v;                                                                \
        if (P.inputs & SEMSHADE_HAS_BOUNCE) value += a * bounce[i + c * plane];                              \
        value = bg ? P.background[c] : fmax(value, 0.0f);                                                    \
        float shown = bg ? value : tone(P.toneMapping, value * P.exposureScale);                             \
        if (fogged) {                                                                                        \
            value = mix(value, P.background[c], fogAmount);                                                  \
            shown = mix(shown, P.background[c], fogAmount);                                                  \
        }                                                                                                    \
        if (outlined) {                                                                                      \
            const float line = outline[i + c * plane];                                                       \
            value = value * (1.0f - lineCover) + line;                                                       \
            shown = shown * (1.0f - lineCover) + line;                                                       \
        }                                                                                                    \
        composite[i + c * plane] = value;                                                                    \
        packed |= encode_srgb8(srgbEncode, srgbBucket, shown) << (8 * c);                                    \
    }
    /* The background is a chosen display colour: not exposed or tone mapped. */
    uint packed = 0xff000000u;
    SEMSHADE_CHANNEL(0)
    SEMSHADE_CHANNEL(1)
    SEMSHADE_CHANNEL(2)
#undef SEMSHADE_CHANNEL
    display[i] = packed;
}
