// semshade bench passes: what each pass of a full frame costs, as medians of >= 5 frames at
// 1280×720 and 1920×1080, beside the machine's own copy bandwidth and FMA throughput measured
// in the same run; and the semantic test's overhead, measured by alternating the semantic
// and the plain (region test off) occlusion kernel in one run. The G-buffer is split into
// host work and its three kernels; sample rates count the samples the occlusion kernel takes
// (2 radii × samples per surface pixel; background pixels take none).
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "cl/Context.hpp"
#include "render/Renderer.hpp"
#include "render/Roofline.hpp"
#include "scene/SceneSource.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

namespace semshade::cli {
namespace {

struct PassesOptions {
    std::string device;
    std::string scene = "builtin:spheres?atoms=300000";
    std::vector<std::string> sizes = {"1280x720", "1920x1080"}; ///< WxH, checked by sizeWxH
    int runs = 7;
    double distance = 0.0;
    SettingsFlags shading; ///< --preset, --quality, --shading, parameter flags
};

// Per pass, plus "gbuffer:host" and "gbuffer:KERNEL" rows that split the G-buffer.
std::map<std::string, double> medianPassMs(Renderer& r, const Camera& cam, const FrameSize& size, int runs) {
    std::map<std::string, std::vector<double>> samples;
    for (int i = 0; i < runs + 1; ++i) {
        const FrameStats st = r.render(cam, size);
        if (i == 0) continue; // first frame compiles kernels for their work-group sizes
        double total = 0.0;
        for (const auto& p : st.passes) {
            samples[p.pass].push_back(p.deviceMs);
            total += p.deviceMs;
        }
        samples["(total)"].push_back(total);
        samples[std::string(GBufferPass::kName) + ":host"].push_back(st.gbuffer.hostMs);
        std::map<std::string, double> kernels;
        for (const auto& l : r.context().launches())
            if (l.pass == GBufferPass::kName) kernels[l.kernel] += cl::Context::milliseconds(l);
        for (const auto& [k, ms] : kernels)
            samples[std::string(GBufferPass::kName) + ":" + k].push_back(ms);
    }
    std::map<std::string, double> out;
    for (auto& [k, v] : samples)
        out[k] = median(v);
    return out;
}

// Pixels of the last frame whose depth holds a surface (the G-buffer writes 0 elsewhere).
double surfacePixels(Renderer& r) {
    const io::Image depth = r.readAov("depth");
    return double(std::count_if(depth.floats.begin(), depth.floats.end(), [](float z) { return z > 0.0f; }));
}

int runPassesBench(const PassesOptions& o) {
    if (o.runs < 5) throw UsageError("--runs must be at least 5");
    cl::Context ctx(cl::selectDevice(o.device));
    ctx.setProgress(&progress());
    const Scene scene = loadSceneReporting(o.scene);
    std::printf("device: %s | %s\nscene: %s (%llu atoms)\n", ctx.device().platformName.c_str(),
                ctx.device().name.c_str(), o.scene.c_str(),
                static_cast<unsigned long long>(scene.atomCount()));
    const Roofline roof = measureRoofline(ctx);
    std::printf("roofline: copy %.1f GB/s, FP32 FMA %.0f GFLOP/s (medians of 7)\n\n", roof.copyGBs,
                roof.fmaGflops);
    Renderer r(ctx, scene);
    for (const std::string& item : o.sizes) {
        const auto [w, h] = sideLengths(item);
        CameraSpec spec;
        if (o.distance > 0) spec.distance = o.distance;
        const Camera cam = makeCamera(scene, spec, w, h);
        const FrameSize size = FrameSize::of(w, h);
        const Settings base = settingsFrom(o.shading);
        r.setSettings(base);
        const auto ms = medianPassMs(r, cam, size, o.runs);
        const Settings& s = r.settings();
        const double pixels = double(w) * h;
        const double surface = surfacePixels(r);
        // Bytes a pass must at least touch once (planar float buffers it reads + writes):
        // a lower bound, so the bandwidth fraction is an upper bound on efficiency's gap.
        const std::map<std::string, double> words = {{"regions", 4 + 4},
                                                     {"occlusion", 6 + 4},
                                                     {"bounce", 6 + 3},
                                                     {"shadow", 3 + 1},
                                                     {"blur-occlusion", 2 * (4 + 4) + 4},
                                                     {"blur-bounce", 2 * (3 + 3) + 4},
                                                     {"blur-shadow", 2 * (1 + 1) + 4},
                                                     {"composite", 9 + 4}};
        std::printf("%dx%d, %d runs, median device ms per pass (%.1f %% of pixels show a surface):\n", w, h,
                    o.runs, 100.0 * surface / pixels);
        std::printf("  %-16s %9s %12s %14s\n", "pass", "ms", "GB/s (frac)", "Msamples/s");
        for (const auto& [pass, t] : ms) {
            std::string gb = "", rate = "";
            char buf[64];
            if (auto it = words.find(pass); it != words.end()) {
                const double gbs = it->second * 4.0 * pixels / (t * 1e-3) / 1e9;
                std::snprintf(buf, sizeof buf, "%.1f (%.2f)", gbs, gbs / roof.copyGBs);
                gb = buf;
            }
            if (pass == "occlusion") {
                std::snprintf(buf, sizeof buf, "%.0f", surface * s.samples * 2 / (t * 1e-3) / 1e6);
                rate = buf;
            }
            // G-buffer parts ("gbuffer:gbuffer_shade") print indented under it, as "  shade".
            std::string name = pass;
            if (const size_t colon = name.find(':'); colon != std::string::npos) {
                name = name.substr(colon + 1);
                if (name.rfind("gbuffer_", 0) == 0) name = name.substr(8);
                name = "  " + name;
            }
            std::printf("  %-16s %9.2f %12s %14s\n", name.c_str(), t, gb.c_str(), rate.c_str());
        }
        // Semantic overhead: the occlusion kernel with and without the region test, alternated.
        // Between two level thresholds the semantic kernel evaluates both levels in one sample
        // loop (the blend); a third setting, the nearer level alone, then separates the region
        // test's own cost from the blend's.
        Settings semanticSettings = base, plainSettings = base, oneLevelSettings = base;
        semanticSettings.mode = oneLevelSettings.mode = ShadingMode::Semantic;
        plainSettings.mode = ShadingMode::Ssdo;
        r.setSettings(semanticSettings);
        const LevelSelection sel = r.render(cam, size).levels;
        const bool blended = sel.twoLevels();
        oneLevelSettings.levels = {sel.levelK};
        oneLevelSettings.thresholds.clear();
        std::vector<const Settings*> settings = {&semanticSettings, &plainSettings};
        if (blended) settings.push_back(&oneLevelSettings);
        std::vector<std::vector<double>> occlusionMs(settings.size());
        for (int i = 0; i < int(settings.size()) * (o.runs + 1); ++i) {
            const size_t which = size_t(i) % settings.size();
            r.setSettings(*settings[which]);
            const FrameStats st = r.render(cam, size);
            if (i < int(settings.size())) continue; // each setting's first frame compiles its kernel
            for (const auto& p : st.passes)
                if (p.pass == "occlusion") occlusionMs[which].push_back(p.deviceMs);
        }
        const double sem = median(occlusionMs[0]), plain = median(occlusionMs[1]);
        std::printf("  semantic overhead (occlusion semantic / region test off): %.3f  (%.2f / %.2f ms)\n",
                    sem / plain, sem, plain);
        if (blended) {
            const double one = median(occlusionMs[2]);
            std::printf("    levels %d and %d blended (t = %.2f) in one sample loop; level %d alone: %.3f "
                        "(%.2f ms)\n",
                        sel.levelK, sel.levelK1, sel.t, sel.levelK, one / plain, one);
        }
        std::printf("\n");
    }
    std::printf("peak host memory: %.1f MB\n", double(peakHostBytes()) / 1e6);
    return 0;
}

} // namespace

Action addPassesBenchCommand(CLI::App& bench) {
    auto o = std::make_shared<PassesOptions>();
    CLI::App* p =
        bench.add_subcommand("passes", "Per-pass median ms of full frames, roofline, semantic overhead");
    p->add_option("--scene", o->scene, kSceneSpecHelp)->capture_default_str();
    p->add_option("--sizes", o->sizes, "Comma-separated WIDTHxHEIGHT list")
        ->delimiter(',')
        ->check(sizeWxH(1, 16384))
        ->type_name("WxH,...")
        ->default_str("1280x720,1920x1080");
    p->add_option("--runs", o->runs, "Timed frames per size (>= 5)")->capture_default_str();
    p->add_option("--distance", o->distance, "Camera distance in Å (default: frame the scene)");
    addSettingsOptions(*p, o->shading);
    addDeviceOption(*p, o->device);
    addQuietOption(*p);
    return [o] { return runPassesBench(*o); };
}

} // namespace semshade::cli
