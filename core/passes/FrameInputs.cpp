// Buffer allocation shared by the passes and the host's sRGB decode table (FrameInputs.hpp).
#include "passes/FrameInputs.hpp"

#include "io/Srgb.hpp"

#include <cmath>

namespace semshade {

SemshadeView shaderView(const Camera& c, const FrameSize& size) {
    SemshadeView v{};
    v.width = uint32_t(size.width);
    v.height = uint32_t(size.height);
    v.pitch = uint32_t(size.pitch);
    v.orthographic = c.orthographic ? 1u : 0u;
    const double half = c.orthographic ? c.orthoHalfHeight : c.tanHalfFovY;
    v.sx = float(half * c.aspect);
    v.sy = float(half);
    v.nearZ = float(c.nearClip);
    v.jitterX = float(c.pixelJitterX);
    v.jitterY = float(c.pixelJitterY);
    return v;
}

void ensureBuffer(cl::Context& ctx, cl::Buffer& b, size_t bytes) {
    if (b.get() && b.bytes == bytes) return;
    b = ctx.createBuffer(bytes);
}

std::vector<float> srgbDecodeTable() {
    std::vector<float> decode(256);
    for (int k = 0; k < 256; ++k)
        decode[size_t(k)] = float(io::srgbToLinear(k / 255.0));
    return decode;
}

void RegionBuffers::allocate(cl::Context& ctx, const FrameSize& s) {
    const size_t n = s.plane() * 4;
    ensureBuffer(ctx, depthRegion, 2 * n);
    ensureBuffer(ctx, flags, n);
    ensureBuffer(ctx, regionK, n);
    ensureBuffer(ctx, regionK1, n);
}

} // namespace semshade
