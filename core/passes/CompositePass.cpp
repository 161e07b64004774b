// CompositePass: lights, sRGB tables and the launch of kernels/composite.cl.
#include "passes/CompositePass.hpp"

#include "io/Srgb.hpp"
#include "shared/composite_types.h"
#include "shared/resolve_types.h"

#include <cmath>
#include <stdexcept>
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

double blackmanHarris(double offset, double width) {
    const double half = 0.5 * width;
    if (!(std::abs(offset) < half)) return 0.0;
    // The four-term window over [0, 1], centred on the filter: t = 1/2 at offset 0.
    const double t = 0.5 + offset / width, tau = 2.0 * M_PI * t;
    return 0.35875 - 0.48829 * std::cos(tau) + 0.14128 * std::cos(2.0 * tau) - 0.01168 * std::cos(3.0 * tau);
}

std::array<float, 3> resolveFilterWeights(double jitter) {
    std::array<float, 3> w{};
    for (int d = -1; d <= 1; ++d)
        w[size_t(d + 1)] = float(blackmanHarris(double(d) + jitter, SEMSHADE_RESOLVE_FILTER_WIDTH));
    return w;
}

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

SemshadeResolveParams CompositePass::resolveParams(const FrameSize& size, const Settings& s) const {
    SemshadeResolveParams P{};
    for (int c = 0; c < 3; ++c)
        P.background[c] = s.backgroundColor[c];
    P.exposureScale = std::exp2(s.exposure);
    P.toneMapping = uint32_t(s.toneMapping);
    P.width = uint32_t(size.width);
    P.height = uint32_t(size.height);
    P.pitch = uint32_t(size.pitch);
    P.plane = uint32_t(size.plane());
    return P;
}

void CompositePass::resolve(const FrameSize& size, const Settings& s, const ResolveFrame& frame,
                            const cl::Buffer& composite, const cl::Buffer& instanceId, cl::Buffer& sum,
                            cl::Buffer& outComposite, cl::Buffer& display) {
    SemshadeResolveParams P = resolveParams(size, s);
    const std::array<float, 3> wx = resolveFilterWeights(frame.jitterX),
                               wy = resolveFilterWeights(frame.jitterY);
    for (int k = 0; k < 3; ++k) {
        P.filterX[k] = wx[size_t(k)];
        P.filterY[k] = wy[size_t(k)];
    }
    P.first = frame.frameIndex == 0 ? 1u : 0u;
    P.welfordScale = 1.0f / float(frame.frameIndex + 1);
    ensureBuffer(ctx_, sum, SEMSHADE_RESOLVE_PLANES * size.plane() * 4);
    ensureBuffer(ctx_, outComposite, 3 * size.plane() * 4);
    ensureBuffer(ctx_, display, size.plane() * 4);
    cl_kernel k = ctx_.kernel("resolve.cl", "resolve");
    // Without an outline pass the kernel reads no line; any buffer stands in for the argument.
    const cl::Buffer& outline = frame.outline ? *frame.outline : composite;
    const cl_uint hasOutline = frame.outline ? 1u : 0u;
    cl::setArgs(k, P, composite, instanceId, outline, hasOutline, sum, srgbEncode_, srgbBucket_, outComposite,
                display);
    ctx_.launch(kResolveName, k, {size.plane(), 1}, {64, 1}, 1);
}

void CompositePass::displayLinear(const FrameSize& size, const Settings& s, const cl::Buffer* composite,
                                  const cl::Buffer* instanceId, const cl::Buffer* sum,
                                  const cl::Buffer* outline, cl::Buffer& out) {
    const SemshadeResolveParams P = resolveParams(size, s);
    ensureBuffer(ctx_, out, 4 * size.plane() * 4);
    cl_kernel k;
    if (sum) {
        k = ctx_.kernel("resolve.cl", "display_linear_resolved");
        cl::setArgs(k, P, *sum, out);
    } else {
        if (!composite || !instanceId) throw std::logic_error("displayLinear: no composite");
        k = ctx_.kernel("resolve.cl", "display_linear_frame");
        const cl_uint hasOutline = outline ? 1u : 0u;
        cl::setArgs(k, P, *composite, *instanceId, outline ? *outline : *composite, hasOutline, out);
    }
    ctx_.launch(kDisplayLinearName, k, {size.plane(), 1}, {64, 1}, 1);
}

} // namespace semshade
