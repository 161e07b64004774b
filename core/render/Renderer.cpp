#include "render/Renderer.hpp"

#include "shared/gbuffer_types.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

namespace semshade {

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linearToSrgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// The screen-space effects and their buffers (occlusion, bounce, shadow, blurs).
class ShadingPasses {
  public:
    explicit ShadingPasses(cl::Context&) {}
};

Renderer::Renderer(cl::Context& ctx, const Scene& scene)
    : ctx_(ctx), scene_(scene), gbufferPass_(ctx), regionsPass_(ctx), compositePass_(ctx),
      shading_(std::make_unique<ShadingPasses>(ctx)) {
    gbufferPass_.setScene(scene);
    setSettings(Settings{});
}

Renderer::~Renderer() = default;

void Renderer::setSettings(const Settings& s) {
    auto levels = std::make_unique<RegionLevels>(scene_, s); // validates first: nothing changes on error
    unknownPaths_.clear();
    nodeFlags_ = resolveRegionFlags(scene_, s, &unknownPaths_);
    levels_ = std::move(levels);
    settings_ = s;
}

namespace {
// Resource each AOV reads (what the graph must produce).
std::string resourceOf(const std::string& aov) {
    static const std::map<std::string, std::string> m = {
        {"position", "gbuffer"},   {"normal", "gbuffer"},        {"depth", "gbuffer"},
        {"id", "gbuffer"},         {"albedo", "gbuffer"},        {"region", "regions"},
        {"region-next", "regions"}, {"composite", "composite"},  {"final", "composite"}};
    const auto it = m.find(aov);
    if (it == m.end()) throw std::invalid_argument("unknown buffer '" + aov + "'");
    return it->second;
}
} // namespace

FrameStats Renderer::render(const Camera& camera, const FrameSize& size, const std::vector<std::string>& aovs) {
    const auto t0 = std::chrono::steady_clock::now();
    ctx_.clearLaunches();
    FrameStats stats;
    stats.cameraDistance = camera.distance;
    stats.levels = levels_->select(camera.distance);
    const Settings& s = settings_;

    PassGraph graph;
    graph.add({GBufferPass::kName, {}, {"gbuffer"}, [&] { stats.gbuffer = gbufferPass_.render(camera, size, gbuffer_); }, ""});
    graph.add({LabelRegionsPass::kName, {"gbuffer"}, {"regions"},
               [&] { regionsPass_.run(scene_, *levels_, stats.levels, nodeFlags_, gbuffer_, regions_); }, ""});
    graph.add({CompositePass::kName, {"gbuffer"}, {"composite"},
               [&] { compositePass_.run(gbuffer_, s, CompositeInputs{}, composite_, display_); }, ""});

    std::vector<std::string> requested = {"composite"};
    for (const auto& a : aovs) requested.push_back(resourceOf(a));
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
    static const std::vector<std::string> names = {"position", "normal", "depth",  "id",         "albedo",
                                                   "region",   "region-next", "composite", "final"};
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
    return nullptr;
}

io::Image Renderer::readAov(const std::string& name) {
    const std::string res = resourceOf(name);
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
        img.channels = planes == 3 ? (name == "composite" ? rgb : xyz) : std::vector<std::string>{name == "depth" ? "Z" : "Y"};
        unpad(ctx_.read<float>(*b, plane * planes), img.floats, planes);
    }
    return img;
}

} // namespace semshade
