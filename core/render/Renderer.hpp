// Renders a scene through the pass graph and reads any buffer back as an image. The CLI, the
// studio and the tests all go through this one API; the UI holds no shading logic.
#pragma once

#include "graph/PassGraph.hpp"
#include "io/Image.hpp"
#include "passes/CompositePass.hpp"
#include "passes/GBufferPass.hpp"
#include "passes/LabelRegionsPass.hpp"
#include "preset/Settings.hpp"
#include "scene/RegionLevels.hpp"

#include <memory>
#include <string>
#include <vector>

namespace semshade {

class ShadingPasses; // the screen-space effect passes, see Renderer.cpp

struct PassTiming {
    std::string pass;
    int launches = 0;
    double deviceMs = 0.0; ///< sum of the pass's kernel profiling intervals
};

struct FrameStats {
    std::vector<PassTiming> passes; ///< passes that ran, in order
    std::vector<PassGraph::Culled> culled;
    GBufferStats gbuffer;
    LevelSelection levels;
    double cameraDistance = 0.0;
    double wallMs = 0.0;
};

class Renderer {
  public:
    Renderer(cl::Context& ctx, const Scene& scene);
    ~Renderer();

    /// Validates and takes settings (levels, flags); throws std::invalid_argument naming the
    /// parameter. Paths of region flags that name no node are kept and listed here.
    void setSettings(const Settings& settings);
    const Settings& settings() const { return settings_; }
    const std::vector<std::string>& unknownRegionPaths() const { return unknownPaths_; }
    const RegionLevels& levels() const { return *levels_; }

    /// Renders what `aovs` (names from aovNames()) and the final image need; culls the rest.
    FrameStats render(const Camera& camera, const FrameSize& size, const std::vector<std::string>& aovs = {});

    /// Buffer names: position normal depth id albedo region region-next occlusion visibility
    /// bounce shadow occlusion-blurred bounce-blurred shadow-blurred composite final.
    static const std::vector<std::string>& aovNames();
    /// Reads one buffer of the last frame, unpadded. "final" is the display image (sRGB in
    /// [0, 1]); "composite" the linear HDR result; ids and regions are uint32.
    io::Image readAov(const std::string& name);

    const GBuffer& gbuffer() const { return gbuffer_; }
    cl::Context& context() { return ctx_; }

  private:
    const cl::Buffer* bufferOf(const std::string& aov, int& planes, bool& isUint);

    cl::Context& ctx_;
    const Scene& scene_;
    Settings settings_;
    std::unique_ptr<RegionLevels> levels_;
    std::vector<uint32_t> nodeFlags_;
    std::vector<std::string> unknownPaths_;

    GBufferPass gbufferPass_;
    LabelRegionsPass regionsPass_;
    CompositePass compositePass_;
    std::unique_ptr<ShadingPasses> shading_;

    GBuffer gbuffer_;
    RegionBuffers regions_;
    cl::Buffer composite_, display_;
    std::vector<std::string> producedLastFrame_;
};

/// sRGB transfer functions (IEC 61966-2-1).
float srgbToLinear(float c);
float linearToSrgb(float c);

} // namespace semshade
