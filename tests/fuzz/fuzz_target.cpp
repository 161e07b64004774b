// One libFuzzer executable per loader (tests/CMakeLists.txt builds this file once per target,
// with SEMSHADE_FUZZ_TARGET set). Messages must be one line naming the label; anything that is
// not a clean load or a std::invalid_argument aborts, so libFuzzer keeps the input.
#include "LoaderFuzz.hpp"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace semshade::fuzz;
    const Target target = Target::SEMSHADE_FUZZ_TARGET;
    if (const auto error = load(target, data, size)) {
        const std::string& m = *error;
        if (m.empty() || m.find('\n') != std::string::npos || m.find(labelOf(target)) == std::string::npos) {
            std::fprintf(stderr, "fuzz: bad error message: '%s'\n", m.c_str());
            std::abort();
        }
    }
    return 0;
}
