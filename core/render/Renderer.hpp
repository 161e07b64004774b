// Renders a scene: each frame declares its passes to a FrameGraph (render/FrameNodes.hpp),
// which culls what the settings and the requested buffers do not need and owns every
// frame-sized buffer; refine() drives progressive refinement; readAov() reads any buffer back
// as an image. The CLI, the studio, the benches and the tests all go through this one API.
#pragma once

#include "graph/FrameGraph.hpp"
#include "io/Image.hpp"
#include "io/Srgb.hpp"
#include "passes/GBufferPass.hpp"
#include "preset/Settings.hpp"
#include "scene/MultiscaleColors.hpp"
#include "scene/RegionLevels.hpp"
#include "shared/view.h"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace semshade {

class FrameNodes;

struct PassTiming {
    std::string pass;
    int launches = 0;
    double deviceMs = 0.0; ///< sum of the pass's kernel profiling intervals
};

/// Progressive refinement: when Renderer::refine() stops adding frames to a resting view.
struct ProgressiveOptions {
    int maxFrames = 64;                  ///< hard stop (64 frames × 16 samples = 1024 per radius and pixel)
    int minFrames = 4;                   ///< frames before the error estimate is trusted
    double tolerance = kRefineTolerance; ///< blurredError at which the estimate counts as converged
};

/// Where a progressive estimate stands after a frame.
struct Progress {
    int frames = 1;            ///< frames in the estimate: frameIndex 0 .. frames − 1
    int maxFrames = 1;         ///< ProgressiveOptions::maxFrames (1 for a plain render())
    double standardError = -1; ///< estimated RMS error of the raw means (see refine()); −1: unknown
    double blurredError = -1;  ///< the same after the effects' blurs: the convergence criterion
    bool converged = true;     ///< refine() renders nothing more until camera, size or settings change
    bool restarted = false;    ///< this frame began a new estimate
};

struct FrameStats {
    Progress progress;
    std::vector<PassTiming> passes; ///< passes that ran, in order
    std::vector<FrameGraph::Culled> culled;
    FrameGraph::Memory memory; ///< the frame graph's device memory after this frame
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
    /// Paths of region colours (Settings::regionColors) that name no node; their colours are
    /// not used (the CLI refuses them).
    const std::vector<std::string>& unknownColorPaths() const { return unknownColorPaths_; }
    const RegionLevels& levels() const { return *levels_; }

    /// Renders what `aovs` (names from aovNames()) and the final image need; culls the rest.
    /// `frameIndex` picks the frame's sample rotation (kernels/shared/sampling.h).
    /// `uploads` replace the named effects (occlusion, bounce, shadow) by the given unpadded
    /// images of the frame's size, composited unblurred (benches composite a reference's).
    FrameStats render(const Camera& camera, const FrameSize& size, const std::vector<std::string>& aovs = {},
                      uint32_t frameIndex = 0, const std::map<std::string, io::Image>& uploads = {});

    /// Progressive refinement: renders frame n (frameIndex n) of the running estimate for this
    /// camera, size and settings and folds its raw occlusion, bounce and shadow into their
    /// means, which the blurs, the composite and readAov() then see (the G-buffer and regions
    /// of frame 0 are reused). Any change of camera, size or settings (but for the preset name,
    /// description and bookmarks, which render no pixel), or a render() between,
    /// restarts at n = 0. standardError: the RMS over covered pixels of the mean's estimated
    /// standard error, sqrt(M2 / (N (N − 1))) after N frames from Welford's M2 across frames, of
    /// raw visibility and of raw shadow (the larger). blurredError: each scaled by what its blur
    /// leaves of independent per-pixel noise, Σ w² / (Σ w)² of the 1-D Gaussian taps (squared
    /// for 2-D, then the root: the same ratio); bilateral weights near edges keep more noise
    /// than this. Converged when N ≥ maxFrames, or N ≥ minFrames and blurredError ≤ tolerance.
    /// With settings().antialias, frame n also moves the pixel grid by semshade_pixel_jitter(n)
    /// (shared/sampling.h; frame 0 unmoved), renders every pass on that grid, and the
    /// composite and display are the resolve's filtered mean over frames (kernels/resolve.cl);
    /// the effects' means are then AOVs only, and both errors are the RMS standard error of
    /// each pixel's own display luminance (edges included: jitter varies them most).
    /// Once converged, further calls render nothing and return the last stats.
    FrameStats refine(const Camera& camera, const FrameSize& size, const std::vector<std::string>& aovs = {},
                      const ProgressiveOptions& options = {});

    /// Buffer names: position normal depth id albedo region region-next occlusion visibility
    /// bounce shadow occlusion-blurred bounce-blurred shadow-blurred composite final.
    static const std::vector<std::string>& aovNames();
    /// Reads one buffer of the last frame, unpadded. "final" is the display image (sRGB in
    /// [0, 1]); "composite" the linear HDR result; ids and regions are uint32.
    io::Image readAov(const std::string& name);

    GBufferPass& gbufferPass();
    /// Tests and benchmarks: every instance drawn at this LOD level (-1: chosen per instance).
    /// The atom level still draws atoms only.
    void setLodForceLevel(int level) { lodForceLevel_ = level; }
    cl::Context& context() { return ctx_; }
    /// Image pixels per output pixel and axis (--supersample N: the frame is N× the output
    /// and is downsampled after): frames render pixelScaledSettings() and pass the scale on
    /// (FrameSetup::pixelScale). Restarts refinement when it changes.
    void setPixelScale(float scale);
    float pixelScale() const { return pixelScale_; }
    /// Device bytes the frame graph holds now (culled passes hold none).
    size_t deviceBytes() const { return graph_.heldBytes(); }

  private:
    /// Region colours, the scheme's colours for the G-buffer, the multiscale tables.
    void updateColors(const Settings& settings);
    /// accumulate: frame `frameIndex` of the running estimate (see refine()).
    FrameStats renderFrame(const Camera& camera, const FrameSize& size, const std::vector<std::string>& aovs,
                           uint32_t frameIndex, bool accumulate,
                           const std::map<std::string, io::Image>& uploads);
    /// Raw and blurred error estimates (see refine()) after `frames` frames.
    std::pair<double, double> accumulatedError(int frames, bool occlusionRan, bool shadowRan);
    /// The same for an antialiased estimate: from the resolve's Welford M2 of each pixel's
    /// own display luminance, over pixels some frame saw a surface in.
    std::pair<double, double> resolvedError(int frames);

    cl::Context& ctx_;
    const Scene& scene_;
    Settings settings_;
    std::unique_ptr<RegionLevels> levels_;
    std::vector<uint32_t> nodeFlags_;
    std::vector<std::string> unknownPaths_;
    // Colours: per-node region colours, the multiscale tables (multiscale scheme only) and
    // the per-instance colours they give a frame.
    std::vector<std::optional<PackedColor>> regionColors_;
    std::vector<std::string> unknownColorPaths_;
    bool colorsAssigned_ = false;
    std::unique_ptr<MultiscaleColors> multiscale_;
    std::vector<PackedColor> frameColors_;
    int lodForceLevel_ = -1;
    float pixelScale_ = 1.0f;
    std::unique_ptr<FrameNodes> nodes_;
    FrameGraph graph_;

    // The running estimate refine() extends; valid = its buffers hold frames 0..frames-1.
    struct Accumulation {
        bool valid = false;
        Camera camera;
        int width = 0, height = 0;
        int frames = 0;
        FrameStats last;
        std::vector<uint32_t> covered; ///< padded-plane indices of non-background pixels
    } acc_;
};

/// sRGB transfer functions (IEC 61966-2-1), defined once in io/Srgb.hpp.
using io::linearToSrgb;
using io::srgbToLinear;

} // namespace semshade
