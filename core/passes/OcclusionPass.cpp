// OcclusionPass: hemisphere sample table, parameters, one- or two-level launch of kernels/occlusion.cl.
#include "passes/OcclusionPass.hpp"

#include "shared/sampling.h"

#include <algorithm>
#include <cmath>

namespace semshade {

std::vector<SemshadeSample> hemisphereSamples(uint32_t count, uint32_t frameIndex, bool halton) {
    std::vector<SemshadeSample> out(count);
    const uint32_t h = halton ? 1u : 0u;
    for (uint32_t i = 0; i < count; ++i) {
        const uint32_t index = semshade_sequence_index(i, count, frameIndex);
        // φ in double, rounded once: the kernels rotate it with the angle sums.
        const double phi = 2.0 * M_PI * double(semshade_unit(semshade_sequence(index, 1, h)));
        out[i] = {semshade_sequence(index, 0, h), semshade_sequence(index, 2, h), float(std::cos(phi)),
                  float(std::sin(phi))};
    }
    return out;
}

const cl::Buffer& SampleTable::get(cl::Context& ctx, uint32_t count, uint32_t frameIndex, bool halton) {
    if (valid_ && count == count_ && frameIndex == frameIndex_ && halton == halton_) return buffer_;
    const std::vector<SemshadeSample> samples = hemisphereSamples(count, frameIndex, halton);
    ensureBuffer(ctx, buffer_, std::max<size_t>(1, count) * sizeof(SemshadeSample));
    ctx.write(buffer_, samples);
    count_ = count;
    frameIndex_ = frameIndex;
    halton_ = halton;
    valid_ = true;
    return buffer_;
}

OcclusionPass::OcclusionPass(cl::Context& ctx, std::string extraOptions)
    : ctx_(ctx), options_(std::move(extraOptions)) {}

SemshadeOcclusionParams OcclusionPass::params(const FrameInputs& in, const Settings& s) {
    SemshadeOcclusionParams P{};
    P.view = in.view;
    P.samples = uint32_t(std::max(0, s.samples));
    P.semantic = in.semantic ? 1u : 0u;
    P.levelShift = !usesTwoLevels(in) && in.semantic && in.t >= 0.5f ? 16u : 0u;
    P.rotate = s.pixelRotation ? 1u : 0u;
    P.nearRadius = s.nearRadius;
    P.farRadius = s.farRadius;
    P.bias = s.occlusionBias;
    P.strength = std::clamp(s.occlusionStrength, 0.0f, 1.0f);
    P.t = std::clamp(in.t, 0.0f, 1.0f);
    P.ambient = s.ambientIntensity;
    for (int c = 0; c < 3; ++c) {
        P.sky[c] = s.skyColor[c];
        P.ground[c] = s.groundColor[c];
    }
    return P;
}

void OcclusionPass::run(const FrameInputs& in, const Settings& settings, cl::Buffer& out) {
    const FrameSize size = in.size();
    const SemshadeOcclusionParams P = params(in, settings);
    ensureBuffer(ctx_, out, 4 * size.plane() * sizeof(float));
    const cl::Buffer& table = table_.get(ctx_, P.samples, in.frameIndex, settings.halton);

    const bool two = usesTwoLevels(in);
    const std::string options = (two ? "-DSEMSHADE_TWO_LEVELS=1" : "-DSEMSHADE_TWO_LEVELS=0") +
                                (options_.empty() ? "" : " " + options_);
    cl_kernel k = ctx_.kernel("occlusion.cl", two ? kTwoLevelKernel : kOneLevelKernel, options);
    cl::setArgs(k, P, table, in.plane(), in.regions.depthRegion, in.regions.flags, in.gbuffer.normal, out);
    const size_t lanes = size_t(ctx_.lanes());
    ctx_.launch(kName, k, {size_t(size.pitch) / lanes, size_t(size.paddedHeight)},
                {SEMSHADE_TILE / lanes, SEMSHADE_TILE}, 2);
}

} // namespace semshade
