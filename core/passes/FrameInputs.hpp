// What every screen-space shading pass reads: the G-buffer, the region buffers written by
// LabelRegionsPass, the view and the semantic blend. Formats: kernels/shared/frame_layout.h.
#pragma once

#include "passes/GBuffer.hpp"
#include "render/Camera.hpp"
#include "shared/view.h"

#include <cstdint>
#include <vector>

namespace semshade {

struct RegionBuffers {
    cl::Buffer depthRegion; ///< uint2: depth bits, (region k) | (region k+1) << 16
    cl::Buffer flags;       ///< uint SEMSHADE_FLAG_* per pixel
    cl::Buffer regionK;     ///< uint full region id, level k (AOV "region")
    cl::Buffer regionK1;    ///< uint full region id, level k+1 (AOV "region-next")
    void allocate(cl::Context& ctx, const FrameSize& s);
};

struct FrameInputs {
    const GBuffer& gbuffer;
    const RegionBuffers& regions;
    SemshadeView view{};
    float t = 0.0f;          ///< blend: 0 → level k only, 1 → level k+1 only
    bool twoLevels = false;  ///< false when t is exactly 0 or 1: one region set evaluated
    bool semantic = true;    ///< false: region test off (plain SSDO / SSAO baselines)
    uint32_t frameIndex = 0; ///< seeds sample rotations (progressive refinement)

    FrameSize size() const { return gbuffer.size; }
    uint32_t plane() const { return uint32_t(gbuffer.size.plane()); }
};

/// The one encoding of a camera at a frame size that every kernel gets (kernels/shared/view.h):
/// extent, pitch, projection half-extents in float, near plane. The G-buffer's rays and the
/// shading passes' reconstruction from depth use the same floats.
SemshadeView shaderView(const Camera& camera, const FrameSize& size);

/// Allocates `b` with `bytes` unless it already has exactly that size.
void ensureBuffer(cl::Context& ctx, cl::Buffer& b, size_t bytes);

/// Linear value of each 8-bit sRGB code, rounded once from double: the kernels' albedo decode
/// (a gather from 256 floats; pow per channel and sample dominated the bounce pass).
std::vector<float> srgbDecodeTable();

} // namespace semshade
