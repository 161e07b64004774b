// CompositePass (kernels/composite.cl): three-point lighting + environment (SSDO directional
// light, or SSAO visibility) + bounce → linear HDR composite and the 8-bit display image.
#pragma once

#include "passes/FrameInputs.hpp"
#include "preset/Settings.hpp"

namespace semshade {

struct CompositeInputs {
    const cl::Buffer* occlusion = nullptr; ///< 4 planes, or nullptr when culled
    const cl::Buffer* bounce = nullptr;    ///< 3 planes, or nullptr
    const cl::Buffer* shadow = nullptr;    ///< 1 plane, or nullptr
    const cl::Buffer* fog = nullptr;       ///< 1 plane (fog amount), or nullptr when fog is off
    const cl::Buffer* outline = nullptr;   ///< 4 planes (premultiplied RGB, coverage), or nullptr
};

class CompositePass {
  public:
    static constexpr const char* kName = "composite";
    explicit CompositePass(cl::Context& ctx);

    void run(const GBuffer& gbuffer, const Settings& s, const CompositeInputs& in, cl::Buffer& composite,
             cl::Buffer& display);

  private:
    cl::Context& ctx_;
    cl::Buffer dummy_;
    cl::Buffer srgbDecode_, srgbEncode_, srgbBucket_; ///< tables, see kernels/composite.cl
};

} // namespace semshade
