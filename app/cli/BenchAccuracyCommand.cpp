// semshade bench accuracy: what accuracy costs in time. For each view (the HIV scene at the
// four zoom stages of the paper's Fig. 1/5 and a hard grazing view) it traces an object-space
// ground truth (core/reference) once, renders a converged screen-space frame (many sample
// sets averaged, no blur) once, then times every configuration of the knobs (≥ 5 frames,
// median device ms per pass and in total) and measures its error against both: RMSE and MAE
// of visibility and of the final display image. Errors against the reference are the whole
// error; against the converged frame they are sampling noise and blur alone, so the difference
// is the screen-space approximation itself. Writes CSV + JSON (atomically); the Pareto plot is
// drawn from the JSON by tests/bench/pareto_plot.py.
#include "AccuracyReference.hpp"
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "ZoomStages.hpp"
#include "cl/Context.hpp"
#include "io/AtomicFile.hpp"
#include "io/OutputSet.hpp"
#include "preset/Preset.hpp"
#include "reference/ReferenceTracer.hpp"
#include "render/Renderer.hpp"
#include "render/Roofline.hpp"
#include "scene/SceneSource.hpp"
#include "shared/gbuffer_types.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

namespace semshade::cli {
namespace {

struct AccuracyOptions {
    std::string device;
    std::string scene = "builtin:hiv";
    std::vector<std::string> views = {"stage1", "stage2", "stage3", "stage4", "hard"}; ///< checked by oneOf
    int width = 480, height = 270;
    int runs = 5;
    int referenceRays = 1024;
    std::string referenceMode = "matched";
    int convergedFrames = 32; ///< × 64 samples per radius
    int threads = 0;
    std::string out = "build/accuracy";
    std::string referenceCache; ///< directory; empty: trace every time
    bool quick = false;
};

// A view: a shipped preset and either its bookmark or an explicit camera.
struct View {
    std::string name, preset;
    CameraSpec camera;
};

std::vector<View> parseViews(const std::vector<std::string>& names) {
    std::vector<View> out;
    for (const std::string& name : names) {
        if (name.size() == 6 && name.rfind("stage", 0) == 0 && name[5] >= '1' && name[5] <= '4') {
            const ZoomStage z = loadZoomStage(name[5] - '0');
            out.push_back(View{z.name, z.preset, z.camera});
        } else if (name == "hard") {
            // Grazing and deep: inside the virion at the molecule stage, looking almost along
            // the cut plane across the capsid and genome (crevices between packed molecules).
            View v{name, "hiv-zoom-4", {}};
            v.camera.distance = 420.0;
            v.camera.viewDir = glm::normalize(glm::dvec3(1.0, -0.12, -0.18));
            out.push_back(v);
        } else {
            throw std::logic_error("parseViews: '" + name + "' did not pass --views' validator");
        }
    }
    if (out.empty()) throw UsageError("--views: no view given");
    return out;
}

// One point of the sweep: a family (which knob it varies), a name and how it changes the base.
struct Config {
    std::string family, name;
    std::function<void(Settings&)> apply;
    double scale = 1.0;
    std::string quality; ///< set for the quality levels
};

std::vector<Config> sweep(bool quick) {
    std::vector<Config> c;
    const auto add = [&](std::string family, std::string name, std::function<void(Settings&)> f,
                         double scale = 1.0, std::string quality = "") {
        c.push_back({family, name, f, scale, quality});
    };
    for (const std::string& q : enumNameStrings<Quality>())
        add(
            "quality", q, [q](Settings& s) { applyQuality(s, parseQuality(q)); }, 1.0, q);
    const std::vector<int> samples =
        quick ? std::vector<int>{2, 8} : std::vector<int>{1, 2, 4, 8, 16, 32, 64};
    for (int n : samples)
        add("samples", "samples=" + std::to_string(n), [n](Settings& s) { s.samples = n; });
    if (quick) return c;
    for (int n : {4, 16}) {
        add("halton", "random,samples=" + std::to_string(n),
            [n](Settings& s) { s.samples = n, s.halton = false; });
        add("rotation", "no-rotation,samples=" + std::to_string(n),
            [n](Settings& s) { s.samples = n, s.pixelRotation = false; });
    }
    for (int r : {0, 2, 4, 6, 8})
        add("blur", "blur=" + std::to_string(r), [r](Settings& s) { s.occlusionBlurRadius = r; });
    for (int n : {8, 16, 32, 64, 128})
        add("shadow", "shadow-steps=" + std::to_string(n), [n](Settings& s) { s.shadowSteps = n; });
    for (double k : {0.5, 0.75})
        add(
            "scale", "scale=" + std::to_string(k).substr(0, 4), [](Settings&) {}, k);
    // Samples × blur: the grid the quality levels are chosen from.
    for (int n : {2, 4, 8, 16, 32})
        for (int r : {2, 4, 6})
            add("grid", "samples=" + std::to_string(n) + ",blur=" + std::to_string(r),
                [n, r](Settings& s) { s.samples = n, s.occlusionBlurRadius = r; });
    return c;
}

// The display image (RGB in [0, 1]) of the view composited with the given occlusion (RGBV
// interleaved) and shadow images in place of the renderer's own effects, unblurred.
std::vector<float> compositeDisplay(Renderer& r, const Camera& cam, const FrameSize& fs, const Settings& s,
                                    const std::vector<float>& occlusionRgbv,
                                    const std::vector<float>& shadow) {
    const auto image = [&](std::vector<std::string> channels, const std::vector<float>& floats) {
        io::Image img;
        img.width = fs.width;
        img.height = fs.height;
        img.channels = std::move(channels);
        img.floats = floats;
        return img;
    };
    r.setSettings(s);
    r.render(cam, fs, {"final"}, 0,
             {{"occlusion", image({"R", "G", "B", "visibility"}, occlusionRgbv)},
              {"shadow", image({"Y"}, shadow)}});
    return r.readAov("final").floats;
}

// The screen-space estimate with its sampling noise averaged away: `frames` refined frames
// of 64 samples per radius (consecutive Halton runs, frameIndex 0..frames−1) and 256 shadow
// steps, no blur. Returns RGBV and shadow, interleaved.
void convergedScreenSpace(Renderer& r, const Camera& cam, const FrameSize& fs, const Settings& base,
                          int frames, std::vector<float>& rgbv, std::vector<float>& shadow) {
    Settings s = base;
    s.samples = 64;
    s.shadowSteps = 256;
    s.occlusionBlurRadius = s.bounceBlurRadius = s.shadowBlurRadius = 0;
    r.setSettings(s);
    ProgressiveOptions until;
    until.maxFrames = until.minFrames = frames;
    until.tolerance = -1.0; // never stop before `frames`
    for (int f = 0; f < frames; ++f)
        r.refine(cam, fs, {"occlusion", "shadow"}, until);
    rgbv = r.readAov("occlusion").floats;
    shadow = r.readAov("shadow").floats;
}

// What one run shares across its views: inputs, the tracer and renderer, and the growing tables.
struct BenchRun {
    const AccuracyOptions& o;
    ReferenceMode mode;
    const Scene& scene;
    ReferenceTracer& tracer;
    Renderer& renderer;
    const std::vector<Config>& configs;
    nlohmann::json views = nlohmann::json::array(), rows = nlohmann::json::array();
    std::string csv;
};

// A view's two targets: the reference, and the converged screen-space frame; the pixels both cover.
struct ViewTargets {
    Target ref, conv;
    std::vector<uint8_t> mask;
};

ViewTargets measureTargets(BenchRun& b, const View& view, const Settings& base, const std::string& tag) {
    const AccuracyOptions& o = b.o;
    const Camera cam = makeCamera(b.scene, view.camera, o.width, o.height);
    const FrameSize full = FrameSize::of(o.width, o.height);
    ReferenceRequest request{o.scene,         view.name, view.camera, o.width,          o.height,
                             o.referenceRays, o.threads, b.mode,      o.referenceCache, tag};
    const ReferenceFrame ref = referenceFor(b.tracer, cam, base, request);

    ViewTargets t;
    b.renderer.setSettings(base);
    b.renderer.render(cam, full, {"id"});
    const io::Image ids = b.renderer.readAov("id");
    t.mask.resize(ref.surface.size());
    size_t maskCount = 0;
    for (size_t i = 0; i < t.mask.size(); ++i) {
        t.mask[i] = ref.surface[i] && ids.uints[2 * i] != SEMSHADE_BACKGROUND;
        maskCount += t.mask[i];
    }
    const size_t n = ref.surface.size();
    std::vector<float> refRgbv(4 * n);
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c)
            refRgbv[4 * i + c] = ref.occlusionRgb[3 * i + c];
        refRgbv[4 * i + 3] = ref.visibility[i];
    }
    t.ref = {ref.visibility, compositeDisplay(b.renderer, cam, full, base, refRgbv, ref.shadow)};

    ProgressStep converging = progress().step(tag + " converged screen space");
    std::vector<float> convRgbv, convShadow;
    convergedScreenSpace(b.renderer, cam, full, base, o.convergedFrames, convRgbv, convShadow);
    t.conv.vis.resize(n);
    for (size_t i = 0; i < n; ++i)
        t.conv.vis[i] = convRgbv[4 * i + 3];
    t.conv.rgb = compositeDisplay(b.renderer, cam, full, base, convRgbv, convShadow);
    const Errors convVsRef = compare(t.conv, t.ref, t.mask);
    converging.done();
    std::printf("%s: reference %.1f s (mean standard error %.4f, max %.4f, %zu pixels); converged screen "
                "space vs reference: visibility RMSE %.4f, image RMSE %.4f\n",
                view.name.c_str(), ref.seconds, ref.meanError(), ref.maxError(), maskCount, convVsRef.visRmse,
                convVsRef.imgRmse);
    b.views.push_back({{"view", view.name},
                       {"preset", view.preset},
                       {"distance", cam.distance},
                       {"reference_seconds", ref.seconds},
                       {"reference_mean_standard_error", ref.meanError()},
                       {"reference_max_standard_error", ref.maxError()},
                       {"pixels", maskCount},
                       {"converged_vs_reference", errorsJson(convVsRef)}});
    return t;
}

// One configuration at one view: median device ms per pass over o.runs frames (after a
// warm-up frame that compiles kernels for new options), and its errors against both targets.
void measureConfig(BenchRun& b, const View& view, const Settings& base, const ViewTargets& t,
                   const Config& c) {
    const AccuracyOptions& o = b.o;
    Settings s = base;
    c.apply(s);
    b.renderer.setSettings(s);
    const int sw = std::max(1, int(std::lround(o.width * c.scale)));
    const int sh = std::max(1, int(std::lround(o.height * c.scale)));
    const Camera camS = makeCamera(b.scene, view.camera, sw, sh);
    const FrameSize fs = FrameSize::of(sw, sh);
    std::map<std::string, std::vector<double>> ms;
    for (int run = 0; run <= o.runs; ++run) {
        const FrameStats st =
            b.renderer.render(camS, fs,
                              run == o.runs ? std::vector<std::string>{"occlusion-blurred", "final"}
                                            : std::vector<std::string>{});
        if (run == 0) continue;
        double total = 0;
        for (const auto& p : st.passes)
            ms[p.pass].push_back(p.deviceMs), total += p.deviceMs;
        ms["(total)"].push_back(total);
    }
    const io::Image occImg = b.renderer.readAov("occlusion-blurred"), fin = b.renderer.readAov("final");
    std::vector<float> vis(size_t(sw) * sh);
    for (size_t i = 0; i < vis.size(); ++i)
        vis[i] = occImg.floats[4 * i + 3];
    const Target got{resample(vis, sw, sh, 1, o.width, o.height),
                     resample(fin.floats, sw, sh, 3, o.width, o.height)};
    const Errors er = compare(got, t.ref, t.mask), ec = compare(got, t.conv, t.mask);
    nlohmann::json passMs;
    for (auto& [p, v] : ms)
        passMs[p] = median(v);
    const auto passOr0 = [&](const char* p) { return passMs.contains(p) ? passMs[p].get<double>() : 0.0; };
    b.rows.push_back({{"view", view.name},
                      {"family", c.family},
                      {"config", c.name},
                      {"quality", c.quality},
                      {"samples", s.samples},
                      {"halton", s.halton},
                      {"rotation", s.pixelRotation},
                      {"blur", s.occlusionBlurRadius},
                      {"shadow_steps", s.shadowSteps},
                      {"scale", c.scale},
                      {"ms_total", passOr0("(total)")},
                      {"ms_passes", passMs},
                      {"vs_reference", errorsJson(er)},
                      {"vs_converged", errorsJson(ec)}});
    char line[1024];
    std::snprintf(line, sizeof line,
                  "%s,%s,%s,%s,%d,%d,%d,%d,%d,%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.5f,%.5f,%.5f,%.5f,"
                  "%.5f,%.5f,%.5f,%.5f\n",
                  view.name.c_str(), c.family.c_str(), c.name.c_str(), c.quality.c_str(), s.samples,
                  int(s.halton), int(s.pixelRotation), s.occlusionBlurRadius, s.shadowSteps, c.scale,
                  passOr0("(total)"), passOr0("gbuffer"), passOr0("occlusion"), passOr0("blur-occlusion"),
                  passOr0("shadow"), passOr0("blur-shadow"), passOr0("composite"), er.visRmse, er.visMae,
                  er.imgRmse, er.imgMae, ec.visRmse, ec.visMae, ec.imgRmse, ec.imgMae);
    b.csv += line;
}

// Mean ms and mean errors per configuration over the views, in sweep order (printed and returned).
nlohmann::json summarize(const BenchRun& b, size_t viewCount) {
    std::printf(
        "\nmean over %zu views (ms: median device ms of %d frames; errors vs the reference | vs converged "
        "screen space):\n",
        viewCount, b.o.runs);
    std::printf("  %-22s %9s %9s %9s %9s | %9s %9s\n", "config", "ms", "vis rmse", "vis mae", "img rmse",
                "vis rmse", "img rmse");
    nlohmann::json summary = nlohmann::json::array();
    for (const Config& c : b.configs) {
        double msSum = 0, e[6] = {0, 0, 0, 0, 0, 0};
        int k = 0;
        for (const auto& r : b.rows)
            if (r["config"] == c.name) {
                msSum += r["ms_total"].get<double>();
                e[0] += r["vs_reference"]["visibility_rmse"].get<double>();
                e[1] += r["vs_reference"]["visibility_mae"].get<double>();
                e[2] += r["vs_reference"]["image_rmse"].get<double>();
                e[3] += r["vs_reference"]["image_mae"].get<double>();
                e[4] += r["vs_converged"]["visibility_rmse"].get<double>();
                e[5] += r["vs_converged"]["image_rmse"].get<double>();
                ++k;
            }
        for (double& x : e)
            x /= k;
        std::printf("  %-22s %9.2f %9.4f %9.4f %9.4f | %9.4f %9.4f\n", c.name.c_str(), msSum / k, e[0], e[1],
                    e[2], e[4], e[5]);
        summary.push_back({{"config", c.name},
                           {"family", c.family},
                           {"quality", c.quality},
                           {"ms_total", msSum / k},
                           {"vs_reference",
                            {{"visibility_rmse", e[0]},
                             {"visibility_mae", e[1]},
                             {"image_rmse", e[2]},
                             {"image_mae", e[3]}}},
                           {"vs_converged", {{"visibility_rmse", e[4]}, {"image_rmse", e[5]}}}});
    }
    return summary;
}

int runAccuracyBench(AccuracyOptions o) {
    if (o.quick) {
        o.width = std::min(o.width, 160);
        o.height = std::min(o.height, 90);
        o.referenceRays = std::min(o.referenceRays, 64);
        o.convergedFrames = std::min(o.convergedFrames, 4);
    }
    if (o.runs < 5) throw UsageError("--runs must be at least 5 (medians of fewer runs mislead)");
    if (o.width < 16 || o.height < 16 || o.width > 4096 || o.height > 4096)
        throw UsageError("--width/--height must lie in 16..4096");
    if (o.referenceRays < 16) throw UsageError("--reference-rays must be at least 16");
    if (o.convergedFrames < 1) throw UsageError("--converged-frames must be at least 1");
    const ReferenceMode refMode = parseReferenceMode(o.referenceMode);
    const std::vector<View> views = parseViews(o.views);
    const std::filesystem::path csvPath = o.out + ".csv", jsonPath = o.out + ".json";
    io::checkWritableTarget(csvPath);
    io::checkWritableTarget(jsonPath);

    cl::Context ctx(cl::selectDevice(o.device));
    ctx.setProgress(&progress());
    const Scene scene = loadSceneReporting(o.scene);
    scene.validate();
    std::printf("device: %s | %s\nscene: %s (%llu atoms)\n", ctx.device().platformName.c_str(),
                ctx.device().name.c_str(), o.scene.c_str(),
                static_cast<unsigned long long>(scene.atomCount()));
    const Roofline roof = measureRoofline(ctx);
    std::printf("roofline: copy %.1f GB/s, FP32 FMA %.0f GFLOP/s (medians of 7)\n", roof.copyGBs,
                roof.fmaGflops);
    std::printf("%dx%d, reference: %s, %d rays per pixel and radius; converged: %d x 64 samples per radius\n",
                o.width, o.height, toString(refMode), o.referenceRays, o.convergedFrames);
    const auto t0 = std::chrono::steady_clock::now();
    ReferenceTracer tracer(scene);
    Renderer renderer(ctx, scene);
    const std::vector<Config> configs = sweep(o.quick);

    nlohmann::json root;
    root["device"] = ctx.device().platformName + " | " + ctx.device().name;
    root["scene"] = o.scene;
    root["width"] = o.width;
    root["height"] = o.height;
    root["runs"] = o.runs;
    root["roofline"] = {{"copy_gbs", roof.copyGBs}, {"fma_gflops", roof.fmaGflops}};
    root["reference"] = {{"mode", toString(refMode)}, {"rays", o.referenceRays}};
    root["converged_frames"] = o.convergedFrames;
    root["note"] = "bounce strength 0 in every configuration and reference (the reference traces no bounce)";
    BenchRun b{o,
               refMode,
               scene,
               tracer,
               renderer,
               configs,
               nlohmann::json::array(),
               nlohmann::json::array(),
               "view,family,config,quality,samples,halton,rotation,blur,shadow_steps,scale,ms_total,"
               "ms_gbuffer,ms_occlusion,ms_blur_occlusion,ms_shadow,ms_blur_shadow,ms_composite,"
               "ref_vis_rmse,ref_vis_mae,ref_img_rmse,ref_img_mae,conv_vis_rmse,conv_vis_mae,conv_img_rmse,"
               "conv_img_mae\n"};

    for (size_t vi = 0; vi < views.size(); ++vi) {
        const View& view = views[vi];
        Settings base = loadPreset(shippedPresetPath(view.preset));
        base.bounceStrength = 0.0f;
        // The reference traces atoms: the G-buffer draws atoms too, so the errors measured
        // are the screen-space approximation's, not level of detail's (bench lod, lod_test).
        base.lodEnabled = false;
        applyQuality(base, Quality::Medium);
        const std::string tag =
            "[" + std::to_string(vi + 1) + "/" + std::to_string(views.size()) + "] " + view.name;
        const ViewTargets targets = measureTargets(b, view, base, tag);
        ProgressStep sweeping = progress().step(tag + " configurations", configs.size(), "configurations");
        for (size_t ci = 0; ci < configs.size(); ++ci, sweeping.advance())
            measureConfig(b, view, base, targets, configs[ci]);
        sweeping.done();
    }
    const nlohmann::json summary = summarize(b, views.size());
    root["views"] = b.views;
    root["configs"] = b.rows;
    root["summary"] = summary;
    root["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Both or neither: a CSV without its JSON (or the old JSON) would describe another run.
    io::OutputSet staged;
    staged.stageText(csvPath, b.csv);
    staged.stageText(jsonPath, root.dump(1) + "\n");
    staged.commit();
    std::printf("wrote %s and %s (%.0f s)\n", csvPath.string().c_str(), jsonPath.string().c_str(),
                root["seconds"].get<double>());
    return 0;
}

} // namespace

Action addAccuracyBenchCommand(CLI::App& bench) {
    auto o = std::make_shared<AccuracyOptions>();
    CLI::App* a =
        bench.add_subcommand("accuracy", "Error vs time: knob sweep against an object-space ground truth");
    a->add_option("--scene", o->scene, kSceneSpecHelp)->capture_default_str();
    a->add_option("--views", o->views, "Comma-separated views: stage1..stage4 (hiv-zoom-N bookmarks), hard")
        ->delimiter(',')
        ->check(oneOf({"stage1", "stage2", "stage3", "stage4", "hard"}, "view"))
        ->type_name("VIEW,...")
        ->default_str("stage1,stage2,stage3,stage4,hard");
    a->add_option("--width", o->width, "Image width (reference and scale-1 renders)")->capture_default_str();
    a->add_option("--height", o->height, "Image height")->capture_default_str();
    a->add_option("--runs", o->runs, "Timed frames per configuration (>= 5)")->capture_default_str();
    a->add_option("--reference-rays", o->referenceRays, "Reference rays per pixel and radius")
        ->capture_default_str();
    a->add_option("--reference-mode", o->referenceMode,
                  "What counts as occlusion in the reference (see README)")
        ->type_name("{matched|hit|unbounded}")
        ->check(CLI::IsMember({"matched", "hit", "unbounded"}))
        ->capture_default_str();
    a->add_option("--converged-frames", o->convergedFrames,
                  "Sample sets (x 64 per radius) of the converged frame")
        ->capture_default_str();
    a->add_option("--threads", o->threads, "Reference tracer threads (0: all)")->capture_default_str();
    a->add_option("--reference-cache", o->referenceCache,
                  "Directory keeping each view's reference (reused when every input matches)");
    a->add_option("--out", o->out, "Output prefix: PREFIX.csv and PREFIX.json")->capture_default_str();
    a->add_flag("--quick", o->quick, "Small run: <= 160x90, 64 reference rays, 6 configurations");
    addDeviceOption(*a, o->device);
    addQuietOption(*a);
    return [o] { return runAccuracyBench(*o); };
}

} // namespace semshade::cli
