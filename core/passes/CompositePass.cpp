// CompositePass: lights, sRGB tables and the launch of kernels/composite.cl.
#include "passes/CompositePass.hpp"

#include "io/Srgb.hpp"
#include "shared/composite_types.h"

#include <cmath>
#include <vector>

namespace semshade {
namespace {

SemshadeLight toLight(const LightSettings& l) {
    SemshadeLight out{};
    const Vec3f d = l.unitDirection();
    for (int c = 0; c < 3; ++c) {
        out.direction[c] = d[c];
        out.radiance[c] = l.color[c] * l.intensity;
    }
    return out;
}

} // namespace

CompositePass::CompositePass(cl::Context& ctx) : ctx_(ctx) {
    const std::vector<float> decode = srgbDecodeTable();
    std::vector<float> encode(255);
    // Linear value of the sRGB midpoint between codes k and k+1: exact round-to-nearest in
    // the encoded domain.
    for (int k = 0; k < 255; ++k)
        encode[k] = float(io::srgbToLinear((k + 0.5) / 255.0));
    // Code at the lower edge of each √x bucket (see kernels/composite.cl).
    std::vector<uint8_t> bucket(4096);
    for (int b = 0; b < 4096; ++b) {
        const float x = float(b) / 4095.0f * (float(b) / 4095.0f);
        int code = 0;
        while (code < 255 && x > encode[code])
            ++code;
        bucket[b] = uint8_t(code);
    }
    srgbBucket_ = ctx.createBuffer(bucket.size(), CL_MEM_READ_ONLY);
    ctx.write(srgbBucket_, bucket);
    srgbDecode_ = ctx.createBuffer(decode.size() * 4, CL_MEM_READ_ONLY);
    srgbEncode_ = ctx.createBuffer(encode.size() * 4, CL_MEM_READ_ONLY);
    ctx.write(srgbDecode_, decode);
    ctx.write(srgbEncode_, encode);
}

void CompositePass::run(const GBuffer& g, const Settings& s, const CompositeInputs& in, cl::Buffer& composite,
                        cl::Buffer& display) {
    SemshadeCompositeParams P{};
    P.key = toLight(s.key);
    P.fill = toLight(s.fill);
    P.back = toLight(s.back);
    for (int c = 0; c < 3; ++c) {
        P.sky[c] = s.skyColor[c] * s.ambientIntensity;
        P.ground[c] = s.groundColor[c] * s.ambientIntensity;
        P.background[c] = s.backgroundColor[c];
    }
    P.exposureScale = std::exp2(s.exposure);
    P.shadowStrength = s.shadowStrength;
    P.mode = uint32_t(s.mode);
    P.toneMapping = uint32_t(s.toneMapping);
    P.inputs = (in.occlusion ? SEMSHADE_HAS_OCCLUSION : 0u) | (in.bounce ? SEMSHADE_HAS_BOUNCE : 0u) |
               (in.shadow ? SEMSHADE_HAS_SHADOW : 0u) | (in.fog ? SEMSHADE_HAS_FOG : 0u) |
               (in.outline ? SEMSHADE_HAS_OUTLINE : 0u);
    P.plane = uint32_t(g.size.plane());
    if (!dummy_.get()) dummy_ = ctx_.createBuffer(16);
    ensureBuffer(ctx_, composite, 3 * g.size.plane() * 4);
    ensureBuffer(ctx_, display, g.size.plane() * 4);
    cl_kernel k = ctx_.kernel("composite.cl", "composite");
    cl::setArgs(k, P, g.normal, g.albedo, g.instanceId, in.occlusion ? *in.occlusion : dummy_,
                in.bounce ? *in.bounce : dummy_, in.shadow ? *in.shadow : dummy_, in.fog ? *in.fog : dummy_,
                in.outline ? *in.outline : dummy_, srgbDecode_, srgbEncode_, srgbBucket_, composite, display);
    ctx_.launch(kName, k, {g.size.plane(), 1}, {64, 1}, 1);
}

} // namespace semshade
