// The device every test runs on: PoCL's CPU device (or $SEMSHADE_TEST_DEVICE). A missing
// device makes the calling test fail; it never skips.
#pragma once

#include "cl/Context.hpp"

#include <cstdlib>
#include <memory>

namespace semshade::test {

inline cl::Context& device() {
    static std::unique_ptr<cl::Context> ctx = [] {
        const char* spec = std::getenv("SEMSHADE_TEST_DEVICE");
        return std::make_unique<cl::Context>(cl::selectDevice(spec && *spec ? spec : "Portable Computing Language"));
    }();
    return *ctx;
}

} // namespace semshade::test
