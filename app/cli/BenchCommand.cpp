// semshade bench: registers every bench subcommand and runs bench gbuffer (G-buffer ms per atom count).
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "cl/Context.hpp"
#include "io/InputFile.hpp"
#include "render/Renderer.hpp"
#include "render/Roofline.hpp"
#include "scene/SceneSource.hpp"

#include <cstdio>
#include <memory>

namespace semshade::cli {
namespace {

struct BenchOptions {
    std::string device;
    int width = 1280, height = 720;
    int runs = 7;
    std::vector<int> atoms{100000, 1000000, 2000000};
};

int runGBufferBench(const BenchOptions& o) {
    if (o.runs < 5) throw UsageError("--runs must be at least 5 (medians of fewer runs mislead)");
    const std::vector<int>& counts = o.atoms; // each checked by --atoms' validator when parsed
    cl::Context ctx(cl::selectDevice(o.device));
    ctx.setProgress(&progress());
    std::printf("device: %s | %s\n", ctx.device().platformName.c_str(), ctx.device().name.c_str());
    const Roofline roof = measureRoofline(ctx);
    std::printf("roofline: copy %.1f GB/s, FP32 FMA %.0f GFLOP/s (medians of 7)\n", roof.copyGBs,
                roof.fmaGflops);
    std::printf("%-10s %9s %8s %10s %10s %11s %12s %10s\n", "atoms", "visible", "size", "total ms",
                "shade ms", "Mspheres/s", "GB/s (frac)", "dev MB");
    for (const int n : counts) {
        const Scene scene = makeSpheresScene(n, 1);
        Renderer renderer(ctx, scene);
        const Camera cam = makeCamera(scene, CameraSpec{}, o.width, o.height);
        const FrameSize size = FrameSize::of(o.width, o.height);
        std::vector<double> total, shade;
        FrameStats last;
        for (int i = 0; i < o.runs + 1; ++i) {
            last = renderer.render(cam, size, {"depth"}); // the G-buffer alone
            if (i == 0) continue;                         // compiles kernels for their work-group sizes
            // Only the G-buffer's own launches count, by name: whatever else the frame runs
            // (the composite, later the shading passes) is not G-buffer time.
            double sum = 0.0, shadeMs = 0.0;
            for (const auto& p : last.passes)
                if (p.pass == GBufferPass::kName) sum += p.deviceMs;
            for (const auto& l : ctx.launches())
                if (l.pass == GBufferPass::kName && l.kernel == "gbuffer_shade")
                    shadeMs += cl::Context::milliseconds(l);
            total.push_back(sum);
            shade.push_back(shadeMs);
        }
        const double t = median(total);
        // Bytes the G-buffer must at least move: its outputs (10 words per padded pixel), each
        // visible atom read from its template and written as a camera-space sphere (16 + 16),
        // and each (chunk, tile) bin entry's up to 16 spheres read once by that tile.
        const double bytes = double(size.plane()) * 40.0 + double(last.gbuffer.visibleAtoms) * 32.0 +
                             double(last.gbuffer.binEntries) * 16.0 * 16.0;
        const double gbs = bytes / (t * 1e-3) / 1e9;
        std::printf("%-10d %9llu %4dx%-4d %10.2f %10.2f %11.1f %6.1f (%.2f) %10.1f\n", n,
                    static_cast<unsigned long long>(last.gbuffer.visibleAtoms), o.width, o.height, t,
                    median(shade), double(last.gbuffer.visibleAtoms) / (t * 1e-3) / 1e6, gbs,
                    gbs / roof.copyGBs, double(last.gbuffer.deviceBytes) / 1e6);
    }
    std::printf("peak host memory: %.1f MB\n", double(peakHostBytes()) / 1e6);
    return 0;
}

} // namespace

Action addBenchCommand(CLI::App& app) {
    auto o = std::make_shared<BenchOptions>();
    CLI::App* bench =
        app.add_subcommand("bench", "Benchmarks (medians of >= 5 runs beside the machine's roofline)");
    bench->require_subcommand(1);
    CLI::App* g = bench->add_subcommand("gbuffer", "G-buffer: median ms and Mspheres/s per atom count");
    g->add_option("--width", o->width, "Image width in pixels")->capture_default_str();
    g->add_option("--height", o->height, "Image height in pixels")->capture_default_str();
    g->add_option("--runs", o->runs, "Timed runs per configuration (>= 5)")->capture_default_str();
    g->add_option("--atoms", o->atoms, "Comma-separated atom counts")
        ->delimiter(',')
        ->check(numberIn(1, 50'000'000, true))
        ->type_name("N,...")
        ->default_str("100000,1000000,2000000");
    addDeviceOption(*g, o->device);
    addQuietOption(*g);
    const Action passes = addPassesBenchCommand(*bench);
    const Action accuracy = addAccuracyBenchCommand(*bench);
    const Action lod = addLodBenchCommand(*bench);
    const Action motion = addMotionBenchCommand(*bench);
    return [o, g, bench, passes, accuracy, lod, motion] {
        if (g->parsed()) return runGBufferBench(*o);
        if (bench->got_subcommand("lod")) return lod();
        if (bench->got_subcommand("motion")) return motion();
        return bench->got_subcommand("accuracy") ? accuracy() : passes();
    };
}

} // namespace semshade::cli
