// GBufferPass: instances → camera-space spheres → tile bins → exact nearest ray–sphere hit
// per pixel (kernels/gbuffer.cl). Instances outside the view frustum are culled on the host
// from their bounding spheres before any atom is touched.
#pragma once

#include "passes/GBuffer.hpp"
#include "render/Camera.hpp"
#include "scene/Scene.hpp"
#include "shared/gbuffer_types.h"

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
};

class GBufferPass {
  public:
    static constexpr const char* kName = "gbuffer";
    /// Depth slices per tile: more slices → finer front-to-back early-out, more counters.
    static constexpr int kSlices = 32;

    explicit GBufferPass(cl::Context& ctx);

    /// Uploads the scene's templates (atoms and colours); instances are read every frame.
    void setScene(const Scene& scene);
    /// Instances to draw: shown[i] == 0 skips instance i (a hidden compartment); empty draws all.
    void setInstanceFilter(std::vector<uint8_t> shown) { shown_ = std::move(shown); }
    /// Renders into `out` (allocated to the frame size). Launches are recorded under kName.
    GBufferStats render(const Camera& camera, const FrameSize& size, GBuffer& out);

  private:
    void ensure(cl::Buffer& b, size_t bytes);
    /// Visible instances (scene order) into visible_ and centres_, their depth range.
    void cull(const Camera& cam, GBufferStats& stats);
    /// Work order: sorted_ (visible_ reordered) and chunks_ over it.
    void makeChunks(const Camera& cam, const SemshadeGBufferParams& P);

    cl::Context& ctx_;
    const Scene* scene_ = nullptr;
    std::vector<uint32_t> templateAtomOffset_;
    std::vector<uint8_t> shown_;
    cl::Buffer atoms_, atomColors_;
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
