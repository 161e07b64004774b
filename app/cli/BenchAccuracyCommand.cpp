// semshade bench accuracy: what accuracy costs in time. For each view (the HIV scene at the
// four zoom stages of the paper's Fig. 1/5 and a hard grazing view) it traces an object-space
// ground truth (core/reference) once, renders a converged screen-space frame (many sample
// sets averaged, no blur) once, then times every configuration of the knobs (≥ 5 frames,
// median device ms per pass and in total) and measures its error against both: RMSE and MAE
// of visibility and of the final display image. Errors against the reference are the whole
// error; against the converged frame they are sampling noise and blur alone, so the difference
// is the screen-space approximation itself. Writes CSV + JSON (atomically); the Pareto plot is
// drawn from the JSON by tests/bench/pareto_plot.py.
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "ZoomStages.hpp"
#include "cl/Context.hpp"
#include "io/AtomicFile.hpp"
#include "io/OutputSet.hpp"
#include "passes/CompositePass.hpp"
#include "passes/LabelRegionsPass.hpp"
#include "passes/OcclusionPass.hpp"
#include "passes/ShadowMarchPass.hpp"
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
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

namespace semshade::cli {
namespace {

struct AccuracyOptions {
    std::string device;
    std::string scene = "builtin:hiv";
    std::string views = "stage1,stage2,stage3,stage4,hard";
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

std::vector<View> parseViews(const std::string& list) {
    std::vector<View> out;
    std::stringstream ss(list);
    for (std::string name; std::getline(ss, name, ',');) {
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
            throw UsageError("--views: '" + name + "' is not one of stage1..stage4, hard");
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

// A W×H target image: visibility and display RGB (sRGB-encoded values in [0, 1]).
struct Target {
    std::vector<float> vis, rgb;
};

struct Errors {
    double visRmse = 0, visMae = 0, imgRmse = 0, imgMae = 0;
};

Errors compare(const Target& a, const Target& b, const std::vector<uint8_t>& mask) {
    Errors e;
    double n = 0;
    for (size_t i = 0; i < mask.size(); ++i) {
        if (!mask[i]) continue;
        const double dv = double(a.vis[i]) - b.vis[i];
        e.visRmse += dv * dv;
        e.visMae += std::abs(dv);
        for (int c = 0; c < 3; ++c) {
            const double d = double(a.rgb[3 * i + c]) - b.rgb[3 * i + c];
            e.imgRmse += d * d / 3;
            e.imgMae += std::abs(d) / 3;
        }
        n += 1;
    }
    if (n > 0) {
        e.visRmse = std::sqrt(e.visRmse / n), e.visMae /= n;
        e.imgRmse = std::sqrt(e.imgRmse / n), e.imgMae /= n;
    }
    return e;
}

// Bilinear resampling of an interleaved image (pixel centres aligned) to W×H.
std::vector<float> resample(const std::vector<float>& src, int sw, int sh, int channels, int W, int H) {
    if (sw == W && sh == H) return src;
    std::vector<float> out(size_t(W) * H * channels);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double fx = std::clamp((x + 0.5) * sw / W - 0.5, 0.0, sw - 1.0);
            const double fy = std::clamp((y + 0.5) * sh / H - 0.5, 0.0, sh - 1.0);
            const int x0 = int(fx), y0 = int(fy), x1 = std::min(x0 + 1, sw - 1),
                      y1 = std::min(y0 + 1, sh - 1);
            const double ax = fx - x0, ay = fy - y0;
            for (int c = 0; c < channels; ++c) {
                const auto at = [&](int xx, int yy) {
                    return double(src[(size_t(yy) * sw + xx) * channels + c]);
                };
                out[(size_t(y) * W + x) * channels + c] =
                    float((1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x1, y0)) +
                          ay * ((1 - ax) * at(x0, y1) + ax * at(x1, y1)));
            }
        }
    return out;
}

// Padded planar device buffer from an interleaved W×H image.
std::vector<float> toPlanes(const std::vector<float>& img, int channels, const FrameSize& fs) {
    std::vector<float> out(fs.plane() * channels, 0.0f);
    for (int y = 0; y < fs.height; ++y)
        for (int x = 0; x < fs.width; ++x)
            for (int c = 0; c < channels; ++c)
                out[c * fs.plane() + size_t(y) * fs.pitch + x] =
                    img[(size_t(y) * fs.width + x) * channels + c];
    return out;
}

// Composite of given occlusion (RGBV interleaved) and shadow images over the renderer's
// current G-buffer, read back as display RGB in [0, 1].
std::vector<float> compositeDisplay(cl::Context& ctx, const GBuffer& g, const Settings& s,
                                    const std::vector<float>& occlusionRgbv,
                                    const std::vector<float>& shadow) {
    const FrameSize& fs = g.size;
    cl::Buffer occ = ctx.createBuffer(4 * fs.plane() * sizeof(float)),
               sh = ctx.createBuffer(fs.plane() * sizeof(float));
    ctx.write(occ, toPlanes(occlusionRgbv, 4, fs));
    ctx.write(sh, toPlanes(shadow, 1, fs));
    CompositePass pass(ctx);
    cl::Buffer composite, display;
    CompositeInputs ci;
    ci.occlusion = &occ;
    ci.shadow = &sh;
    pass.run(g, s, ci, composite, display);
    ctx.finish();
    const auto packed = ctx.read<uint32_t>(display, fs.plane());
    std::vector<float> rgb(size_t(fs.width) * fs.height * 3);
    for (int y = 0; y < fs.height; ++y)
        for (int x = 0; x < fs.width; ++x)
            for (int c = 0; c < 3; ++c)
                rgb[(size_t(y) * fs.width + x) * 3 + c] =
                    float(packed[size_t(y) * fs.pitch + x] >> (8 * c) & 255u) / 255.0f;
    return rgb;
}

// Interleaved W×H images from padded planes.
std::vector<float> fromPlanes(const std::vector<float>& planes, int channels, const FrameSize& fs) {
    std::vector<float> out(size_t(fs.width) * fs.height * channels);
    for (int y = 0; y < fs.height; ++y)
        for (int x = 0; x < fs.width; ++x)
            for (int c = 0; c < channels; ++c)
                out[(size_t(y) * fs.width + x) * channels + c] =
                    planes[c * fs.plane() + size_t(y) * fs.pitch + x];
    return out;
}

// The screen-space estimate with its sampling noise averaged away: `frames` sample sets of 64
// points per radius (consecutive Halton runs, frameIndex 0..frames−1), shadow jitter averaged
// over as many frames of 256 steps, no blur. Returns RGBV and shadow, interleaved.
void convergedScreenSpace(cl::Context& ctx, Renderer& r, const Scene& scene, const Camera& cam,
                          const Settings& base, int frames, std::vector<float>& rgbv,
                          std::vector<float>& shadow) {
    const GBuffer& g = r.gbuffer();
    const FrameSize fs = g.size;
    const LevelSelection sel = r.levels().select(cam.distance);
    LabelRegionsPass label(ctx);
    RegionBuffers rb;
    label.run(scene, r.levels(), sel, resolveRegionFlags(scene, base), g, rb);
    FrameInputs in{g, rb};
    in.view = shaderView(cam, fs);
    in.semantic = base.mode == ShadingMode::Semantic;
    in.twoLevels = in.semantic && sel.twoLevels();
    in.t = in.twoLevels ? sel.t : 0.0f;
    Settings s = base;
    s.samples = 64;
    s.shadowSteps = 256;
    OcclusionPass occ(ctx);
    ShadowMarchPass march(ctx);
    cl::Buffer occBuf, shBuf;
    std::vector<double> sumOcc(4 * fs.plane(), 0.0), sumSh(fs.plane(), 0.0);
    for (int f = 0; f < frames; ++f) {
        in.frameIndex = uint32_t(f);
        occ.run(in, s, occBuf);
        march.run(in, s, shBuf);
        ctx.finish();
        const auto o = ctx.read<float>(occBuf, 4 * fs.plane());
        const auto h = ctx.read<float>(shBuf, fs.plane());
        for (size_t i = 0; i < o.size(); ++i)
            sumOcc[i] += o[i];
        for (size_t i = 0; i < h.size(); ++i)
            sumSh[i] += h[i];
    }
    std::vector<float> o(sumOcc.size()), h(sumSh.size());
    for (size_t i = 0; i < o.size(); ++i)
        o[i] = float(sumOcc[i] / frames);
    for (size_t i = 0; i < h.size(); ++i)
        h[i] = float(sumSh[i] / frames);
    rgbv = fromPlanes(o, 4, fs);
    shadow = fromPlanes(h, 1, fs);
}

// Everything the reference depends on: the sample counts, blur radii and march steps of the
// screen-space passes are reset first, so retuning them keeps the cache valid.
std::string referenceKey(const AccuracyOptions& o, ReferenceMode mode, const View& v, const Settings& base) {
    Settings s = base;
    const Settings defaults;
    s.samples = defaults.samples;
    s.bounceSamples = defaults.bounceSamples;
    s.shadowSteps = defaults.shadowSteps;
    s.occlusionBlurRadius = defaults.occlusionBlurRadius;
    s.bounceBlurRadius = defaults.bounceBlurRadius;
    s.shadowBlurRadius = defaults.shadowBlurRadius;
    char cam[256];
    std::snprintf(cam, sizeof cam, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g",
                  v.camera.distance.value_or(-1.0), v.camera.viewDir.x, v.camera.viewDir.y,
                  v.camera.viewDir.z, v.camera.up.x, v.camera.up.y, v.camera.up.z);
    return "semshade reference 1\n" + o.scene + "\n" + v.name + " " + cam + "\n" + std::to_string(o.width) +
           "x" + std::to_string(o.height) + " " + std::to_string(o.referenceRays) + " " + toString(mode) +
           "\n" + presetToJson(s);
}

template <class T> void appendVector(std::string& out, const std::vector<T>& v) {
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
template <class T> bool readVector(const std::string& in, size_t& at, std::vector<T>& v, size_t n) {
    if (in.size() < at + n * sizeof(T)) return false;
    v.resize(n);
    std::memcpy(v.data(), in.data() + at, n * sizeof(T));
    at += n * sizeof(T);
    return true;
}

// Cache file: the key (length-prefixed), then the frame's arrays; a different key is a miss.
void saveReference(const std::filesystem::path& path, const std::string& key, const ReferenceFrame& f) {
    std::filesystem::create_directories(path.parent_path());
    std::string out;
    const uint64_t header[4] = {key.size(), uint64_t(f.width), uint64_t(f.height), uint64_t(f.rays)};
    out.append(reinterpret_cast<const char*>(header), sizeof header);
    out += key;
    const double seconds = f.seconds;
    out.append(reinterpret_cast<const char*>(&seconds), sizeof seconds);
    appendVector(out, f.surface);
    appendVector(out, f.instance);
    appendVector(out, f.atom);
    appendVector(out, f.depth);
    appendVector(out, f.visibility);
    appendVector(out, f.visibilityError);
    appendVector(out, f.shadow);
    appendVector(out, f.occlusionRgb);
    io::writeFileAtomically(path, out);
}

bool loadReference(const std::filesystem::path& path, const std::string& key, ReferenceFrame& f) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    uint64_t header[4];
    if (data.size() < sizeof header) return false;
    std::memcpy(header, data.data(), sizeof header);
    size_t at = sizeof header;
    if (header[0] != key.size() || data.compare(at, key.size(), key) != 0) return false;
    at += key.size();
    if (data.size() < at + sizeof(double)) return false;
    std::memcpy(&f.seconds, data.data() + at, sizeof(double));
    at += sizeof(double);
    f.width = int(header[1]);
    f.height = int(header[2]);
    f.rays = int(header[3]);
    const size_t n = size_t(f.width) * f.height;
    return readVector(data, at, f.surface, n) && readVector(data, at, f.instance, n) &&
           readVector(data, at, f.atom, n) && readVector(data, at, f.depth, n) &&
           readVector(data, at, f.visibility, n) && readVector(data, at, f.visibilityError, n) &&
           readVector(data, at, f.shadow, n) && readVector(data, at, f.occlusionRgb, 3 * n) &&
           at == data.size();
}

nlohmann::json errorsJson(const Errors& e) {
    return {{"visibility_rmse", e.visRmse},
            {"visibility_mae", e.visMae},
            {"image_rmse", e.imgRmse},
            {"image_mae", e.imgMae}};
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
    nlohmann::json viewsJson = nlohmann::json::array(), rows = nlohmann::json::array();
    std::string csv =
        "view,family,config,quality,samples,halton,rotation,blur,shadow_steps,scale,ms_total,"
        "ms_gbuffer,ms_occlusion,ms_blur_occlusion,ms_shadow,ms_blur_shadow,ms_composite,"
        "ref_vis_rmse,ref_vis_mae,ref_img_rmse,ref_img_mae,conv_vis_rmse,conv_vis_mae,conv_img_rmse,"
        "conv_img_mae\n";

    for (size_t vi = 0; vi < views.size(); ++vi) {
        const View& view = views[vi];
        Settings base = loadPreset(shippedPresetPath(view.preset));
        base.bounceStrength = 0.0f;
        // The reference traces atoms: the G-buffer draws atoms too, so the errors measured
        // are the screen-space approximation's, not level of detail's (bench lod, lod_test).
        base.lodEnabled = false;
        applyQuality(base, Quality::Medium);
        const Camera cam = makeCamera(scene, view.camera, o.width, o.height);
        const FrameSize full = FrameSize::of(o.width, o.height);
        const std::string tag =
            "[" + std::to_string(vi + 1) + "/" + std::to_string(views.size()) + "] " + view.name;

        // Ground truth, or the cached one traced with the same inputs.
        const std::string key = referenceKey(o, refMode, view, base);
        const std::filesystem::path cached =
            o.referenceCache.empty() ? std::filesystem::path()
                                     : std::filesystem::path(o.referenceCache) /
                                           ("reference-" + view.name + "-" +
                                            std::to_string(std::hash<std::string>{}(key)) + ".bin");
        ReferenceFrame ref;
        if (cached.empty() || !loadReference(cached, key, ref)) {
            tracer.setView(cam, base);
            ReferenceOptions ro;
            ro.mode = refMode;
            ro.rays = o.referenceRays;
            ro.threads = o.threads;
            ro.progress = &progress();
            ro.progressName = tag + " reference";
            ref = tracer.render(o.width, o.height, ro);
            if (!cached.empty()) saveReference(cached, key, ref);
        } else {
            ref.mode = refMode;
            if (!quiet())
                std::fprintf(stderr, "semshade: %s reference read from %s\n", tag.c_str(),
                             cached.string().c_str());
        }

        renderer.setSettings(base);
        renderer.render(cam, full, {"id"});
        const io::Image ids = renderer.readAov("id");
        std::vector<uint8_t> mask(ref.surface.size());
        size_t maskCount = 0;
        for (size_t i = 0; i < mask.size(); ++i) {
            mask[i] = ref.surface[i] && ids.uints[2 * i] != SEMSHADE_BACKGROUND;
            maskCount += mask[i];
        }
        const size_t n = ref.surface.size();
        std::vector<float> refRgbv(4 * n);
        Target refT{ref.visibility, {}};
        for (size_t i = 0; i < n; ++i) {
            for (int c = 0; c < 3; ++c)
                refRgbv[4 * i + c] = ref.occlusionRgb[3 * i + c];
            refRgbv[4 * i + 3] = ref.visibility[i];
        }
        refT.rgb = compositeDisplay(ctx, renderer.gbuffer(), base, refRgbv, ref.shadow);

        // Converged screen space.
        ProgressStep converging = progress().step(tag + " converged screen space");
        std::vector<float> convRgbv, convShadow;
        convergedScreenSpace(ctx, renderer, scene, cam, base, o.convergedFrames, convRgbv, convShadow);
        Target convT;
        convT.vis.resize(n);
        for (size_t i = 0; i < n; ++i)
            convT.vis[i] = convRgbv[4 * i + 3];
        convT.rgb = compositeDisplay(ctx, renderer.gbuffer(), base, convRgbv, convShadow);
        const Errors convVsRef = compare(convT, refT, mask);
        converging.done();
        std::printf("%s: reference %.1f s (mean standard error %.4f, max %.4f, %zu pixels); converged screen "
                    "space vs reference: visibility RMSE %.4f, image RMSE %.4f\n",
                    view.name.c_str(), ref.seconds, ref.meanError(), ref.maxError(), maskCount,
                    convVsRef.visRmse, convVsRef.imgRmse);
        viewsJson.push_back({{"view", view.name},
                             {"preset", view.preset},
                             {"distance", cam.distance},
                             {"reference_seconds", ref.seconds},
                             {"reference_mean_standard_error", ref.meanError()},
                             {"reference_max_standard_error", ref.maxError()},
                             {"pixels", maskCount},
                             {"converged_vs_reference", errorsJson(convVsRef)}});

        ProgressStep sweeping = progress().step(tag + " configurations", configs.size(), "configurations");
        for (size_t ci = 0; ci < configs.size(); ++ci, sweeping.advance()) {
            const Config& c = configs[ci];
            Settings s = base;
            c.apply(s);
            renderer.setSettings(s);
            const int sw = std::max(1, int(std::lround(o.width * c.scale)));
            const int sh = std::max(1, int(std::lround(o.height * c.scale)));
            const Camera camS = makeCamera(scene, view.camera, sw, sh);
            const FrameSize fs = FrameSize::of(sw, sh);
            std::map<std::string, std::vector<double>> ms;
            for (int run = 0; run <= o.runs; ++run) {
                const FrameStats st =
                    renderer.render(camS, fs,
                                    run == o.runs ? std::vector<std::string>{"occlusion-blurred", "final"}
                                                  : std::vector<std::string>{});
                if (run == 0) continue; // warm-up: kernels compile for new options
                double total = 0;
                for (const auto& p : st.passes)
                    ms[p.pass].push_back(p.deviceMs), total += p.deviceMs;
                ms["(total)"].push_back(total);
            }
            const io::Image occImg = renderer.readAov("occlusion-blurred"), fin = renderer.readAov("final");
            std::vector<float> vis(size_t(sw) * sh);
            for (size_t i = 0; i < vis.size(); ++i)
                vis[i] = occImg.floats[4 * i + 3];
            const Target got{resample(vis, sw, sh, 1, o.width, o.height),
                             resample(fin.floats, sw, sh, 3, o.width, o.height)};
            const Errors er = compare(got, refT, mask), ec = compare(got, convT, mask);
            nlohmann::json passMs;
            for (auto& [p, v] : ms)
                passMs[p] = median(v);
            const auto passOr0 = [&](const char* p) {
                return passMs.contains(p) ? passMs[p].get<double>() : 0.0;
            };
            nlohmann::json row = {{"view", view.name},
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
                                  {"vs_converged", errorsJson(ec)}};
            rows.push_back(row);
            char line[1024];
            std::snprintf(
                line, sizeof line,
                "%s,%s,%s,%s,%d,%d,%d,%d,%d,%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.5f,%.5f,%.5f,%.5f,"
                "%.5f,%.5f,%.5f,%.5f\n",
                view.name.c_str(), c.family.c_str(), c.name.c_str(), c.quality.c_str(), s.samples,
                int(s.halton), int(s.pixelRotation), s.occlusionBlurRadius, s.shadowSteps, c.scale,
                passOr0("(total)"), passOr0("gbuffer"), passOr0("occlusion"), passOr0("blur-occlusion"),
                passOr0("shadow"), passOr0("blur-shadow"), passOr0("composite"), er.visRmse, er.visMae,
                er.imgRmse, er.imgMae, ec.visRmse, ec.visMae, ec.imgRmse, ec.imgMae);
            csv += line;
        }
        sweeping.done();
    }

    // Summary over views: mean ms and mean errors per configuration, in sweep order.
    std::printf(
        "\nmean over %zu views (ms: median device ms of %d frames; errors vs the reference | vs converged "
        "screen space):\n",
        views.size(), o.runs);
    std::printf("  %-22s %9s %9s %9s %9s | %9s %9s\n", "config", "ms", "vis rmse", "vis mae", "img rmse",
                "vis rmse", "img rmse");
    nlohmann::json summary = nlohmann::json::array();
    for (const Config& c : configs) {
        double msSum = 0, e[6] = {0, 0, 0, 0, 0, 0};
        int k = 0;
        for (const auto& r : rows)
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
    root["views"] = viewsJson;
    root["configs"] = rows;
    root["summary"] = summary;
    root["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Both or neither: a CSV without its JSON (or the old JSON) would describe another run.
    io::OutputSet staged;
    staged.stageText(csvPath, csv);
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
        ->capture_default_str();
    a->add_option("--width", o->width, "Image width (reference and scale-1 renders)")->capture_default_str();
    a->add_option("--height", o->height, "Image height")->capture_default_str();
    a->add_option("--runs", o->runs, "Timed frames per configuration (>= 5)")->capture_default_str();
    a->add_option("--reference-rays", o->referenceRays, "Reference rays per pixel and radius")
        ->capture_default_str();
    a->add_option("--reference-mode", o->referenceMode, "What counts as occlusion in the reference (see README)")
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
