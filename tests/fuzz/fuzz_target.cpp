// One libFuzzer executable per reader (tests/fuzz/CMakeLists.txt builds this file once per
// target, with SEMSHADE_FUZZ_TARGET set). Messages must keep messageProblem's contract; anything
// that is not a clean load or a std::invalid_argument aborts, so libFuzzer keeps the input.
#include "LoaderFuzz.hpp"
#include "io/OneLine.hpp"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace semshade::fuzz;
    const Target target = Target::SEMSHADE_FUZZ_TARGET;
    if (const auto error = load(target, data, size)) {
        if (const std::string problem = messageProblem(target, *error); !problem.empty()) {
            std::fprintf(stderr, "fuzz: bad error message (%s): '%s'\n", problem.c_str(),
                         semshade::io::oneLine(*error).c_str());
            std::abort();
        }
    }
    return 0;
}
