// OutlinePass (kernels/outline.cl): semantic outlines — lines where the region of the active
// level changes (boundary), where the molecule instance changes, and at depth creases, on the
// far side of each edge, with widths in pixels scaled by the frame's pixel scale. Output: 4
// float planes, the lines' premultiplied linear colour and their coverage; the composite lays
// them over the shaded image. FogPass (same file pair): depth cueing toward the background.
#pragma once

#include "passes/FrameInputs.hpp"
#include "preset/Settings.hpp"
#include "shared/outline_types.h"

namespace semshade {

/// What the outline and fog passes need beyond the settings: the scene's depth range in view
/// z (depth fade, fog in scene units), the pixel scale (line widths are per output pixel, so
/// a supersampled frame draws them wider) and which region sets draw boundaries.
struct OutlineFrame {
    float pixelScale = 1.0f;
    double sceneNear = 0.0, sceneFar = 1.0; ///< view z (Å) of the scene's bounding sphere
    bool boundaryK = true;                  ///< level k draws boundary lines (false at the atom level)
    bool boundaryK1 = false;                ///< level k+1 does (only between two levels)
    float t = 0.0f;                         ///< weight of level k+1
};

class OutlinePass {
  public:
    static constexpr const char* kName = "outline";
    explicit OutlinePass(cl::Context& ctx) : ctx_(ctx) {}

    /// Writes 4 planes (premultiplied RGB, coverage) of every pixel of `outline` (allocated or
    /// grown here). One launch, recorded under kName.
    void run(const FrameInputs& in, const SemshadeOutlineParams& P, cl::Buffer& outline);
    /// Bounding radius (Å) of every instance of `scene`, uploaded when the scene changes.
    void prepare(const Scene& scene);
    /// The same table given directly (tests: instance ids of a synthetic frame).
    void setInstanceRadii(const std::vector<float>& radii);

    /// The kernel parameters (exposed for the test reference).
    /// `view` gives the pixel footprint for the molecule size rule.
    static SemshadeOutlineParams params(const Settings& s, const OutlineFrame& f, const FrameSize& size,
                                        const SemshadeView& view);

  private:
    cl::Context& ctx_;
    const Scene* preparedScene_ = nullptr;
    size_t preparedInstances_ = 0;
    cl::Buffer radii_;
};

class FogPass {
  public:
    static constexpr const char* kName = "fog";
    explicit FogPass(cl::Context& ctx) : ctx_(ctx) {}

    /// Writes the fog amount (1 plane) of every pixel of `fog` (allocated or grown here).
    void run(const GBuffer& gbuffer, const SemshadeFogParams& P, cl::Buffer& fog);

    /// fog.start/end converted to view depths in Å (fog.units scene: fractions of
    /// [sceneNear, sceneFar]); an end not beyond the start makes a step at the start.
    static SemshadeFogParams params(const Settings& s, const OutlineFrame& f, const FrameSize& size);

  private:
    cl::Context& ctx_;
};

/// View-z range of the scene's bounding sphere seen by `camera` (near clamped to the near clip).
OutlineFrame sceneDepthRange(const Scene& scene, const Camera& camera);

} // namespace semshade
