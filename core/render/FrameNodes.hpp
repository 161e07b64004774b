// The passes of one frame as frame-graph nodes: what each pass reads and creates, and how it
// runs on the buffers the graph gives it. The pass objects (GBufferPass, OcclusionPass, …)
// keep only their kernels and per-scene tables; every frame-sized buffer belongs to the graph.
//
// Resources (names are what AOVs and benches ask for, see render/Aovs.hpp):
//   gbuffer:  position normal depth instance-id atom-id albedo          (persistent)
//   regions:  depth-region flags region region-next                      (persistent)
//   effects:  occlusion bounce shadow — a plain frame writes them; a refined frame writes
//             <effect>-sample and accumulate-<effect> folds it into the persistent mean
//             <effect> (with Welford's M2 in visibility-m2 and shadow-m2)
//   blurs:    <effect>-blurred (a forward of <effect> when the blur radius is 0), via a
//             transient <effect>-blur-temp
//   overlays: outline (4 planes: premultiplied line colour, coverage) and fog (1 plane: amount)
//   composite: composite (linear HDR) and display (packed sRGB)
//   antialiased refined frames (FrameSetup::antialias): the effects' blurs read
//             <effect>-sample (this frame's, on this frame's jittered grid), the composite
//             writes composite-sample and display-sample, and resolve folds them into the
//             persistent resolve-sum and writes composite and display (the filtered
//             estimate); the means <effect> are then AOVs only (culled unless requested)
//   display-linear: the display image in float with coverage alpha, from the composite or
//             the resolve's sums (for deep and transparent outputs; culled unless requested)
#pragma once

#include "graph/FrameGraph.hpp"
#include "io/Image.hpp"
#include "passes/BilateralBlurPass.hpp"
#include "passes/BouncePass.hpp"
#include "passes/CompositePass.hpp"
#include "passes/GBufferPass.hpp"
#include "passes/LabelRegionsPass.hpp"
#include "passes/OcclusionPass.hpp"
#include "passes/OutlinePass.hpp"
#include "passes/ShadowMarchPass.hpp"
#include "preset/Settings.hpp"
#include "scene/RegionLevels.hpp"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace semshade {

/// Why each effect contributes nothing with the frame's settings (empty: it is on).
struct EffectState {
    std::string occlusion, bounce, shadow, outline, fog;
};
EffectState effectState(const Settings& s, const std::vector<uint32_t>& nodeFlags);

/// Everything a frame's nodes need to know, and what they report back.
struct FrameSetup {
    FrameSetup(const Scene& scene, const Settings& settings, const RegionLevels& levels,
               const std::vector<uint32_t>& nodeFlags)
        : scene(scene), settings(settings), levels(levels), nodeFlags(nodeFlags) {}
    const Scene& scene;
    const Settings& settings;
    const RegionLevels& levels;
    const std::vector<uint32_t>& nodeFlags;
    Camera camera;
    FrameSize size;
    LevelSelection selection;
    SemshadeView view{};
    float t = 0.0f;
    bool twoLevels = false, semantic = true;
    uint32_t frameIndex = 0;
    bool accumulate = false; ///< a refined frame: effects fold into persistent means
    bool reuse = false;      ///< refined frame > 0: the G-buffer and regions are still in place
    /// A refined frame on a jittered pixel grid (camera.pixelJitterX/Y): the final image
    /// accumulates through the resolve pass; nothing of the previous frame's G-buffer is reused.
    bool antialias = false;
    /// Image pixels per display pixel and axis (--supersample N renders N× and downsamples):
    /// line widths and radii given in display pixels scale by it.
    float pixelScale = 1.0f;
    EffectState off;
    /// Resources the caller provides as images (unpadded, interleaved): their producers are
    /// replaced by an upload (benches composite a reference's occlusion over the G-buffer).
    const std::map<std::string, io::Image>* uploads = nullptr;

    GBufferStats gbufferStats;                ///< in: last frame's (reuse); out: this frame's
    std::vector<uint32_t>* covered = nullptr; ///< out (accumulate, not reuse): covered pixels
};

class FrameNodes {
  public:
    explicit FrameNodes(cl::Context& ctx);
    /// Adds every pass of a frame to `graph` (after graph.reset()). `f` must outlive execute().
    void declare(FrameGraph& graph, FrameSetup& f);

    GBufferPass& gbufferPass() { return gbuffer_; }

  private:
    struct GBufferIds {
        FrameGraph::Id position, normal, depth, instanceId, atomId, albedo;
    };
    struct RegionIds {
        FrameGraph::Id depthRegion, flags, regionK, regionK1;
    };
    /// One screen-space effect: its pass, planes, blur radius, M2 plane (−1: not tracked).
    struct Effect {
        const char* name;
        int planes;
        int m2Plane;
        const char* m2Name;
    };

    void declareGBuffer(FrameGraph& g, FrameSetup& f);
    void declareRegions(FrameGraph& g, FrameSetup& f);
    void declareEffect(FrameGraph& g, FrameSetup& f, int effect);
    void declareAccumulate(FrameGraph& g, FrameSetup& f, int effect);
    void declareBlur(FrameGraph& g, FrameSetup& f, int effect);
    void declareUpload(FrameGraph& g, FrameSetup& f, const std::string& name, int planes);
    void declareOutline(FrameGraph& g, FrameSetup& f);
    void declareFog(FrameGraph& g, FrameSetup& f);
    void declareComposite(FrameGraph& g, FrameSetup& f);
    void declareResolve(FrameGraph& g, FrameSetup& f);
    void declareDisplayLinear(FrameGraph& g, FrameSetup& f);
    void readGBuffer(FrameGraph::Builder& b);
    void readRegions(FrameGraph::Builder& b);
    GBuffer gbufferView(const FrameGraph::Resources& r, const FrameSize& size) const;
    RegionBuffers regionsView(const FrameGraph::Resources& r) const;
    void runEffect(int effect, const FrameGraph::Resources& r, const FrameSetup& f, FrameGraph::Id out);
    static const std::string& idleReason(const FrameSetup& f, int effect);
    static int blurRadius(const Settings& s, int effect);

    static constexpr std::array<Effect, 3> kEffects = {{
        {"occlusion", 4, 3, "visibility-m2"},
        {"bounce", 3, -1, nullptr},
        {"shadow", 1, 0, "shadow-m2"},
    }};

    cl::Context& ctx_;
    GBufferPass gbuffer_;
    LabelRegionsPass regions_;
    OcclusionPass occlusion_;
    BouncePass bounce_;
    ShadowMarchPass shadow_;
    BilateralBlurPass blur_;
    OutlinePass outline_;
    FogPass fog_;
    CompositePass composite_;
    GBufferIds gb_{};
    RegionIds rg_{};
};

} // namespace semshade
