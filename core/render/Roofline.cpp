// Roofline measurement with kernels/roofline.cl (Roofline.hpp).
#include "render/Roofline.hpp"

#include <algorithm>

namespace semshade {

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Roofline measureRoofline(cl::Context& ctx, int runs, size_t copyBytes) {
    Roofline r;
    copyBytes = cl::roundUp(copyBytes, 64 * 256);
    cl::Buffer src = ctx.createBuffer(copyBytes), dst = ctx.createBuffer(copyBytes);
    ctx.fill(src, 0x3f800000u, copyBytes);
    cl_kernel copy = ctx.kernel("roofline.cl", "roofline_copy");
    cl::setArgs(copy, src, dst);
    std::vector<double> ms;
    for (int i = 0; i < runs + 1; ++i) {
        ctx.launch("roofline", copy, {copyBytes / 64, 1}, {256, 1}, 1);
        const double t = cl::Context::milliseconds(ctx.launches().back());
        if (i > 0) ms.push_back(t); // first launch compiles for this work-group size
    }
    r.copyGBs = 2.0 * double(copyBytes) / (median(ms) * 1e-3) / 1e9;

    const size_t items = size_t(ctx.device().computeUnits) * 4096;
    const int iterations = 2048;
    cl::Buffer out = ctx.createBuffer(items * 4);
    cl_kernel fma = ctx.kernel("roofline.cl", "roofline_fma");
    cl::setArgs(fma, out, iterations);
    ms.clear();
    for (int i = 0; i < runs + 1; ++i) {
        ctx.launch("roofline", fma, {items, 1}, {64, 1}, 1);
        const double t = cl::Context::milliseconds(ctx.launches().back());
        if (i > 0) ms.push_back(t);
    }
    r.fmaGflops = double(items) * iterations * 8 * 16 * 2 / (median(ms) * 1e-3) / 1e9;
    ctx.clearLaunches();
    return r;
}

} // namespace semshade
