// The machine's own roofline, measured with kernels/roofline.cl: benchmarks report their
// kernels as fractions of these numbers from the same run.
#pragma once

#include "cl/Context.hpp"

namespace semshade {

struct Roofline {
    double copyGBs = 0.0;   ///< read + write bytes per second of a streaming copy, 1e9 units
    double fmaGflops = 0.0; ///< FP32 FMA throughput, 2 flops per FMA
};

/// Median of `runs` repetitions of each micro-kernel (copy of `copyBytes` bytes).
Roofline measureRoofline(cl::Context& ctx, int runs = 7, size_t copyBytes = size_t(64) << 20);

double median(std::vector<double> values);

} // namespace semshade
