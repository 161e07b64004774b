// BilateralBlurPass (kernels/bilateral_blur.cl): separable, depth- and normal-guided blur of a
// planar float buffer — the paper's [PvV05] smoothing of occlusion ⊗6, bounce ⊗7 and shadow ⊗9.
// One horizontal and one vertical launch; weights in kernels/shared/blur_types.h.
#pragma once

#include "passes/FrameInputs.hpp"
#include "shared/blur_types.h"

#include <string>

namespace semshade {

struct BlurOptions {
    int radius = 4;           ///< px; taps −radius..radius per axis; spatial σ = radius / 2
    float depthSigma = 0.02f; ///< relative depth difference where the depth weight is 1/e
    float normalPower = 8.0f; ///< exponent of max(0, n·n_c); 0 ignores normals
};

class BilateralBlurPass {
  public:
    explicit BilateralBlurPass(cl::Context& ctx) : ctx_(ctx) {}

    /// Blurs `planes` (1..4) planes of `src` into `dst`, through `tmp` (the horizontal
    /// result). Buffers hold `planes` planes of FrameInputs::plane() floats; tmp and dst are
    /// allocated (or grown) here. dst may be src (the vertical pass reads only tmp); tmp may
    /// be neither. Both launches are recorded under `passName` ("blur-occlusion", …) so the
    /// renderer reports each blur separately. Radius 0 launches nothing: dst becomes a copy.
    /// Every pixel of the padded planes is written; background and padding keep src's value.
    void run(const std::string& passName, const FrameInputs& in, const cl::Buffer& src, int planes,
             const BlurOptions& options, cl::Buffer& tmp, cl::Buffer& dst);

    /// The kernel parameters for a frame and options (exposed for the test reference).
    static SemshadeBlurParams params(const FrameInputs& in, const BlurOptions& options);

  private:
    cl::Context& ctx_;
};

} // namespace semshade
