// semshade bench lod: what level of detail saves at the paper's four zoom stages (the
// hiv-zoom-N presets and their stageN bookmarks). LOD off and on frames alternate in one run,
// so both see the same machine load; each line is the median of >= 5 frames per setting,
// with the G-buffer split into host work and its three kernels to show what bounds it.
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "ZoomStages.hpp"
#include "cl/Context.hpp"
#include "preset/Preset.hpp"
#include "render/Renderer.hpp"
#include "render/Roofline.hpp"
#include "scene/SceneSource.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

namespace semshade::cli {
namespace {

struct LodBenchOptions {
    std::string device;
    std::string scene = "builtin:hiv";
    int width = 1280, height = 720;
    int runs = 7;
    std::string quality = "medium";
    double lodPixels = 0.0; ///< 0: the presets' value
};

struct FrameSample {
    double host = 0, transform = 0, fill = 0, shade = 0, gbuffer = 0, frame = 0, wall = 0;
};

FrameSample sampleOf(const FrameStats& st, cl::Context& ctx) {
    FrameSample f;
    f.host = st.gbuffer.hostMs;
    f.wall = st.wallMs;
    for (const auto& p : st.passes) {
        f.frame += p.deviceMs;
        if (p.pass == GBufferPass::kName) f.gbuffer += p.deviceMs;
    }
    for (const auto& l : ctx.launches()) {
        if (l.pass != GBufferPass::kName) continue;
        const double ms = cl::Context::milliseconds(l);
        if (l.kernel == "gbuffer_transform_count")
            f.transform += ms;
        else if (l.kernel == "gbuffer_bin_fill")
            f.fill += ms;
        else if (l.kernel == "gbuffer_shade")
            f.shade += ms;
    }
    return f;
}

FrameSample medians(const std::vector<FrameSample>& v) {
    const auto m = [&](double FrameSample::*field) {
        std::vector<double> x;
        for (const auto& s : v)
            x.push_back(s.*field);
        return median(x);
    };
    FrameSample f;
    f.host = m(&FrameSample::host);
    f.transform = m(&FrameSample::transform);
    f.fill = m(&FrameSample::fill);
    f.shade = m(&FrameSample::shade);
    f.gbuffer = m(&FrameSample::gbuffer);
    f.frame = m(&FrameSample::frame);
    f.wall = m(&FrameSample::wall);
    return f;
}

int runLodBench(const LodBenchOptions& o) {
    if (o.runs < 5) throw UsageError("--runs must be at least 5 (medians of fewer runs mislead)");
    const Quality quality = parseQuality(o.quality);
    std::vector<ZoomStage> stages;
    for (int stage = 1; stage <= 4; ++stage) {
        stages.push_back(loadZoomStage(stage));
        Settings& s = stages.back().settings;
        applyQuality(s, quality);
        if (o.lodPixels > 0) s.lodPixels = float(o.lodPixels);
    }
    cl::Context ctx(cl::selectDevice(o.device));
    ctx.setProgress(&progress());
    const auto loadStart = std::chrono::steady_clock::now();
    const Scene scene = loadSceneReporting(o.scene);
    const double loadMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - loadStart).count();
    std::printf("device: %s | %s\n", ctx.device().platformName.c_str(), ctx.device().name.c_str());
    const Roofline roof = measureRoofline(ctx);
    std::printf("roofline: copy %.1f GB/s, FP32 FMA %.0f GFLOP/s (medians of 7)\n", roof.copyGBs,
                roof.fmaGflops);
    Renderer r(ctx, scene);
    size_t coarse = 0;
    for (const auto& t : r.gbufferPass().lodLevels())
        for (const auto& l : t.levels)
            coarse += l.spheres.size();
    std::printf("scene: %s (%llu atoms, %zu templates) loaded in %.0f ms; LOD levels built in %.0f ms "
                "(%zu coarse spheres)\n",
                o.scene.c_str(), static_cast<unsigned long long>(scene.atomCount()), scene.templates.size(),
                loadMs, r.gbufferPass().lodBuildMs(), coarse);
    std::printf("%dx%d, quality %s, LOD off and on alternated, medians of %d frames each; ms\n", o.width,
                o.height, o.quality.c_str(), o.runs);
    std::printf("%-7s %7s %-4s %9s %9s %-23s %7s %7s %7s %7s %8s %8s %8s\n", "stage", "dist", "lod",
                "spheres", "bins", "instances L0/L1/L2/L3", "host", "xform", "fill", "shade", "gbuffer",
                "frame", "wall");
    const FrameSize size = FrameSize::of(o.width, o.height);
    for (const ZoomStage& stage : stages) {
        const Settings& base = stage.settings;
        const std::string& mark = stage.name;
        const double distance = *stage.camera.distance;
        const Camera cam = makeCamera(scene, stage.camera, o.width, o.height);
        Settings on = base, off = base;
        on.lodEnabled = true;
        off.lodEnabled = false;
        std::vector<FrameSample> samples[2];
        FrameStats last[2];
        for (int i = 0; i < 2 * (o.runs + 1); ++i) {
            const int lod = i % 2;
            r.setSettings(lod ? on : off);
            last[lod] = r.render(cam, size);
            if (i < 2) continue; // first frame of each: kernel builds for its sizes
            samples[lod].push_back(sampleOf(last[lod], ctx));
        }
        FrameSample m[2] = {medians(samples[0]), medians(samples[1])};
        for (int lod = 0; lod < 2; ++lod) {
            const GBufferStats& g = last[lod].gbuffer;
            char levels[64];
            std::snprintf(levels, sizeof levels, "%zu/%zu/%zu/%zu", g.instancesAtLevel[0],
                          g.instancesAtLevel[1], g.instancesAtLevel[2], g.instancesAtLevel[3]);
            std::printf("%-7s %7.0f %-4s %9llu %9zu %-23s %7.2f %7.2f %7.2f %7.2f %8.2f %8.2f %8.2f\n",
                        mark.c_str(), distance, lod ? "on" : "off",
                        static_cast<unsigned long long>(g.visibleAtoms), g.binEntries, levels, m[lod].host,
                        m[lod].transform, m[lod].fill, m[lod].shade, m[lod].gbuffer, m[lod].frame,
                        m[lod].wall);
        }
        std::printf("%-7s %7s %-4s  LOD on / off: G-buffer %.3f, frame %.3f, wall %.3f%s\n", "", "", "",
                    m[1].gbuffer / m[0].gbuffer, m[1].frame / m[0].frame, m[1].wall / m[0].wall,
                    last[1].gbuffer.instancesAtLevel[0] == last[1].gbuffer.visibleInstances
                        ? "  (atoms only: the atom level is active or nothing is small enough)"
                        : "");
    }
    std::printf("peak host memory: %.1f MB\n", double(peakHostBytes()) / 1e6);
    return 0;
}

} // namespace

Action addLodBenchCommand(CLI::App& bench) {
    auto o = std::make_shared<LodBenchOptions>();
    CLI::App* c = bench.add_subcommand(
        "lod",
        "LOD off vs on at the four zoom stages (hiv-zoom-1..4, bookmarks stage1..4): G-buffer and frame ms");
    c->add_option("--scene", o->scene, kSceneSpecHelp)->capture_default_str();
    c->add_option("--width", o->width, "Image width in pixels")->capture_default_str();
    c->add_option("--height", o->height, "Image height in pixels")->capture_default_str();
    c->add_option("--runs", o->runs, "Timed frames per stage and setting (>= 5)")->capture_default_str();
    c->add_option("--quality", o->quality, "Quality level")
        ->type_name("{low|medium|high|ultra}")
        ->check(CLI::IsMember(enumNameStrings<Quality>()))
        ->capture_default_str();
    c->add_option("--lod-pixels", o->lodPixels, "Override lod.pixels of the presets (px)");
    addDeviceOption(*c, o->device);
    addQuietOption(*c);
    return [o] { return runLodBench(*o); };
}

} // namespace semshade::cli
