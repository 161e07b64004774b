// The device every test runs on: PoCL's CPU device (or $SEMSHADE_TEST_DEVICE). A missing
// device makes the calling test fail; it never skips.
#pragma once

#include "cl/Context.hpp"

#include <cstdlib>
#include <memory>
#include <vector>

namespace semshade::test {

inline cl::DeviceInfo deviceInfo() {
    const char* spec = std::getenv("SEMSHADE_TEST_DEVICE");
    return cl::selectDevice(spec && *spec ? spec : "Portable Computing Language");
}

/// The test device with the lane count its type implies (16 on CPU devices).
inline cl::Context& device() {
    static std::unique_ptr<cl::Context> ctx = std::make_unique<cl::Context>(deviceInfo());
    return *ctx;
}

/// The same device compiled for `lanes` (16 or 1) pixels per work-item, so the GPU-style
/// one-pixel code is tested on PoCL too.
inline cl::Context& deviceWithLanes(int lanes) {
    static std::unique_ptr<cl::Context> wide, narrow;
    auto& slot = lanes == 1 ? narrow : wide;
    if (!slot) slot = std::make_unique<cl::Context>(deviceInfo(), cl::SourceSet(), lanes);
    return *slot;
}

/// Both lane widths, wide first.
inline std::vector<cl::Context*> bothLaneWidths() {
    return {&deviceWithLanes(16), &deviceWithLanes(1)};
}

} // namespace semshade::test
