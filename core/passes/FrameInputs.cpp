// Buffer allocation shared by the passes and the host's sRGB decode table (FrameInputs.hpp).
#include "passes/FrameInputs.hpp"

#include <cmath>

namespace semshade {

void ensureBuffer(cl::Context& ctx, cl::Buffer& b, size_t bytes) {
    if (b.get() && b.bytes == bytes) return;
    b = ctx.createBuffer(bytes);
}

double decodeSrgb(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

std::vector<float> srgbDecodeTable() {
    std::vector<float> decode(256);
    for (int k = 0; k < 256; ++k) decode[size_t(k)] = float(decodeSrgb(k / 255.0));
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
