// GBufferPass: instances → camera-space spheres → tile bins → exact nearest ray–sphere hit
// per pixel (kernels/gbuffer.cl). Instances outside the view frustum are culled on the host
// from their bounding spheres before any atom is touched, and each visible instance gets a
// level of detail (its atoms, or one of its template's k-means sphere sets) from how large
// that level's spheres project.
#pragma once

#include "passes/GBuffer.hpp"
#include "render/Camera.hpp"
#include "scene/LodSpheres.hpp"
#include "scene/Scene.hpp"
#include "shared/gbuffer_types.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace semshade {

struct GBufferStats {
    size_t visibleInstances = 0;
    uint64_t visibleAtoms = 0;
    size_t binEntries = 0;  ///< (chunk, tile) pairs in the bins
    size_t deviceBytes = 0; ///< scratch + output buffers this pass holds
    int slices = 0;
    /// Visible instances drawn at each level: [0] atoms, [l] the l-th coarse sphere set.
    std::array<size_t, 4> instancesAtLevel{};
    double hostMs = 0.0; ///< host work before the first launch: culling, level choice, chunk sort
};

/// Level of detail per frame. An instance uses the coarsest level whose typical sphere radius
/// projects to at most `pixels` pixels at the instance's nearest depth.
struct LodOptions {
    bool enabled = false;
    float pixels = 1.0f;
    int forceLevel =
        -1; ///< when enabled, tests and benchmarks: every instance at this level (or its coarsest)
};

class GBufferPass {
  public:
    static constexpr const char* kName = "gbuffer";
    /// Depth slices per tile: more slices → finer front-to-back early-out, more counters.
    static constexpr int kSlices = 32;

    explicit GBufferPass(cl::Context& ctx);

    static constexpr int kMaxLodLevels = 3;

    /// Uploads the scene's templates (atoms and colours); instances are read every frame.
    /// Coarse sphere sets are built with `lodBuild` when a frame first asks for them.
    void setScene(const Scene& scene, const LodBuildOptions& lodBuild = {});
    void setLod(const LodOptions& o) { lod_ = o; }
    const LodOptions& lod() const { return lod_; }
    /// The coarse levels (built now if they were not yet); milliseconds the build took.
    const std::vector<TemplateLod>& lodLevels();
    double lodBuildMs() const { return lodBuildMs_; }
    /// Instances to draw: shown[i] == 0 skips instance i (a hidden compartment); empty draws all.
    void setInstanceFilter(std::vector<uint8_t> shown) { shown_ = std::move(shown); }
    /// Colours (scene/ColorSchemes.hpp), per instance: alpha 255 replaces its atoms' colours,
    /// alpha 0 keeps them; empty: each instance's Instance::color. Read every frame.
    void setInstanceColors(std::vector<PackedColor> colors) { instanceColors_ = std::move(colors); }
    /// Per template and atom (empty: the templates' own colours); coarse spheres take the mean
    /// of their members in linear light, as their built colours do. Uploads on a change only.
    void setAtomColors(std::vector<std::vector<PackedColor>> colors);
    /// The multiscale scheme's atom level: the weight w of each atom's Oklab scale s
    /// (MultiscaleColors::elementScale) on its instance's colour, 1 + w (s − 1); 0: off.
    void setAtomShade(float weight);
    /// Renders into `out` (allocated to the frame size). Launches are recorded under kName.
    GBufferStats render(const Camera& camera, const FrameSize& size, GBuffer& out);

  private:
    void ensure(cl::Buffer& b, size_t bytes);
    /// Packs every template's level-0 atoms (and the coarse levels once built) and uploads them.
    void upload();
    /// Visible instances (scene order) into visible_ and centres_, their depth range, each at
    /// its level of detail for a frame `height` pixels high.
    void cull(const Camera& cam, int height, GBufferStats& stats);
    /// Work order: sorted_ (visible_ reordered) and chunks_ over it.
    void makeChunks(const Camera& cam, const SemshadeGBufferParams& P);

    cl::Context& ctx_;
    const Scene* scene_ = nullptr;
    std::vector<uint8_t> shown_;
    std::vector<PackedColor> instanceColors_;
    std::vector<std::vector<PackedColor>> atomColorOverride_;
    float atomShadeWeight_ = 0.0f;
    bool atomShadeWanted_ = false; ///< atomShade_ holds the per-sphere scales (once asked for)
    LodBuildOptions lodBuild_;
    LodOptions lod_;
    std::vector<TemplateLod> lodSets_;
    bool lodBuilt_ = false;
    double lodBuildMs_ = 0.0;
    /// Per template and level: first sphere in the packed arrays, sphere count, typical radius.
    struct LevelRange {
        uint32_t offset = 0, count = 0;
        float radius = 0.0f;
    };
    std::vector<std::array<LevelRange, kMaxLodLevels + 1>> levelRange_;
    std::vector<int> templateLevels_;  ///< coarse levels present per template
    std::vector<float> templateReach_; ///< bounding radius of every level about boundsCentre
    /// Packed spheres of every level, their colours and the template atom each stands for
    /// (itself at level 0; a cluster's representative member above).
    cl::Buffer atoms_, atomColors_, sphereAtom_, atomShade_;
    cl::Buffer instancesBuf_, chunksBuf_, spheres_, rects_, lists_, binCounts_, binStart_, cursor_, entries_;
    // Per-frame host scratch, kept so its pages stay mapped (fresh multi-MB vectors every
    // frame cost page faults comparable to a kernel).
    std::vector<SemshadeVisibleInstance> visible_, sorted_;
    std::vector<glm::dvec3> centres_;
    std::vector<SemshadeChunk> chunks_;
    std::vector<uint32_t> key_, offset_, counts_, start_, overflowStart_;
    std::vector<uint32_t> order_; ///< atoms of each sorted_ instance
    double zmin_ = 0.0, zmax_ = 0.0;
};

} // namespace semshade
