// The G-buffer's device buffers. Every buffer is padded to whole 16×16 tiles: pixel (x, y)
// lives at y * pitch + x; multi-channel buffers are planar (channel c at c * plane()).
#pragma once

#include "cl/Context.hpp"

namespace semshade {

struct FrameSize {
    int width = 0, height = 0;
    int pitch = 0, paddedHeight = 0; ///< whole tiles
    size_t plane() const { return size_t(pitch) * size_t(paddedHeight); }
    static FrameSize of(int width, int height);
};

struct GBuffer {
    FrameSize size;
    cl::Buffer position;   ///< 3 planes, float, view space (Å)
    cl::Buffer normal;     ///< 3 planes, float, view space, facing the viewer
    cl::Buffer depth;      ///< float linear view depth (Å); 0 on background
    cl::Buffer instanceId; ///< uint Scene::instances index; SEMSHADE_BACKGROUND on background
    cl::Buffer atomId;     ///< uint atom index within its template; SEMSHADE_BACKGROUND on background
    cl::Buffer albedo;     ///< uint 0xAABBGGRR sRGB; 0 on background

    /// (Re)allocates for a new size; keeps buffers when the size is unchanged.
    void allocate(cl::Context& ctx, const FrameSize& s);
    size_t deviceBytes() const;
};

} // namespace semshade
