// One still frame from a Renderer to files, shared by `semshade render` and the studio's
// export: render until the progressive estimate converges (or one frame), then write every
// output or none (io::OutputSet). Naming: from a base path BASE, the display image is
// BASE.png, the linear HDR composite BASE.exr and any further buffer BASE.NAME.exr; the
// optional statistics file is JSON (frameStatsJson).
#pragma once

#include "io/Resample.hpp"
#include "render/Camera.hpp"
#include "render/Renderer.hpp"

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace semshade {

/// BASE + suffix in BASE's folder ("out/a" + ".depth.exr" -> "out/a.depth.exr").
std::filesystem::path outputSibling(const std::filesystem::path& base, const std::string& suffix);
/// BASE.NAME.exr: where buffer `aov` of an image written to or based at `base` goes.
std::filesystem::path aovOutputPath(const std::filesystem::path& base, const std::string& aov);
/// The base of an image path: "x/a.png" -> "x/a".
std::filesystem::path outputBase(const std::filesystem::path& imagePath);

/// One file of a frame: which buffer goes where (the format follows the extension).
struct FrameFile {
    std::filesystem::path path;
    std::string aov; ///< "final" (display), "composite" (linear HDR), or a Renderer::aovNames() entry
};

/// The image files of a frame. An image path (CLI --out) gets "final" for .png and
/// "composite" for .exr; `aovs` go beside it as BASE.NAME.exr.
std::vector<FrameFile> framePlanForImage(const std::filesystem::path& image,
                                         const std::vector<std::string>& aovs);
/// The studio's export: BASE.png and/or BASE.exr, then BASE.NAME.exr per buffer.
std::vector<FrameFile> framePlanForBase(const std::filesystem::path& base, bool png, bool exr,
                                        const std::vector<std::string>& aovs);

/// Renders `aovs` (and the final image) for `camera` at `size`: one render() when
/// `progressive.maxFrames` is 1, else refine() until the estimate converges (an estimate of
/// the same view already converged is reused as it is). `eachFrame` sees every frame's stats.
FrameStats renderUntilConverged(Renderer& renderer, const Camera& camera, const FrameSize& size,
                                const std::vector<std::string>& aovs, const ProgressiveOptions& progressive,
                                const std::function<void(const FrameStats&)>& eachFrame = {});

/// What the statistics JSON describes besides the frame's own stats.
struct FrameStatsContext {
    std::string deviceName; ///< "platform | device"
    const Scene* scene = nullptr;
    Camera camera;
    FrameSize size;
};
/// The process's peak resident memory so far (getrusage), as the statistics report it.
size_t peakHostBytes();
/// The --stats document: device, size, scene, camera, passes run and culled with device ms,
/// levels, shading mode, G-buffer counts, peak host memory (keys in this order).
nlohmann::ordered_json frameStatsJson(Renderer& renderer, const FrameStats& stats,
                                      const FrameStatsContext& context);

/// A frame to render and write.
struct FrameJob {
    Camera camera;
    FrameSize size;
    std::vector<std::string> aovs; ///< buffers rendered (and written when planned)
    ProgressiveOptions progressive;
    std::vector<FrameFile> files;
    std::filesystem::path statsPath; ///< empty: no statistics file
    FrameStatsContext statsContext;  ///< used when statsPath is set
    /// Render supersample × the size per axis (Renderer::setPixelScale) and downsample every
    /// buffer to `size` (io::downsample: filtered colour, nearest ids and geometry).
    int supersample = 1;
    /// Bit depth, quality and metadata of every image written (the frame count and the
    /// supersampling factor are added to the metadata after rendering).
    io::ImageWriteOptions write;
    /// Also write every one of `aovs` as named channels of this one EXR (empty: none).
    std::filesystem::path layersPath;
};

/// Where --aov-layers writes: BASE.aovs.exr beside the image.
std::filesystem::path layeredAovPath(const std::filesystem::path& image);

/// How a buffer is downsampled after a supersampled frame.
io::SampleKind downsampleKind(const std::string& aov);

/// Whether writing buffer `aov` to `path` needs the float display image (display-linear):
/// the display image ("final") deeper than 8 bits or with alpha, or an EXR composite with alpha.
bool needsDisplayLinear(const FrameFile& file, const io::ImageWriteOptions& options, bool transparent);

/// The image a display file gets from display-linear (RGBA, linear display colour including
/// the background, alpha = coverage): sRGB-encoded colour; with `transparent` the straight
/// colour (c − (1 − α)·background) / α and α as a fourth channel (0 colour where α is 0).
io::Image displayFromLinear(const io::Image& displayLinear, const Rgb& background, bool transparent);
/// The EXR composite with premultiplied alpha: composite − (1 − α)·background, and α.
io::Image compositeWithAlpha(const io::Image& composite, const io::Image& displayLinear,
                             const Rgb& background);

struct FrameJobResult {
    FrameStats stats;
    std::vector<std::filesystem::path> written; ///< in plan order, the statistics file last
};

/// renderUntilConverged, then every planned file and the statistics, committed together after
/// the last is written: a failure on the way leaves no output and the old files untouched.
FrameJobResult renderFrameToFiles(Renderer& renderer, const FrameJob& job,
                                  const std::function<void(const FrameStats&)>& eachFrame = {});

} // namespace semshade
