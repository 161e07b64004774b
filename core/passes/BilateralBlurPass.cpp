// BilateralBlurPass: parameters and the horizontal + vertical launches of kernels/bilateral_blur.cl.
#include "passes/BilateralBlurPass.hpp"

#include "shared/gbuffer_types.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace semshade {
namespace {

/// Grows `b` to at least `bytes`: callers may share one larger scratch buffer between blurs of
/// different plane counts, so an exact-size rule would reallocate every frame.
void ensureAtLeast(cl::Context& ctx, cl::Buffer& b, size_t bytes) {
    if (b.get() && b.bytes >= bytes) return;
    b = ctx.createBuffer(bytes);
}

} // namespace

SemshadeBlurParams BilateralBlurPass::params(const FrameInputs& in, const BlurOptions& o) {
    const FrameSize s = in.size();
    SemshadeBlurParams P{};
    P.width = uint32_t(s.width);
    P.height = uint32_t(s.height);
    P.pitch = uint32_t(s.pitch);
    P.plane = in.plane();
    P.radius = std::max(o.radius, 0);
    const double log2e = 1.4426950408889634;
    const double sigmaS = std::max(0.5 * P.radius, 0.5);
    P.spatialLog2 = float(-log2e / (2.0 * sigmaS * sigmaS));
    // A vanishing σ_rel would make the weight 0·∞ at Δz = 0; 1e-6 is far below any depth step.
    const double sigmaZ = std::max(double(o.depthSigma), 1e-6);
    P.depthLog2 = float(-log2e / (sigmaZ * sigmaZ));
    P.normalPower = std::max(o.normalPower, 0.0f);
    const bool integral = P.normalPower == std::floor(P.normalPower) && P.normalPower >= 1.0f &&
                          P.normalPower <= float(SEMSHADE_BLUR_MAX_INT_POWER);
    P.normalPowerInt = integral ? int32_t(P.normalPower) : -1;
    return P;
}

void BilateralBlurPass::run(const std::string& passName, const FrameInputs& in, const cl::Buffer& src,
                            int planes, const BlurOptions& options, cl::Buffer& tmp, cl::Buffer& dst) {
    if (planes < 1 || planes > SEMSHADE_BLUR_MAX_PLANES)
        throw std::invalid_argument("BilateralBlurPass: planes must be 1.." +
                                    std::to_string(SEMSHADE_BLUR_MAX_PLANES) + ", got " +
                                    std::to_string(planes));
    if (options.radius < 0)
        throw std::invalid_argument("BilateralBlurPass: negative radius " + std::to_string(options.radius));
    const FrameSize s = in.size();
    const size_t bytes = size_t(planes) * s.plane() * sizeof(float);
    if (src.bytes < bytes) throw std::invalid_argument("BilateralBlurPass: source buffer too small");
    if (bytes == 0) return; // empty frame: nothing to launch (a 0-sized NDRange is invalid)
    const bool inPlace = dst.get() && dst.get() == src.get();
    if (options.radius == 0) {
        // The pass graph culls radius 0; called anyway, it is the identity.
        if (inPlace) return;
        ensureAtLeast(ctx_, dst, bytes);
        SEMSHADE_CL(
            clEnqueueCopyBuffer(ctx_.queue(), src.get(), dst.get(), 0, 0, bytes, 0, nullptr, nullptr));
        return;
    }
    // Checked before any allocation: growing an aliased tmp would replace src or dst itself.
    if (&tmp == &src || &tmp == &dst || (tmp.get() && (tmp.get() == src.get() || tmp.get() == dst.get())))
        throw std::invalid_argument("BilateralBlurPass: tmp must differ from src and dst");
    ensureAtLeast(ctx_, tmp, bytes);
    if (!inPlace) ensureAtLeast(ctx_, dst, bytes);

    const SemshadeBlurParams P = params(in, options);
    const std::string defs = "-DSEMSHADE_BLUR_PLANES=" + std::to_string(planes);
    const size_t lanes = size_t(ctx_.lanes());
    // One work-item per `lanes` pixels of a row; groups of one tile (16×16 pixels).
    const std::array<size_t, 2> global{size_t(s.pitch) / lanes, size_t(s.paddedHeight)};
    const std::array<size_t, 2> local{SEMSHADE_TILE / lanes, SEMSHADE_TILE};
    cl_kernel h = ctx_.kernel("bilateral_blur.cl", "blur_horizontal", defs);
    cl::setArgs(h, P, in.gbuffer.depth, in.gbuffer.normal, src, tmp);
    ctx_.launch(passName, h, global, local, 2);
    cl_kernel v = ctx_.kernel("bilateral_blur.cl", "blur_vertical", defs);
    cl::setArgs(v, P, in.gbuffer.depth, in.gbuffer.normal, tmp, dst);
    ctx_.launch(passName, v, global, local, 2);
}

} // namespace semshade
