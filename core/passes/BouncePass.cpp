// BouncePass: parameters, sample table and launch of kernels/bounce.cl.
#include "passes/BouncePass.hpp"

#include <algorithm>
#include <cmath>

namespace semshade {

BouncePass::BouncePass(cl::Context& ctx, std::string extraOptions)
    : ctx_(ctx), options_(std::move(extraOptions)) {
    const std::vector<float> decode = srgbDecodeTable();
    srgbDecode_ = ctx.createBuffer(decode.size() * sizeof(float), CL_MEM_READ_ONLY);
    ctx.write(srgbDecode_, decode);
}

SemshadeBounceParams BouncePass::params(const FrameInputs& in, const Settings& s) {
    SemshadeBounceParams P{};
    P.view = in.view;
    P.samples = uint32_t(std::max(0, s.bounceSamples));
    P.steps = uint32_t(std::max(0, s.bounceSteps));
    P.semantic = in.semantic ? 1u : 0u;
    P.rotate = s.pixelRotation ? 1u : 0u;
    const double radius = std::max(0.0f, s.bounceRadius);
    P.stepLength = P.steps > 0 ? float(radius / P.steps) : 0.0f;
    P.thickness = P.stepLength;
    P.bias = s.occlusionBias;
    P.area = P.samples > 0 ? float(M_PI * radius * radius / P.samples) : 0.0f;
    P.strength = std::max(0.0f, s.bounceStrength);
    // One region set (twoLevels false) means t is 0 or 1: pick that level exactly.
    P.t = in.twoLevels ? std::clamp(in.t, 0.0f, 1.0f) : (in.t >= 0.5f ? 1.0f : 0.0f);
    const LightSettings* lights[3] = {&s.key, &s.fill, &s.back};
    for (int l = 0; l < 3; ++l) {
        const Vec3f d = lights[l]->unitDirection();
        for (int c = 0; c < 3; ++c) {
            P.lightDir[l][c] = d[c];
            P.lightColor[l][c] = lights[l]->color[c] * lights[l]->intensity;
        }
    }
    return P;
}

void BouncePass::run(const FrameInputs& in, const Settings& settings, cl::Buffer& out) {
    const FrameSize size = in.size();
    const SemshadeBounceParams P = params(in, settings);
    ensureBuffer(ctx_, out, 3 * size.plane() * sizeof(float));
    const cl::Buffer& table = table_.get(ctx_, P.samples, in.frameIndex, settings.halton);
    cl_kernel k = ctx_.kernel("bounce.cl", kKernel, options_);
    cl::setArgs(k, P, table, in.plane(), in.regions.depthRegion, in.regions.flags, in.gbuffer.normal,
                in.gbuffer.albedo, srgbDecode_, out);
    const size_t lanes = size_t(ctx_.lanes());
    ctx_.launch(kName, k, {size_t(size.pitch) / lanes, size_t(size.paddedHeight)},
                {SEMSHADE_TILE / lanes, SEMSHADE_TILE}, 2);
}

} // namespace semshade
