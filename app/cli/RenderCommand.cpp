// semshade render: one still image (or a progressively refined one), any buffer as EXR, and --stats JSON.
// A front-end: flags are checked here, the frame is rendered and written by workspace/FrameOutput.
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "cl/Context.hpp"
#include "io/AtomicFile.hpp"
#include "io/Image.hpp"
#include "io/OutputSet.hpp"
#include "preset/ParameterTable.hpp"
#include "preset/Preset.hpp"
#include "render/Renderer.hpp"
#include "scene/ColorSchemes.hpp"
#include "scene/SceneSource.hpp"
#include "workspace/FrameOutput.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

namespace semshade::cli {
namespace {

constexpr int kMaxSide = 16384;
constexpr long long kMaxPixels = 8192LL * 8192LL;

struct RenderOptions {
    std::string scene = "builtin:hiv";
    std::string out;
    int width = 1280, height = 720;
    double distance = 0.0;
    std::array<double, 3> viewDir{0, 0, -1}, up{0, 1, 0};
    double fov = 40.0;
    double ortho = 0.0;
    std::vector<std::string> aovs;
    std::string stats;
    std::string device;
    SettingsFlags shading; ///< --preset, --quality, --shading, parameter flags
    std::string bookmark;
    int refine = 1;         ///< progressive refinement: at most this many frames (Renderer::refine)
    int supersample = 1;    ///< render N× per axis, downsample (FrameJob::supersample)
    bool aovLayers = false; ///< also one EXR with every --aov as named channels
    int bitDepth = 0;       ///< 0: the format's default (io::ImageWriteOptions)
    int jpegQuality = 0;    ///< JPEG / WebP quality, 0: 95
    std::string background; ///< "transparent" or "opaque" over image.transparent; empty: the setting
    StructureFlags structure;
    CLI::Option* distanceOpt = nullptr;
    CLI::Option* orthoOpt = nullptr;
    CLI::Option* viewDirOpt = nullptr;
    CLI::Option* upOpt = nullptr;
};

/// The files a render reads that exist (the preset, a scene file): no output may replace one.
std::vector<io::NamedOutput> readFiles(const RenderOptions& o) {
    std::vector<io::NamedOutput> inputs;
    const std::string sceneFile = o.scene.substr(0, o.scene.find('?'));
    std::error_code ec;
    if (std::filesystem::is_regular_file(sceneFile, ec)) inputs.push_back({"--scene", sceneFile});
    if (!o.shading.preset.empty()) try {
            inputs.push_back({"--preset", resolvePresetPath(o.shading.preset)});
        } catch (const std::exception&) {
            // An unknown preset is reported by settingsFrom(), with its own message.
        }
    return inputs;
}

/// Size, --out, --aov and every output's destination, checked before any work; returns the buffers.
std::vector<std::string> checkOutputs(const RenderOptions& o) {
    for (const auto& [flag, value] : {std::pair{"--width", o.width}, std::pair{"--height", o.height}})
        if (value < 1 || value > kMaxSide)
            throw UsageError(std::string(flag) + " " + std::to_string(value) + ": must be 1.." +
                             std::to_string(kMaxSide) + " pixels");
    if ((long long)o.width * o.height > kMaxPixels)
        throw UsageError("--width x --height " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                         ": at most " + std::to_string(kMaxPixels) + " pixels (8192x8192) per image");
    const long long bigW = (long long)o.width * o.supersample, bigH = (long long)o.height * o.supersample;
    if (o.supersample > 1 && (bigW > kMaxSide || bigH > kMaxSide || bigW * bigH > kMaxPixels))
        throw UsageError("--supersample " + std::to_string(o.supersample) + ": the rendered frame " +
                         std::to_string(bigW) + "x" + std::to_string(bigH) + " exceeds " +
                         std::to_string(kMaxSide) + " pixels per side or " + std::to_string(kMaxPixels) +
                         " pixels");
    const std::filesystem::path out = o.out;
    const std::optional<io::ImageFormat> format = io::imageFormatOf(out);
    if (!format)
        throw UsageError("--out " + o.out + ": the extension must be " + io::supportedImageExtensionsText());
    if (!io::formatHasBitDepth(*format, o.bitDepth))
        throw UsageError("--bit-depth " + std::to_string(o.bitDepth) + ": " +
                         io::formatBitDepthsText(*format) + " (--out " + o.out + ")");
    if (o.jpegQuality != 0 && *format != io::ImageFormat::Jpeg && *format != io::ImageFormat::Webp)
        throw UsageError("--jpeg-quality: --out " + o.out + " is neither JPEG nor WebP");
    if (o.background == "transparent" && *format == io::ImageFormat::Jpeg)
        throw UsageError("--background transparent: JPEG has no alpha channel (--out " + o.out + ")");
    const std::vector<std::string>& aovs = o.aovs; // names checked by --aov's validator
    // Every output is a distinct file (--stats onto --out would replace the image with JSON,
    // --stats onto the preset the preset), and each destination is writable, before any work.
    std::vector<io::NamedOutput> outputs = {{"--out", out}};
    for (const auto& a : aovs)
        outputs.push_back({"--aov " + a, aovOutputPath(outputBase(out), a)});
    if (o.aovLayers) {
        if (aovs.empty()) throw UsageError("--aov-layers: give the buffers with --aov");
        outputs.push_back({"--aov-layers", layeredAovPath(out)});
    }
    if (!o.stats.empty()) outputs.push_back({"--stats", o.stats});
    refuseCollidingOutputs(outputs, readFiles(o));
    for (const auto& [what, path] : outputs)
        io::checkWritableTarget(path);
    return aovs;
}

CameraSpec cameraSpecFrom(const RenderOptions& o) {
    CameraSpec camSpec;
    camSpec.viewDir = toVec3(o.viewDir);
    camSpec.up = toVec3(o.up);
    camSpec.fovYDegrees = o.fov;
    if (o.distanceOpt->count()) camSpec.distance = o.distance;
    if (o.orthoOpt->count()) camSpec.orthoHeight = o.ortho;
    return camSpec;
}

/// The preset's --bookmark view under the camera flags (explicit flags still win).
void applyBookmark(const RenderOptions& o, const Settings& settings, CameraSpec& camSpec) {
    if (!o.bookmark.empty()) {
        const auto it = std::find_if(settings.bookmarks.begin(), settings.bookmarks.end(),
                                     [&](const CameraBookmark& b) { return b.name == o.bookmark; });
        if (it == settings.bookmarks.end()) {
            std::string names;
            for (const auto& b : settings.bookmarks)
                names += (names.empty() ? "" : ", ") + b.name;
            throw UsageError("--bookmark " + o.bookmark +
                             ": the preset has no such view (has: " + (names.empty() ? "none" : names) + ")");
        }
        if (!o.distanceOpt->count()) camSpec.distance = it->distance;
        if (!o.viewDirOpt->count())
            camSpec.viewDir = glm::dvec3(it->viewDir[0], it->viewDir[1], it->viewDir[2]);
        if (!o.upOpt->count()) camSpec.up = glm::dvec3(it->up[0], it->up[1], it->up[2]);
        // One of the two came from the bookmark: makeCamera's "--up ... --view-dir" would name a
        // flag the user did not give.
        const Vec3f view{float(camSpec.viewDir.x), float(camSpec.viewDir.y), float(camSpec.viewDir.z)};
        const Vec3f up{float(camSpec.up.x), float(camSpec.up.y), float(camSpec.up.z)};
        if (o.viewDirOpt->count() != o.upOpt->count() && upViewSine(view, up) < kMinUpViewSine)
            throw UsageError(o.viewDirOpt->count() ? "--view-dir " + givenValue(*o.viewDirOpt) +
                                                         ": parallel to the up direction of --bookmark " +
                                                         o.bookmark + " (give --up too)"
                                                   : "--up " + givenValue(*o.upOpt) +
                                                         ": parallel to the view direction of --bookmark " +
                                                         o.bookmark + " (give --view-dir too)");
    }
}

/// What every written image records about how it was made (PNG text, EXR/TIFF attributes).
std::vector<std::pair<std::string, std::string>> imageMetadata(const RenderOptions& o, const Settings& s,
                                                               const Camera& c) {
    char camera[320];
    std::snprintf(camera, sizeof camera,
                  "position %.6g %.6g %.6g target %.6g %.6g %.6g up %.6g %.6g %.6g %s %.6g", c.position.x,
                  c.position.y, c.position.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z,
                  c.orthographic ? "ortho-height" : "fov-y-degrees",
                  c.orthographic ? 2.0 * c.orthoHalfHeight : 2.0 * std::atan(c.tanHalfFovY) * 180.0 / M_PI);
    return {{"Software", kSoftwareVersion},
            {"semshade:scene", o.scene},
            {"semshade:preset", s.presetName.empty() ? "(none)" : s.presetName},
            {"semshade:camera", camera},
            {"semshade:shading", toString(s.mode)}};
}

int runRender(const RenderOptions& o) {
    // Validate everything cheap before touching a device or allocating a frame.
    const auto aovs = checkOutputs(o);
    const std::filesystem::path out = o.out;
    CameraSpec camSpec = cameraSpecFrom(o);
    Settings settings = settingsFrom(o.shading);
    if (!o.background.empty()) settings.transparent = o.background == "transparent";
    if (settings.transparent && io::imageFormatOf(o.out) == io::ImageFormat::Jpeg)
        throw UsageError("image.transparent: JPEG has no alpha channel (--out " + o.out + ")");
    applyBookmark(o, settings, camSpec);

    // Camera flags and the device fail here, before seconds of scene building (and its
    // progress lines) come ahead of the one-line error. makeCamera's checks need no scene.
    try {
        makeCamera(makeSphereScene(), camSpec, o.width, o.height);
    } catch (const std::invalid_argument& e) {
        throw UsageError(e.what()); // camera flags only: a usage error
    }
    const cl::DeviceInfo device = cl::selectDevice(o.device);

    std::vector<StructureSelection> selections = settings.selections; // the preset's, then the flags'
    for (StructureSelection& sel : o.structure.selections())
        selections.push_back(std::move(sel));
    const Scene scene = loadSceneReporting(withStructureFlags(o.scene, o.structure), selections);
    scene.validate();
    const Camera camera = makeCamera(scene, camSpec, o.width, o.height);
    // A colour for a compartment the scene lacks would silently colour nothing: an error,
    // before anything is rendered or written.
    std::vector<std::string> unknown;
    resolveRegionColors(scene, settings, &unknown);
    if (!unknown.empty()) {
        std::string known;
        for (int n = 0; n < int(scene.nodes.size()) && n < 8; ++n)
            known += (n ? ", " : "") + scene.path(n);
        if (scene.nodes.size() > 8) known += ", ...";
        const std::string& path = unknown.front();
        throw std::invalid_argument((o.shading.preset.empty() ? std::string("settings") : o.shading.preset) +
                                    ": /regions/" + path + "/color: '" + path + "' names no compartment of " +
                                    scene.name + " (compartments: " + known + ")");
    }

    cl::Context ctx(device);
    ctx.setProgress(&progress());
    Renderer renderer(ctx, scene);
    renderer.setSettings(settings);
    for (const auto& path : renderer.unknownRegionPaths())
        std::fprintf(stderr, "semshade: warning: region flags for '%s' name no node of %s (kept)\n",
                     path.c_str(), scene.name.c_str());

    FrameJob job;
    job.camera = camera;
    job.size = FrameSize::of(o.width, o.height);
    job.aovs = aovs;
    job.progressive.maxFrames = o.refine;
    job.supersample = o.supersample;
    job.write.bitDepth = o.bitDepth;
    job.write.quality = o.jpegQuality;
    job.write.metadata = imageMetadata(o, settings, camera);
    job.files = framePlanForImage(out, aovs);
    if (o.aovLayers) job.layersPath = layeredAovPath(out);
    job.statsPath = o.stats;
    job.statsContext = {ctx.device().platformName + " | " + ctx.device().name, &scene, camera, job.size};
    // The total is the most frames; convergence usually stops it sooner.
    ProgressStep step =
        o.refine > 1
            ? progress().step("refining", uint64_t(o.refine), "frames")
            : progress().step("rendering " + std::to_string(o.width) + "x" + std::to_string(o.height));
    const FrameJobResult result = renderFrameToFiles(renderer, job, [&](const FrameStats& st) {
        if (o.refine <= 1) return step.done();
        step.set(uint64_t(st.progress.frames));
        if (!st.progress.converged) return;
        char summary[96];
        std::snprintf(summary, sizeof summary, "%d frames, estimated error %.5f", st.progress.frames,
                      st.progress.blurredError);
        step.done(summary);
        std::printf("refined %d frames (estimated error %.5f raw, %.5f blurred)\n", st.progress.frames,
                    st.progress.standardError, st.progress.blurredError);
    });
    std::printf("wrote %s (%dx%d, %s, %llu atoms, %zu visible instances)\n", out.c_str(), o.width, o.height,
                scene.name.c_str(), static_cast<unsigned long long>(scene.atomCount()),
                result.stats.gbuffer.visibleInstances);
    for (size_t i = 1; i < result.written.size(); ++i)
        std::printf("wrote %s\n", result.written[i].c_str());
    return 0;
}

} // namespace

Action addRenderCommand(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "Render a still image (and any buffer as EXR)");
    cmd->add_option("--scene", o->scene, kSceneSpecHelp)->capture_default_str();
    cmd->add_option("--out", o->out, "Output image, .png (display) or .exr (float)")->required();
    cmd->add_option("--width", o->width, "Image width in pixels")->capture_default_str();
    cmd->add_option("--height", o->height, "Image height in pixels")->capture_default_str();
    o->distanceOpt = cmd->add_option("--distance", o->distance,
                                     "Camera to scene-centre distance in Å (default: frame the scene)");
    o->viewDirOpt = addVec3Option(*cmd, "--view-dir", o->viewDir, "Direction from camera to scene centre");
    o->upOpt = addVec3Option(*cmd, "--up", o->up, "Up direction");
    // Below ~0.1 degree the framing distance grows past what float depth can resolve (1e-30
    // put the camera at 5e33 Å and rendered nothing).
    auto* fov = cmd->add_option("--fov", o->fov, "Vertical field of view in degrees (perspective)")
                    ->check(numberIn(0.1, 179.0))
                    ->capture_default_str();
    o->orthoOpt = cmd->add_option("--ortho", o->ortho, "Orthographic projection with this view height in Å")
                      ->check(numberIn(1e-3, 1e8));
    fov->excludes(o->orthoOpt);
    std::string aovList;
    for (const auto& a : Renderer::aovNames())
        aovList += (aovList.empty() ? "" : ",") + a;
    cmd->add_option("--aov", o->aovs,
                    "Comma-separated buffers written next to --out as STEM.NAME.exr: " + aovList)
        ->delimiter(',')
        ->check(oneOf(Renderer::aovNames(), "buffer"))
        ->type_name("NAME,...");
    addSettingsOptions(*cmd, o->shading);
    cmd->add_option("--bookmark", o->bookmark, "A named camera view of the preset (camera.bookmarks)");
    addStructureOptions(*cmd, o->structure);
    cmd->add_option(
           "--refine", o->refine,
           "Progressive refinement: average up to N frames with new sample rotations until the estimated "
           "error of blurred visibility and shadow is <= " +
               formatParameterNumber(kRefineTolerance) + " (1: one frame)")
        ->capture_default_str()
        ->check(numberIn(1, 4096, true));
    cmd->add_option("--supersample", o->supersample,
                    "Render N times the width and height and downsample with a Blackman-Harris filter "
                    "(antialiasing for one-shot stills; radii in pixels scale with N)")
        ->capture_default_str()
        ->check(numberIn(1, 8, true));
    cmd->add_flag("--aov-layers", o->aovLayers,
                  "Also write every --aov buffer into one EXR, STEM.aovs.exr, as channels NAME.CHANNEL");
    cmd->add_option("--bit-depth", o->bitDepth,
                    "Bits per channel of --out: PNG 8|16, TIFF 8|16|32 (float), EXR 16|32, JPEG/WebP 8 "
                    "(0: 8, EXR 32)")
        ->capture_default_str()
        ->check(numberIn(0, 32, true));
    cmd->add_option("--jpeg-quality", o->jpegQuality, "JPEG or WebP quality 1..100 (0: 95)")
        ->capture_default_str()
        ->check(numberIn(0, 100, true));
    cmd->add_option("--background", o->background,
                    "transparent: straight alpha from coverage in --out (PNG, TIFF, WebP, EXR); opaque: the "
                    "background colour (default: image.transparent)")
        ->check(oneOf({"transparent", "opaque"}, "background"))
        ->type_name("transparent|opaque");
    cmd->add_option("--stats", o->stats, "Write frame statistics (device, per-pass ms, memory) as JSON");
    addDeviceOption(*cmd, o->device);
    addQuietOption(*cmd);
    return [o] { return runRender(*o); };
}

} // namespace semshade::cli
