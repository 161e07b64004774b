// semshade bench motion: what a user sees while the camera moves and once it rests, at the
// paper's four zoom stages. The camera orbits the scene centre (a fixed angle per frame, so
// every frame is a new view: nothing is reused); each moving frame is timed on the wall clock
// from render call to the display image on the host, as the studio's worker does:
//   full     the preset at full resolution and quality (what moving costs without previews),
//   preview  movingCameraSettings() at previewExtent() (what the studio renders while moving),
// then the last view rests: Renderer::refine() frames until the estimate converges.
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "ZoomStages.hpp"
#include "cl/Context.hpp"
#include "render/Renderer.hpp"
#include "render/Roofline.hpp"
#include "scene/SceneSource.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace semshade::cli {
namespace {

struct MotionOptions {
    std::string device;
    std::string scene = "builtin:hiv";
    int width = 1280, height = 720;
    int frames = 12;            ///< moving frames per mode and stage
    double degreesPerFrame = 2; ///< orbit step
    int maxRefine = 64;         ///< refinement frame limit at rest
    std::string quality = "medium";
};

/// viewDir turned by `degrees` about `axis` (Rodrigues).
glm::dvec3 turned(const glm::dvec3& v, const glm::dvec3& axis, double degrees) {
    const double a = degrees * M_PI / 180.0;
    const glm::dvec3 k = glm::normalize(axis);
    return v * std::cos(a) + glm::cross(k, v) * std::sin(a) + k * glm::dot(k, v) * (1.0 - std::cos(a));
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Orbit {
    double wallMs = 0, deviceMs = 0; ///< medians per frame
};

// `frames` frames along the orbit, each a fresh view; the first (kernel builds) is not timed.
Orbit orbit(Renderer& r, const Scene& scene, const CameraSpec& start, int width, int height,
            const MotionOptions& o) {
    std::vector<double> wall, device;
    CameraSpec spec = start;
    for (int i = 0; i <= o.frames; ++i) {
        spec.viewDir = turned(start.viewDir, start.up, o.degreesPerFrame * i);
        const Camera cam = makeCamera(scene, spec, width, height);
        const auto t0 = std::chrono::steady_clock::now();
        const FrameStats st = r.render(cam, FrameSize::of(width, height));
        (void)r.readAov("final");
        if (i == 0) continue;
        wall.push_back(msSince(t0));
        double d = 0;
        for (const auto& p : st.passes)
            d += p.deviceMs;
        device.push_back(d);
    }
    return {median(wall), median(device)};
}

int runMotionBench(const MotionOptions& o) {
    if (o.frames < 5) throw UsageError("--frames must be at least 5 (medians of fewer runs mislead)");
    if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
        throw UsageError("--width/--height: each side must be 16..8192 pixels");
    if (o.maxRefine < 1) throw UsageError("--max-refine must be at least 1");
    const Quality quality = parseQuality(o.quality);
    cl::Context ctx(cl::selectDevice(o.device));
    ctx.setProgress(&progress());
    const Scene scene = loadSceneReporting(o.scene);
    std::printf("device: %s | %s\nscene: %s (%llu atoms)\n", ctx.device().platformName.c_str(),
                ctx.device().name.c_str(), o.scene.c_str(),
                static_cast<unsigned long long>(scene.atomCount()));
    const Roofline roof = measureRoofline(ctx);
    std::printf("roofline: copy %.1f GB/s, FP32 FMA %.0f GFLOP/s (medians of 7)\n", roof.copyGBs,
                roof.fmaGflops);
    std::printf(
        "%dx%d, quality %s, orbit %.1f deg/frame, medians of %d moving frames; wall ms from render call "
        "to display image on the host\n",
        o.width, o.height, o.quality.c_str(), o.degreesPerFrame, o.frames);
    std::printf("%-7s %6s | %9s %6s | %-9s %9s %9s %6s | %7s %9s %9s\n", "stage", "dist", "full ms", "fps",
                "preview", "wall ms", "device", "fps", "refine", "rest ms", "error");
    Renderer r(ctx, scene);
    double previewScale = 0.0;
    for (int n = 1; n <= 4; ++n) {
        const ZoomStage stage = loadZoomStage(n);
        Settings full = stage.settings;
        applyQuality(full, quality);
        const Settings preview = movingCameraSettings(full);
        const int pw = previewExtent(full, o.width), ph = previewExtent(full, o.height);
        previewScale = full.previewScale;

        r.setSettings(full);
        const Orbit f = orbit(r, scene, stage.camera, o.width, o.height, o);
        r.setSettings(preview);
        const Orbit p = orbit(r, scene, stage.camera, pw, ph, o);

        // At rest at the orbit's last view: refinement from its first frame to convergence.
        CameraSpec rest = stage.camera;
        rest.viewDir = turned(stage.camera.viewDir, stage.camera.up, o.degreesPerFrame * o.frames);
        const Camera cam = makeCamera(scene, rest, o.width, o.height);
        r.setSettings(full);
        ProgressiveOptions po;
        po.maxFrames = o.maxRefine;
        const auto t0 = std::chrono::steady_clock::now();
        FrameStats st;
        do {
            st = r.refine(cam, FrameSize::of(o.width, o.height), {}, po);
            (void)r.readAov("final");
        } while (!st.progress.converged);
        const double restMs = msSince(t0);

        char size[32];
        std::snprintf(size, sizeof size, "%dx%d", pw, ph);
        std::printf("%-7s %6.0f | %9.1f %6.1f | %-9s %9.1f %9.1f %6.1f | %7d %9.0f %9.5f\n",
                    stage.name.c_str(), *stage.camera.distance, f.wallMs, 1000.0 / f.wallMs, size, p.wallMs,
                    p.deviceMs, 1000.0 / p.wallMs, st.progress.frames, restMs, st.progress.blurredError);
    }
    std::printf(
        "preview: movingCameraSettings (samples/4, bounce directions/2, shadow steps/2, blur radii x scale) "
        "at preview.scale %.2f; rest: refine until blurred error <= %.4f or %d frames\n",
        previewScale, ProgressiveOptions{}.tolerance, o.maxRefine);
    std::printf("peak host memory: %.1f MB\n", double(peakHostBytes()) / 1e6);
    return 0;
}

} // namespace

Action addMotionBenchCommand(CLI::App& bench) {
    auto o = std::make_shared<MotionOptions>();
    CLI::App* c = bench.add_subcommand(
        "motion",
        "Moving camera (full frames vs previews) and resting camera (refinement) at the four zoom stages");
    c->add_option("--scene", o->scene, kSceneSpecHelp)->capture_default_str();
    c->add_option("--width", o->width, "Image width in pixels")->capture_default_str();
    c->add_option("--height", o->height, "Image height in pixels")->capture_default_str();
    c->add_option("--frames", o->frames, "Moving frames per mode and stage (>= 5)")->capture_default_str();
    c->add_option("--degrees", o->degreesPerFrame, "Orbit step per frame")->capture_default_str();
    c->add_option("--max-refine", o->maxRefine, "Refinement frame limit at rest")->capture_default_str();
    c->add_option("--quality", o->quality, "Quality level")
        ->type_name("{low|medium|high|ultra}")
        ->check(CLI::IsMember(enumNameStrings<Quality>()))
        ->capture_default_str();
    addDeviceOption(*c, o->device);
    addQuietOption(*c);
    return [o] { return runMotionBench(*o); };
}

} // namespace semshade::cli
