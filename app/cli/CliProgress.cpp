#include "CliProgress.hpp"

#include "io/OneLine.hpp"
#include "scene/SceneSource.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <unistd.h>

namespace semshade::cli {
namespace {

bool quietFlag = false; // one process, one command: every subcommand's -q sets the same flag

} // namespace

void addQuietOption(CLI::App& cmd) {
    cmd.add_flag("-q,--quiet", quietFlag, "Print no progress on stderr (errors and warnings still print)");
}

bool quiet() {
    return quietFlag;
}

ProgressSink& progress() {
    static const std::unique_ptr<ProgressSink> sink = [] {
        ProgressOptions o;
        o.style = ProgressSink::styleFor(quietFlag, STDERR_FILENO);
        if (const char* min = std::getenv("SEMSHADE_PROGRESS_MIN_SECONDS"); min && *min) {
            char* end = nullptr;
            const double value = std::strtod(min, &end);
            if (end && *end == '\0' && value >= 0.0) o.minSeconds = value;
        }
        return std::make_unique<ProgressSink>(o);
    }();
    return *sink;
}

Scene loadSceneReporting(const std::string& spec, const std::vector<StructureSelection>& selections) {
    Scene scene = loadScene(spec, &progress(), selections);
    for (const std::string& w : scene.warnings)
        std::fprintf(stderr, "semshade: warning: %s\n", io::oneLine(w).c_str());
    return scene;
}

} // namespace semshade::cli
