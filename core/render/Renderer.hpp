// Renders a scene through the passes and reads any buffer back as an image. The CLI, the
// studio and the tests all go through this one API.
#pragma once

#include "io/Image.hpp"
#include "passes/GBufferPass.hpp"

#include <string>
#include <vector>

namespace semshade {

struct PassTiming {
    std::string pass;
    int launches = 0;
    double deviceMs = 0.0; ///< sum of the pass's kernel profiling intervals
};

struct FrameStats {
    std::vector<PassTiming> passes;
    GBufferStats gbuffer;
    double wallMs = 0.0;
};

class Renderer {
  public:
    Renderer(cl::Context& ctx, const Scene& scene);

    FrameStats render(const Camera& camera, const FrameSize& size);

    /// Buffers readAov() knows, in the order --aov lists them.
    static const std::vector<std::string>& aovNames();
    /// Reads one buffer of the last frame, unpadded: "final" (display-encoded RGB in [0, 1]),
    /// "position", "normal", "depth", "id" (uint32 instance, atom), "albedo" (linear RGB).
    io::Image readAov(const std::string& name);

    const GBuffer& gbuffer() const { return gbuffer_; }
    cl::Context& context() { return ctx_; }

  private:
    io::Image readPlanes(const cl::Buffer& b, int planes, std::vector<std::string> channels);
    io::Image readUintPlanes(const std::vector<const cl::Buffer*>& bufs, std::vector<std::string> channels);

    cl::Context& ctx_;
    const Scene& scene_;
    GBufferPass gbufferPass_;
    GBuffer gbuffer_;
    Camera camera_;
};

/// sRGB transfer functions (IEC 61966-2-1).
float srgbToLinear(float c);
float linearToSrgb(float c);

} // namespace semshade
