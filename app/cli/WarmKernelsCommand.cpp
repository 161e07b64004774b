// semshade warm-kernels: compiles every kernel program for a device and launches each kernel
// the way a first render does, so a user's first render finds the caches warm. The build runs
// it (app/cli/WarmKernels.cmake) from the build tree, which puts both caches there (see
// core/cl/CacheLocation.hpp).
//
// Compiling the programs is not enough on PoCL: it compiles each kernel once more at its first
// launch, per work-group size and per grid class (a dimension under 65536 work-items, which it
// calls "smallgrid", is compiled apart). So this renders frames that launch every kernel with
// the grids renders use: 1280x720 (the default size) of a synthetic scene with more than 65536
// G-buffer chunks (builtin:hiv has ~70,000 visible) and of a small one (structures, tests),
// at one and at two blended region levels, with outlines and fog, refined for two frames with and
// without antialiasing (the resolve and the accumulate kernels).
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "cl/Context.hpp"
#include "render/Renderer.hpp"
#include "scene/SceneSource.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <set>
#include <string>

namespace semshade::cli {
namespace {

struct WarmOptions {
    std::string device;
    int width = 1280, height = 720;
};

int runWarmKernels(const WarmOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    cl::Context ctx(cl::selectDevice(o.device));
    ctx.setProgress(&progress());
    const FrameSize size = FrameSize::of(o.width, o.height);
    // ~83,000 molecules of about 12 atoms: one chunk of 16 spheres each, all in view.
    const Scene large = makeSpheresScene(1'000'000, 1);
    const Scene small = makeSpheresScene(3000, 1);
    std::set<std::string> launched;
    // Most of the time is PoCL compiling at first launch, inside the frames: they are the step.
    ProgressStep step = progress().step("compiling and launching every kernel", 0, "frames");
    // Each frame starts a new launch log: collect the kernels after every one.
    const auto collect = [&] {
        for (const auto& l : ctx.launches())
            launched.insert(l.kernel);
        step.advance();
    };
    for (const Scene* scene : {&large, &small}) {
        Renderer renderer(ctx, *scene);
        const auto& thresholds = renderer.levels().thresholds();
        CameraSpec spec;
        const Camera framing = makeCamera(*scene, spec, o.width, o.height);
        // Above the first threshold: one region set; halfway between two: both, blended.
        spec.distance = std::max(framing.distance, double(thresholds.front()) * 1.25);
        renderer.render(makeCamera(*scene, spec, o.width, o.height), size);
        collect();
        if (thresholds.size() >= 2) {
            spec.distance = 0.5 * (double(thresholds[0]) + double(thresholds[1]));
            renderer.render(makeCamera(*scene, spec, o.width, o.height), size);
            collect();
        }
        if (scene == &small) continue;
        // The passes a default frame culls: outlines and fog, and the linear display image.
        Settings s = renderer.settings();
        s.outlineEnabled = true;
        s.fogMode = FogMode::Linear;
        renderer.setSettings(s);
        renderer.render(framing, size, {"display-linear"});
        collect();
        // Refined frames, antialiased (the resolve kernels) and not (the effects' accumulators).
        ProgressiveOptions refine;
        refine.maxFrames = refine.minFrames = 2;
        for (const bool antialias : {true, false}) {
            s.antialias = antialias;
            renderer.setSettings(s);
            for (int frame = 0; frame < 2; ++frame) {
                renderer.refine(framing, size, {"display-linear"}, refine);
                collect();
            }
        }
    }
    // The roofline's programs (bench commands) are compiled; their launches are cheap to redo.
    ctx.kernel("roofline.cl", "roofline_copy");
    step.done();
    const auto& s = ctx.programs().stats();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string dir = ctx.programs().directory().empty() ? "none" : ctx.programs().directory().string();
    std::printf(
        "warm-kernels: %d programs (%d compiled, %d from the cache), %zu kernels launched on %s | %s in "
        "%.1f s; cache %s\n",
        s.compiledFromSource + s.loadedFromDisk, s.compiledFromSource, s.loadedFromDisk, launched.size(),
        ctx.device().platformName.c_str(), ctx.device().name.c_str(), seconds, dir.c_str());
    return 0;
}

} // namespace

Action addWarmKernelsCommand(CLI::App& app) {
    auto o = std::make_shared<WarmOptions>();
    CLI::App* cmd = app.add_subcommand(
        "warm-kernels",
        "Compile and launch every kernel once, so the first render finds them cached (the build "
        "runs this)");
    addDeviceOption(*cmd, o->device);
    addQuietOption(*cmd);
    return [o] { return runWarmKernels(*o); };
}

} // namespace semshade::cli
