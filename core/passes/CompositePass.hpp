// CompositePass (kernels/composite.cl): three-point lighting + environment (SSDO directional
// light, or SSAO visibility) + bounce → linear HDR composite and the 8-bit display image.
#pragma once

#include "passes/FrameInputs.hpp"
#include "preset/Settings.hpp"
#include "shared/resolve_types.h"

#include <array>

namespace semshade {

struct CompositeInputs {
    const cl::Buffer* occlusion = nullptr; ///< 4 planes, or nullptr when culled
    const cl::Buffer* bounce = nullptr;    ///< 3 planes, or nullptr
    const cl::Buffer* shadow = nullptr;    ///< 1 plane, or nullptr
    const cl::Buffer* fog = nullptr;       ///< 1 plane (fog amount), or nullptr when fog is off
    const cl::Buffer* outline = nullptr;   ///< 4 planes (premultiplied RGB, coverage), or nullptr
};

/// The Blackman–Harris window of total width `width` pixels at `offset` pixels from its
/// centre (1 there, 0 at and beyond ±width/2): the antialiasing resolve's reconstruction filter.
double blackmanHarris(double offset, double width);

/// Resolve filter factors of the samples of neighbours −1, 0, +1 along one axis when the
/// frame's pixel grid is jittered by `jitter` pixels: blackmanHarris(d + jitter, 3).
std::array<float, 3> resolveFilterWeights(double jitter);

/// One jittered frame of an antialiased estimate (kernels/resolve.cl).
struct ResolveFrame {
    double jitterX = 0.0, jitterY = 0.0; ///< pixels, the frame's Camera::pixelJitterX/Y
    uint32_t frameIndex = 0;             ///< 0 starts the sums
    const cl::Buffer* outline =
        nullptr; ///< the outline pass's 4 planes when it ran (lines over the background)
};

class CompositePass {
  public:
    static constexpr const char* kName = "composite";
    static constexpr const char* kResolveName = "resolve";
    static constexpr const char* kDisplayLinearName = "display-linear";
    explicit CompositePass(cl::Context& ctx);

    void run(const GBuffer& gbuffer, const Settings& s, const CompositeInputs& in, cl::Buffer& composite,
             cl::Buffer& display);

    /// Folds this frame's composite (3 planes, of the jittered frame) into `sum`
    /// (SEMSHADE_RESOLVE_PLANES planes, persistent) and writes the filtered estimate so far as
    /// `outComposite` (linear HDR) and `display` (packed sRGB8), like run() does for one frame.
    void resolve(const FrameSize& size, const Settings& s, const ResolveFrame& frame,
                 const cl::Buffer& composite, const cl::Buffer& instanceId, cl::Buffer& sum,
                 cl::Buffer& outComposite, cl::Buffer& display);

    /// The display image in float before its sRGB encode, with coverage alpha (4 planes,
    /// kernels/resolve.cl): from this frame's `composite` and `instanceId`, or, when `sum` is
    /// given, from an antialiased estimate's sums (then composite and instanceId are unused).
    /// `outline` (the outline pass's planes, or null) gives background pixels under a line their
    /// coverage.
    void displayLinear(const FrameSize& size, const Settings& s, const cl::Buffer* composite,
                       const cl::Buffer* instanceId, const cl::Buffer* sum, const cl::Buffer* outline,
                       cl::Buffer& out);

  private:
    SemshadeResolveParams resolveParams(const FrameSize& size, const Settings& s) const;
    cl::Context& ctx_;
    cl::Buffer dummy_;
    cl::Buffer srgbDecode_, srgbEncode_, srgbBucket_; ///< tables, see kernels/composite.cl
};

} // namespace semshade
