// The Renderer: each frame's pass graph with its culling reasons, progressive refinement, AOV read-back.
#include "render/Renderer.hpp"

#include "passes/BilateralBlurPass.hpp"
#include "passes/BouncePass.hpp"
#include "passes/OcclusionPass.hpp"
#include "passes/ShadowMarchPass.hpp"
#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

namespace semshade {

// The screen-space effects and their buffers (occlusion, bounce, shadow, blurs).
class ShadingPasses {
  public:
    explicit ShadingPasses(cl::Context& ctx)
        : ctx(ctx), occlusion(ctx), bounce(ctx), shadow(ctx), blur(ctx) {}
    cl::Context& ctx;
    OcclusionPass occlusion;
    BouncePass bounce;
    ShadowMarchPass shadow;
    BilateralBlurPass blur;
    cl::Buffer occlusionRaw, occlusionBlurred, bounceRaw, bounceBlurred, shadowRaw, shadowBlurred, blurTemp;
    // Progressive refinement: each frame's raw effect (the *Raw buffers hold the means) and
    // Welford's M2 of visibility (occlusion plane 3) and of shadow.
    cl::Buffer occlusionFrame, bounceFrame, shadowFrame, visibilityM2, shadowM2;

    /// Folds `frame` (planes × plane floats) into `mean` as frame n; with `m2`, plane
    /// `m2Plane` also updates Welford's M2 (kernels/accumulate.cl).
    void accumulate(const cl::Buffer& frame, cl::Buffer& mean, int planes, size_t plane, int n,
                    cl::Buffer* m2, int m2Plane) {
        ensureBuffer(ctx, mean, frame.bytes);
        const float weight = 1.0f / float(n + 1);
        const cl_uint first = n == 0 ? 1u : 0u;
        cl_kernel km = ctx.kernel("accumulate.cl", "accumulate_mean");
        for (int p = 0; p < planes; ++p) {
            if (m2 && p == m2Plane) continue;
            cl::setArgs(km, mean, frame, cl_uint(p * plane), weight, first);
            ctx.launch("accumulate", km, {plane, 1}, {64, 1}, 1);
        }
        if (!m2) return;
        ensureBuffer(ctx, *m2, plane * sizeof(float));
        cl_kernel kw = ctx.kernel("accumulate.cl", "accumulate_welford");
        cl::setArgs(kw, mean, *m2, frame, cl_uint(m2Plane * plane), weight, first);
        ctx.launch("accumulate", kw, {plane, 1}, {64, 1}, 1);
    }
};

Renderer::Renderer(cl::Context& ctx, const Scene& scene)
    : ctx_(ctx), scene_(scene), gbufferPass_(ctx), regionsPass_(ctx), compositePass_(ctx),
      shading_(std::make_unique<ShadingPasses>(ctx)) {
    gbufferPass_.setScene(scene);
    setSettings(Settings{});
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
    gbufferPass_.setInstanceFilter(std::move(shown));
    levels_ = std::move(levels);
    if (!sameImage(s, settings_)) acc_.valid = false; // any change of the image restarts refinement
    settings_ = s;
}

namespace {

// Resource each AOV reads (what the graph must produce). A blurred buffer whose blur radius
// is 0 is the unblurred one.
std::string resourceOf(const std::string& aov, const Settings& s) {
    static const std::map<std::string, std::string> m = {
        {"position", "gbuffer"},     {"normal", "gbuffer"},       {"depth", "gbuffer"},
        {"id", "gbuffer"},           {"albedo", "gbuffer"},       {"region", "regions"},
        {"region-next", "regions"},  {"occlusion", "occlusion"},  {"visibility", "occlusion"},
        {"bounce", "bounce"},        {"shadow", "shadow"},        {"composite", "composite"},
        {"final", "composite"}};
    if (aov == "occlusion-blurred") return s.occlusionBlurRadius > 0 ? "occlusion-blurred" : "occlusion";
    if (aov == "bounce-blurred") return s.bounceBlurRadius > 0 ? "bounce-blurred" : "bounce";
    if (aov == "shadow-blurred") return s.shadowBlurRadius > 0 ? "shadow-blurred" : "shadow";
    const auto it = m.find(aov);
    if (it == m.end()) throw std::invalid_argument("unknown buffer '" + aov + "'");
    return it->second;
}

// Why an effect contributes nothing with these settings (empty: it is on).
struct EffectState {
    std::string occlusion, bounce, shadow;
};

EffectState effectState(const Settings& s, const std::vector<uint32_t>& nodeFlags) {
    uint32_t any = 0;
    for (uint32_t f : nodeFlags) any |= f;
    const bool castsOcc = any & SEMSHADE_FLAG_CASTS_OCCLUSION, receivesOcc = any & SEMSHADE_FLAG_RECEIVES_OCCLUSION;
    const bool castsShadow = any & SEMSHADE_FLAG_CASTS_SHADOW, receivesShadow = any & SEMSHADE_FLAG_RECEIVES_SHADOW;
    EffectState e;
    const std::string mode = std::string("shading.mode is ") + toString(s.mode);
    if (s.mode == ShadingMode::Flat) e.occlusion = mode;
    else if (!(s.occlusionStrength > 0.0f)) e.occlusion = "occlusion.strength is 0";
    else if (s.samples == 0) e.occlusion = "occlusion.samples is 0";
    else if (!castsOcc) e.occlusion = "no region casts occlusion";
    else if (!receivesOcc) e.occlusion = "no region receives occlusion";
    if (s.mode == ShadingMode::Flat || s.mode == ShadingMode::Ssao) e.bounce = mode;
    else if (!(s.bounceStrength > 0.0f)) e.bounce = "bounce.strength is 0";
    else if (!castsOcc) e.bounce = "no region casts occlusion (bounce senders)";
    else if (!receivesOcc) e.bounce = "no region receives occlusion";
    if (s.mode == ShadingMode::Flat) e.shadow = mode;
    else if (!(s.shadowStrength > 0.0f)) e.shadow = "shadow.strength is 0";
    else if (!(s.key.intensity > 0.0f)) e.shadow = "light.key.intensity is 0";
    else if (!castsShadow) e.shadow = "no region casts shadow";
    else if (!receivesShadow) e.shadow = "no region receives shadow";
    return e;
}

} // namespace

FrameStats Renderer::render(const Camera& camera, const FrameSize& size, const std::vector<std::string>& aovs,
                            uint32_t frameIndex) {
    acc_.valid = false; // the frame overwrites the estimate's buffers
    return renderFrame(camera, size, aovs, frameIndex, false);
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
    FrameStats stats = renderFrame(camera, size, aovs, uint32_t(acc_.frames), true);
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
    // Nothing that varies with the frame index ran (flat shading, every effect off): done.
    const bool varies = occlusionRan || shadowRan || ran(BouncePass::kName);
    Progress& p = stats.progress;
    p.frames = n;
    p.maxFrames = maxFrames;
    p.restarted = n == 1;
    if (!varies) {
        p.standardError = p.blurredError = 0.0;
    } else if (n >= 2) {
        const auto [raw, blurred] = accumulatedError(n, occlusionRan, shadowRan);
        p.standardError = raw;
        p.blurredError = blurred;
    }
    p.converged = !varies || n >= maxFrames ||
                  (n >= std::max(options.minFrames, 2) && p.blurredError >= 0.0 &&
                   p.blurredError <= options.tolerance);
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
    const size_t plane = gbuffer_.size.plane();
    double raw = 0.0, blurred = 0.0;
    const auto add = [&](const cl::Buffer& m2, int blurRadius) {
        const std::vector<float> v = ctx_.read<float>(m2, plane);
        double sum = 0.0;
        for (const uint32_t i : acc_.covered) sum += std::max(0.0f, v[i]);
        const double e = std::sqrt(sum * norm);
        raw = std::max(raw, e);
        blurred = std::max(blurred, e * blurNoiseFactor(blurRadius));
    };
    if (occlusionRan) add(shading_->visibilityM2, settings_.occlusionBlurRadius);
    if (shadowRan) add(shading_->shadowM2, settings_.shadowBlurRadius);
    return {raw, blurred};
}

FrameStats Renderer::renderFrame(const Camera& camera, const FrameSize& size,
                                 const std::vector<std::string>& aovs, uint32_t frameIndex, bool accumulate) {
    const auto t0 = std::chrono::steady_clock::now();
    ctx_.clearLaunches();
    FrameStats stats;
    stats.cameraDistance = camera.distance;
    stats.levels = levels_->select(camera.distance);
    const Settings& s = settings_;

    FrameInputs in{gbuffer_, regions_};
    in.view = shaderView(camera, size);
    in.semantic = s.mode == ShadingMode::Semantic;
    // Without the region test both levels give the same answer: evaluate one.
    in.twoLevels = in.semantic && stats.levels.twoLevels();
    in.t = in.twoLevels ? stats.levels.t : 0.0f;
    in.frameIndex = frameIndex;
    // Frames after the first of an estimate see the same camera, size and settings: the
    // G-buffer and regions of frame 0 are still in place.
    const bool reuse = accumulate && frameIndex > 0;
    const int n = int(frameIndex);

    const EffectState off = effectState(s, nodeFlags_);
    ShadingPasses& fx = *shading_;
    // Each effect's final buffer: blurred, or raw when its blur radius is 0.
    struct Effect {
        const char* name;
        const std::string& idle;
        int blurRadius;
        int planes;
        cl::Buffer& raw;
        cl::Buffer& blurred;
    };
    const Effect effects[] = {
        {"occlusion", off.occlusion, s.occlusionBlurRadius, 4, fx.occlusionRaw, fx.occlusionBlurred},
        {"bounce", off.bounce, s.bounceBlurRadius, 3, fx.bounceRaw, fx.bounceBlurred},
        {"shadow", off.shadow, s.shadowBlurRadius, 1, fx.shadowRaw, fx.shadowBlurred},
    };
    const auto finalResource = [](const Effect& e) {
        return e.blurRadius > 0 ? std::string(e.name) + "-blurred" : std::string(e.name);
    };

    // Coarse spheres stand for several atoms: where atoms are regions (the atom level, at
    // either blended level) the G-buffer draws atoms only, so LOD never changes a region.
    LodOptions lod;
    lod.enabled = s.lodEnabled && stats.levels.levelK != levels_->atomLevel() &&
                  stats.levels.levelK1 != levels_->atomLevel();
    lod.pixels = s.lodPixels;
    lod.forceLevel = lodForceLevel_;
    gbufferPass_.setLod(lod);

    PassGraph graph;
    graph.add({GBufferPass::kName,
               {},
               {"gbuffer"},
               [&] {
                   if (reuse) {
                       stats.gbuffer = acc_.last.gbuffer;
                       return;
                   }
                   stats.gbuffer = gbufferPass_.render(camera, size, gbuffer_);
                   if (!accumulate) return;
                   // Covered pixels, for refine()'s error estimate.
                   const size_t plane = gbuffer_.size.plane();
                   const std::vector<uint32_t> ids = ctx_.read<uint32_t>(gbuffer_.instanceId, plane);
                   acc_.covered.clear();
                   for (int y = 0; y < size.height; ++y)
                       for (int x = 0; x < size.width; ++x) {
                           const size_t i = size_t(y) * size_t(gbuffer_.size.pitch) + size_t(x);
                           if (ids[i] != SEMSHADE_BACKGROUND) acc_.covered.push_back(uint32_t(i));
                       }
               },
               ""});
    graph.add({LabelRegionsPass::kName,
               {"gbuffer"},
               {"regions"},
               [&] {
                   if (!reuse)
                       regionsPass_.run(scene_, *levels_, stats.levels, nodeFlags_, gbuffer_, regions_);
               },
               ""});
    // Progressive frames render into *Frame and fold into the *Raw means.
    const size_t plane = size.plane();
    graph.add({OcclusionPass::kName,
               {"gbuffer", "regions"},
               {"occlusion"},
               [&] {
                   fx.occlusion.run(in, s, accumulate ? fx.occlusionFrame : fx.occlusionRaw);
                   if (accumulate)
                       fx.accumulate(fx.occlusionFrame, fx.occlusionRaw, 4, plane, n, &fx.visibilityM2, 3);
               },
               off.occlusion});
    graph.add({"bounce",
               {"gbuffer", "regions"},
               {"bounce"},
               [&] {
                   fx.bounce.run(in, s, accumulate ? fx.bounceFrame : fx.bounceRaw);
                   if (accumulate) fx.accumulate(fx.bounceFrame, fx.bounceRaw, 3, plane, n, nullptr, 0);
               },
               off.bounce});
    graph.add({ShadowMarchPass::kName,
               {"gbuffer", "regions"},
               {"shadow"},
               [&] {
                   fx.shadow.run(in, s, accumulate ? fx.shadowFrame : fx.shadowRaw);
                   if (accumulate) fx.accumulate(fx.shadowFrame, fx.shadowRaw, 1, plane, n, &fx.shadowM2, 0);
               },
               off.shadow});
    for (const Effect& e : effects) {
        const std::string pass = std::string("blur-") + e.name;
        const std::string idle = e.blurRadius == 0 ? "blur radius is 0" : e.idle;
        BlurOptions o;
        o.radius = e.blurRadius;
        o.depthSigma = s.blurDepthSigma;
        o.normalPower = s.blurNormalPower;
        const Effect* ep = &e;
        graph.add({pass, {e.name, "gbuffer"}, {std::string(e.name) + "-blurred"},
                   [&fx, &in, ep, pass, o] { fx.blur.run(pass, in, ep->raw, ep->planes, o, fx.blurTemp, ep->blurred); },
                   idle});
    }
    std::vector<std::string> compositeReads = {"gbuffer"};
    CompositeInputs ci;
    for (int i = 0; i < 3; ++i) {
        const Effect& e = effects[i];
        if (!e.idle.empty()) continue; // the edge is removed: composite does not read a disabled effect
        compositeReads.push_back(finalResource(e));
        const cl::Buffer* b = e.blurRadius > 0 ? &e.blurred : &e.raw;
        if (i == 0) ci.occlusion = b;
        if (i == 1) ci.bounce = b;
        if (i == 2) ci.shadow = b;
    }
    graph.add({CompositePass::kName, compositeReads, {"composite"},
               [&] { compositePass_.run(gbuffer_, s, ci, composite_, display_); }, ""});

    std::vector<std::string> requested = {"composite"};
    for (const auto& a : aovs) requested.push_back(resourceOf(a, s));
    const PassGraph::Result result = graph.execute(requested);
    ctx_.finish();
    producedLastFrame_ = result.produced;
    stats.culled = result.culled;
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
    static const std::vector<std::string> names = {
        "position", "normal",  "depth",  "id",     "albedo",           "region",         "region-next",
        "occlusion", "visibility", "bounce", "shadow", "occlusion-blurred", "bounce-blurred", "shadow-blurred",
        "composite", "final"};
    return names;
}

const cl::Buffer* Renderer::bufferOf(const std::string& aov, int& planes, bool& isUint) {
    isUint = false;
    planes = 1;
    if (aov == "position") return planes = 3, &gbuffer_.position;
    if (aov == "normal") return planes = 3, &gbuffer_.normal;
    if (aov == "depth") return &gbuffer_.depth;
    if (aov == "region") return isUint = true, &regions_.regionK;
    if (aov == "region-next") return isUint = true, &regions_.regionK1;
    if (aov == "composite") return planes = 3, &composite_;
    const ShadingPasses& fx = *shading_;
    const Settings& s = settings_;
    if (aov == "occlusion") return planes = 4, &fx.occlusionRaw;
    if (aov == "occlusion-blurred") return planes = 4, s.occlusionBlurRadius > 0 ? &fx.occlusionBlurred : &fx.occlusionRaw;
    if (aov == "bounce") return planes = 3, &fx.bounceRaw;
    if (aov == "bounce-blurred") return planes = 3, s.bounceBlurRadius > 0 ? &fx.bounceBlurred : &fx.bounceRaw;
    if (aov == "shadow") return &fx.shadowRaw;
    if (aov == "shadow-blurred") return s.shadowBlurRadius > 0 ? &fx.shadowBlurred : &fx.shadowRaw;
    return nullptr;
}

io::Image Renderer::readAov(const std::string& name) {
    const std::string res = resourceOf(name, settings_);
    if (std::find(producedLastFrame_.begin(), producedLastFrame_.end(), res) == producedLastFrame_.end())
        throw std::logic_error("buffer '" + name + "' was not rendered in the last frame (request it in render())");
    const FrameSize& fs = gbuffer_.size;
    io::Image img;
    img.width = fs.width;
    img.height = fs.height;
    const size_t plane = fs.plane();
    const auto unpad = [&](const auto& raw, auto& dst, int planes) {
        dst.resize(img.pixelCount() * planes);
        for (int y = 0; y < fs.height; ++y)
            for (int x = 0; x < fs.width; ++x)
                for (int c = 0; c < planes; ++c)
                    dst[(size_t(y) * fs.width + x) * planes + c] = raw[c * plane + size_t(y) * fs.pitch + x];
    };
    if (name == "id") {
        img.isUint = true;
        img.channels = {"instance", "atom"};
        std::vector<uint32_t> raw = ctx_.read<uint32_t>(gbuffer_.instanceId, plane);
        const auto atoms = ctx_.read<uint32_t>(gbuffer_.atomId, plane);
        raw.insert(raw.end(), atoms.begin(), atoms.end());
        unpad(raw, img.uints, 2);
        return img;
    }
    if (name == "albedo" || name == "final") {
        // Packed 8-bit sRGB: albedo is returned linear, the display image as encoded values.
        const auto raw = ctx_.read<uint32_t>(name == "albedo" ? gbuffer_.albedo : display_, plane);
        std::vector<uint32_t> packed;
        unpad(raw, packed, 1);
        img.channels = {"R", "G", "B"};
        img.floats.resize(img.pixelCount() * 3);
        for (size_t i = 0; i < img.pixelCount(); ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = float(packed[i] >> (8 * c) & 255u) / 255.0f;
                img.floats[i * 3 + c] = name == "albedo" ? srgbToLinear(v) : v;
            }
        return img;
    }
    if (name == "visibility") {
        img.channels = {"Y"};
        std::vector<float> raw = ctx_.read<float>(shading_->occlusionRaw, plane * 4);
        raw.erase(raw.begin(), raw.begin() + 3 * plane);
        unpad(raw, img.floats, 1);
        return img;
    }
    int planes = 1;
    bool isUint = false;
    const cl::Buffer* b = bufferOf(name, planes, isUint);
    if (!b) throw std::invalid_argument("unknown buffer '" + name + "'");
    static const std::vector<std::string> xyz = {"X", "Y", "Z"}, rgb = {"R", "G", "B"};
    if (isUint) {
        img.isUint = true;
        img.channels = {name};
        unpad(ctx_.read<uint32_t>(*b, plane * planes), img.uints, planes);
    } else {
        static const std::vector<std::string> rgbv = {"R", "G", "B", "visibility"};
        img.channels = planes == 4   ? rgbv
                       : planes == 3 ? (name == "position" || name == "normal" ? xyz : rgb)
                                     : std::vector<std::string>{name == "depth" ? "Z" : "Y"};
        unpad(ctx_.read<float>(*b, plane * planes), img.floats, planes);
    }
    return img;
}

} // namespace semshade
