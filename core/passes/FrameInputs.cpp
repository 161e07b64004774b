#include "passes/FrameInputs.hpp"

namespace semshade {

void ensureBuffer(cl::Context& ctx, cl::Buffer& b, size_t bytes) {
    if (b.get() && b.bytes == bytes) return;
    b = ctx.createBuffer(bytes);
}

void RegionBuffers::allocate(cl::Context& ctx, const FrameSize& s) {
    const size_t n = s.plane() * 4;
    ensureBuffer(ctx, depthRegion, 2 * n);
    ensureBuffer(ctx, flags, n);
    ensureBuffer(ctx, regionK, n);
    ensureBuffer(ctx, regionK1, n);
}

} // namespace semshade
