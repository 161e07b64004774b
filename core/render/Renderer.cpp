// The Renderer: settings, each frame's graph (declared by FrameNodes), progressive refinement.
#include "render/Renderer.hpp"

#include "render/Aovs.hpp"
#include "render/FrameNodes.hpp"
#include "scene/ColorSchemes.hpp"
#include "shared/frame_layout.h"
#include "shared/resolve_types.h"
#include "shared/sampling.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

namespace semshade {

Renderer::Renderer(cl::Context& ctx, const Scene& scene)
    : ctx_(ctx), scene_(scene), nodes_(std::make_unique<FrameNodes>(ctx)), graph_(ctx) {
    nodes_->gbufferPass().setScene(scene);
    setSettings(Settings{});
}

GBufferPass& Renderer::gbufferPass() {
    return nodes_->gbufferPass();
}

Renderer::~Renderer() = default;

namespace {

// Whether two settings render the same pixels: all but the preset's name, description and
// camera bookmarks must be equal.
bool sameImage(const Settings& a, const Settings& b) {
    Settings x = a, y = b;
    for (Settings* s : {&x, &y}) {
        s->presetName.clear();
        s->presetDescription.clear();
        s->bookmarks.clear();
    }
    return x == y;
}

} // namespace

void Renderer::setSettings(const Settings& s) {
    auto levels = std::make_unique<RegionLevels>(scene_, s); // validates first: nothing changes on error
    unknownPaths_.clear();
    nodeFlags_ = resolveRegionFlags(scene_, s, &unknownPaths_);
    // Hidden compartments (visible: false) are dropped from the G-buffer's instance list.
    std::vector<uint8_t> shown;
    for (const uint32_t f : nodeFlags_)
        if (!(f & SEMSHADE_FLAG_VISIBLE)) {
            shown.resize(scene_.instances.size());
            for (size_t i = 0; i < shown.size(); ++i)
                shown[i] = nodeFlags_[scene_.instances[i].node] & SEMSHADE_FLAG_VISIBLE ? 1 : 0;
            break;
        }
    nodes_->gbufferPass().setInstanceFilter(std::move(shown));
    levels_ = std::move(levels);
    updateColors(s);
    if (!sameImage(s, settings_)) acc_.valid = false; // any change of the image restarts refinement
    settings_ = s;
}

void Renderer::updateColors(const Settings& s) {
    std::vector<std::string> unknown;
    std::vector<std::optional<PackedColor>> regionColors = resolveRegionColors(scene_, s, &unknown);
    unknownColorPaths_ = std::move(unknown);
    // Per-atom colours of the whole scene take a while: only when the colours change.
    const bool same = colorsAssigned_ && regionColors == regionColors_ &&
                      s.colorScheme == settings_.colorScheme && s.uniformColor == settings_.uniformColor;
    if (same) return;
    GBufferPass& g = nodes_->gbufferPass();
    SceneColors colors = assignColors(scene_, s, regionColors);
    g.setAtomColors(std::move(colors.atomColors));
    g.setInstanceColors(std::move(colors.instanceColors));
    multiscale_.reset();
    if (s.colorScheme == ColorScheme::Multiscale)
        multiscale_ = std::make_unique<MultiscaleColors>(scene_, regionColors);
    else
        g.setAtomShade(0.0f);
    regionColors_ = std::move(regionColors);
    colorsAssigned_ = true;
}

void Renderer::setPixelScale(float scale) {
    if (!(scale >= 1.0f)) throw std::invalid_argument("pixel scale must be at least 1");
    if (scale != pixelScale_) acc_.valid = false;
    pixelScale_ = scale;
}

FrameStats Renderer::render(const Camera& camera, const FrameSize& size, const std::vector<std::string>& aovs,
                            uint32_t frameIndex, const std::map<std::string, io::Image>& uploads) {
    acc_.valid = false; // the frame overwrites the estimate's buffers
    return renderFrame(camera, size, aovs, frameIndex, false, uploads);
}

FrameStats Renderer::refine(const Camera& camera, const FrameSize& size, const std::vector<std::string>& aovs,
                            const ProgressiveOptions& options) {
    const int maxFrames = std::max(options.maxFrames, 1);
    const bool same =
        acc_.valid && acc_.camera == camera && acc_.width == size.width && acc_.height == size.height;
    if (same && acc_.last.progress.converged) return acc_.last;
    if (!same) {
        acc_.valid = false;
        acc_.frames = 0;
    }
    // Antialiasing: frame n samples every pixel at its Halton offset (frame 0 at the centres).
    const bool antialias = settings_.antialias;
    Camera frameCamera = camera;
    if (antialias) {
        frameCamera.pixelJitterX = semshade_pixel_jitter(uint32_t(acc_.frames), 0u);
        frameCamera.pixelJitterY = semshade_pixel_jitter(uint32_t(acc_.frames), 1u);
    }
    FrameStats stats = renderFrame(frameCamera, size, aovs, uint32_t(acc_.frames), true, {});
    const int n = ++acc_.frames;
    acc_.valid = true;
    acc_.camera = camera;
    acc_.width = size.width;
    acc_.height = size.height;

    const auto ran = [&](const char* pass) {
        return std::any_of(stats.passes.begin(), stats.passes.end(),
                           [&](const PassTiming& p) { return p.pass == pass; });
    };
    const bool occlusionRan = ran(OcclusionPass::kName), shadowRan = ran(ShadowMarchPass::kName);
    // Nothing that varies with the frame index ran (flat shading, every effect off, and no
    // jitter): done.
    const bool varies = antialias || occlusionRan || shadowRan || ran(BouncePass::kName);
    Progress& p = stats.progress;
    p.frames = n;
    p.maxFrames = maxFrames;
    p.restarted = n == 1;
    if (!varies) {
        p.standardError = p.blurredError = 0.0;
    } else if (n >= 2) {
        const auto [raw, blurred] =
            antialias ? resolvedError(n) : accumulatedError(n, occlusionRan, shadowRan);
        p.standardError = raw;
        p.blurredError = blurred;
    }
    p.converged =
        !varies || n >= maxFrames ||
        (n >= std::max(options.minFrames, 2) && p.blurredError >= 0.0 && p.blurredError <= options.tolerance);
    acc_.last = stats;
    return stats;
}

namespace {

// Fraction of independent per-pixel noise (standard deviation) a Gaussian blur of `radius`
// (σ = radius / 2, taps −radius..radius per axis) leaves: Σ w² / (Σ w)² per axis, and for the
// separable 2-D blur the square of that under the root, i.e. the same ratio.
double blurNoiseFactor(int radius) {
    if (radius <= 0) return 1.0;
    const double sigma = radius / 2.0;
    double sum = 0.0, sumSq = 0.0;
    for (int d = -radius; d <= radius; ++d) {
        const double w = std::exp(-double(d) * d / (2.0 * sigma * sigma));
        sum += w;
        sumSq += w * w;
    }
    return sumSq / (sum * sum);
}

} // namespace

std::pair<double, double> Renderer::accumulatedError(int frames, bool occlusionRan, bool shadowRan) {
    // Untracked bounce alone (occlusion strength 0): no estimate, run to maxFrames.
    if (!occlusionRan && !shadowRan) return {-1.0, -1.0};
    if (acc_.covered.empty()) return {0.0, 0.0};
    const double norm = 1.0 / (double(frames - 1) * double(frames) * double(acc_.covered.size()));
    const size_t plane = graph_.frame().plane();
    double raw = 0.0, blurred = 0.0;
    const auto add = [&](const char* m2Name, int blurRadius) {
        const cl::Buffer* m2 = graph_.find(m2Name);
        if (!m2) throw std::logic_error(std::string("refine: no ") + m2Name + " after an accumulated frame");
        const std::vector<float> v = ctx_.read<float>(*m2, plane);
        double sum = 0.0;
        for (const uint32_t i : acc_.covered)
            sum += std::max(0.0f, v[i]);
        const double e = std::sqrt(sum * norm);
        raw = std::max(raw, e);
        blurred = std::max(blurred, e * blurNoiseFactor(blurRadius));
    };
    if (occlusionRan) add("visibility-m2", settings_.occlusionBlurRadius);
    if (shadowRan) add("shadow-m2", settings_.shadowBlurRadius);
    return {raw, blurred};
}

std::pair<double, double> Renderer::resolvedError(int frames) {
    const cl::Buffer* sum = graph_.find("resolve-sum");
    if (!sum) throw std::logic_error("refine: no resolve-sum after an antialiased frame");
    const size_t plane = graph_.frame().plane();
    const std::vector<float> v = ctx_.read<float>(*sum, SEMSHADE_RESOLVE_PLANES * plane);
    // Pixels any frame's filter saw a surface in: the covered set moves with the jitter.
    double total = 0.0;
    size_t count = 0;
    for (size_t i = 0; i < plane; ++i)
        if (v[SEMSHADE_RESOLVE_COVERAGE * plane + i] > 0.0f) {
            total += std::max(0.0f, v[SEMSHADE_RESOLVE_M2 * plane + i]);
            ++count;
        }
    if (count == 0) return {0.0, 0.0};
    const double e = std::sqrt(total / (double(frames - 1) * double(frames) * double(count)));
    // No credit for the filter: the spread of an edge pixel's samples is not independent
    // between neighbours, so the error of the filtered image is taken to be the raw one.
    return {e, e};
}

FrameStats Renderer::renderFrame(const Camera& camera, const FrameSize& size,
                                 const std::vector<std::string>& aovs, uint32_t frameIndex, bool accumulate,
                                 const std::map<std::string, io::Image>& uploads) {
    const auto t0 = std::chrono::steady_clock::now();
    ctx_.clearLaunches();
    FrameStats stats;
    stats.cameraDistance = camera.distance;
    stats.levels = levels_->select(camera.distance);
    // Radii in pixels scale with a supersampled frame (settings_ itself stays as given).
    const Settings scaledSettings =
        pixelScale_ != 1.0f ? pixelScaledSettings(settings_, pixelScale_) : Settings{};
    const Settings& s = pixelScale_ != 1.0f ? scaledSettings : settings_;

    FrameSetup f(scene_, s, *levels_, nodeFlags_);
    f.pixelScale = pixelScale_;
    f.camera = camera;
    f.size = size;
    f.selection = stats.levels;
    f.view = shaderView(camera, size);
    f.semantic = s.mode == ShadingMode::Semantic;
    // Without the region test both levels give the same answer: evaluate one.
    f.twoLevels = f.semantic && stats.levels.twoLevels();
    f.t = f.twoLevels ? stats.levels.t : 0.0f;
    f.frameIndex = frameIndex;
    f.accumulate = accumulate;
    // Frames after the first of an estimate see the same camera, size and settings: the
    // G-buffer and regions of frame 0 are still in place, unless the pixel grid moves.
    f.antialias = accumulate && s.antialias;
    f.reuse = accumulate && frameIndex > 0 && !f.antialias;
    if (f.reuse) f.gbufferStats = acc_.last.gbuffer;
    if (accumulate && !f.reuse && !f.antialias) f.covered = &acc_.covered;
    f.off = effectState(s, nodeFlags_);
    f.uploads = &uploads;

    // Coarse spheres stand for several atoms: where atoms are regions (the atom level, at
    // either blended level) the G-buffer draws atoms only, so LOD never changes a region.
    LodOptions lod;
    lod.enabled = s.lodEnabled && stats.levels.levelK != levels_->atomLevel() &&
                  stats.levels.levelK1 != levels_->atomLevel();
    lod.pixels = s.lodPixels;
    lod.forceLevel = lodForceLevel_;
    nodes_->gbufferPass().setLod(lod);
    if (multiscale_) {
        // The multiscale colours follow the levels in view, blended by the same t.
        multiscale_->instanceColors(stats.levels, frameColors_);
        nodes_->gbufferPass().setInstanceColors(frameColors_);
        nodes_->gbufferPass().setAtomShade(MultiscaleColors::atomWeight(stats.levels, levels_->atomLevel()));
    }

    graph_.reset(size);
    nodes_->declare(graph_, f);
    // The display image and the linear composite are always readable (PNG and EXR outputs).
    std::vector<std::string> requested = {"display", "composite"};
    for (const auto& a : aovs) {
        const AovSpec* spec = findAov(a);
        if (!spec) throw std::invalid_argument("unknown buffer '" + a + "'");
        requested.push_back(spec->resource);
        if (spec->secondResource) requested.push_back(spec->secondResource);
    }
    const FrameGraph::Result result = graph_.execute(requested);
    ctx_.finish();
    stats.gbuffer = f.gbufferStats;
    stats.culled = result.culled;
    stats.memory = result.memory;
    stats.wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::map<std::string, size_t> index;
    for (const auto& rec : ctx_.launches()) {
        auto [it, fresh] = index.emplace(rec.pass, stats.passes.size());
        if (fresh) stats.passes.push_back({rec.pass, 0, 0.0});
        stats.passes[it->second].launches++;
        stats.passes[it->second].deviceMs += cl::Context::milliseconds(rec);
    }
    return stats;
}

const std::vector<std::string>& Renderer::aovNames() {
    return aovNameList();
}

io::Image Renderer::readAov(const std::string& name) {
    const AovSpec* spec = findAov(name);
    if (!spec) throw std::invalid_argument("unknown buffer '" + name + "'");
    return semshade::readAov(ctx_, graph_, *spec);
}

} // namespace semshade
