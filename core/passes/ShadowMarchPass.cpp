// ShadowMarchPass: parameters and the launch of kernels/shadow_march.cl.
#include "passes/ShadowMarchPass.hpp"

#include "shared/gbuffer_types.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace semshade {

SemshadeShadowParams ShadowMarchPass::params(const FrameInputs& in, const Settings& s) {
    SemshadeShadowParams P{};
    P.view = in.view;
    // A zero (or non-finite) direction has no light to block: every step stays at its start.
    const Vec3f d = s.key.unitDirection();
    for (int c = 0; c < 3; ++c)
        P.light[c] = d[c];
    P.steps = uint32_t(std::max(s.shadowSteps, 1));
    P.stepLength = std::max(s.shadowMaxDistance, 0.0f) / float(P.steps);
    P.thickness = std::max(s.shadowThickness, 0.0f);
    // One pixel spans 2·sy/height view units at depth 1 (perspective) or everywhere (ortho).
    const float pixel = in.view.height > 0 ? 2.0f * in.view.sy / float(in.view.height) : 0.0f;
    P.footprint0 = in.view.orthographic ? pixel : 0.0f;
    P.footprintPerZ = in.view.orthographic ? 0.0f : pixel;
    P.biasPixels = kBiasPixels;
    P.offsetPixels = kOffsetPixels;
    P.plane = in.plane();
    P.seed = in.frameIndex;
    if (!in.semantic) {
        P.mode = SEMSHADE_SHADOW_PLAIN;
    } else if (in.twoLevels) {
        P.mode = SEMSHADE_SHADOW_TWO_LEVELS;
        P.t = std::clamp(in.t, 0.0f, 1.0f);
    } else {
        P.mode = SEMSHADE_SHADOW_ONE_LEVEL;
    }
    return P;
}

void ShadowMarchPass::run(const FrameInputs& in, const Settings& s, cl::Buffer& shadow) {
    const FrameSize size = in.size();
    const size_t bytes = size.plane() * sizeof(float);
    if (!shadow.get() || shadow.bytes < bytes) shadow = ctx_.createBuffer(bytes);
    if (bytes == 0) return; // empty frame: a 0-sized NDRange is invalid
    const SemshadeShadowParams P = params(in, s);
    // One level evaluated: t ≥ 1 means level k+1 only (FrameInputs::t), so pass its regions
    // as the kernel's regionK.
    const bool next = P.mode == SEMSHADE_SHADOW_ONE_LEVEL && in.t >= 1.0f;
    const cl::Buffer& regionK = next ? in.regions.regionK1 : in.regions.regionK;
    cl_kernel k = ctx_.kernel("shadow_march.cl", "shadow_march");
    const GBuffer& g = in.gbuffer;
    cl::setArgs(k, P, g.position, g.normal, g.depth, in.regions.flags, regionK, in.regions.regionK1, shadow);
    const size_t lanes = size_t(ctx_.lanes());
    ctx_.launch(kName, k, {size_t(size.pitch) / lanes, size_t(size.paddedHeight)},
                {SEMSHADE_TILE / lanes, SEMSHADE_TILE}, 2);
}

} // namespace semshade
