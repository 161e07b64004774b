// LabelRegionsPass (kernels/label_regions.cl): regions of levels k and k+1 per pixel, the
// pixel's compartment flags, and the packed depth+regions word the shading kernels gather.
#pragma once

#include "passes/FrameInputs.hpp"
#include "scene/RegionLevels.hpp"

namespace semshade {

class LabelRegionsPass {
  public:
    static constexpr const char* kName = "regions";
    explicit LabelRegionsPass(cl::Context& ctx) : ctx_(ctx) {}

    /// Per-instance tables are rebuilt only when the level pair or the flags change.
    void run(const Scene& scene, const RegionLevels& levels, const LevelSelection& sel,
             const std::vector<uint32_t>& nodeFlags, const GBuffer& gbuffer, RegionBuffers& out);

  private:
    void uploadResidues(const Scene& scene);
    cl::Context& ctx_;
    cl::Buffer regionK_, regionK1_, flags_;
    cl::Buffer residueBase_, residueOfAtom_; ///< the residue level's per-atom table (once per scene)
    const Scene* residueScene_ = nullptr;
    int cachedK_ = -1, cachedK1_ = -1;
    std::vector<uint32_t> cachedNodeFlags_;
    const Scene* cachedScene_ = nullptr;
};

} // namespace semshade
