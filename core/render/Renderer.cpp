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

Renderer::Renderer(cl::Context& ctx, const Scene& scene) : ctx_(ctx), scene_(scene), gbufferPass_(ctx) {
    gbufferPass_.setScene(scene);
}

FrameStats Renderer::render(const Camera& camera, const FrameSize& size) {
    const auto t0 = std::chrono::steady_clock::now();
    ctx_.clearLaunches();
    camera_ = camera;
    FrameStats stats;
    stats.gbuffer = gbufferPass_.render(camera, size, gbuffer_);
    ctx_.finish();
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
    static const std::vector<std::string> names = {"position", "normal", "depth", "id", "albedo", "final"};
    return names;
}

io::Image Renderer::readPlanes(const cl::Buffer& b, int planes, std::vector<std::string> channels) {
    const FrameSize& s = gbuffer_.size;
    const auto raw = ctx_.read<float>(b, s.plane() * planes);
    io::Image img;
    img.width = s.width;
    img.height = s.height;
    img.channels = std::move(channels);
    img.floats.resize(img.pixelCount() * planes);
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x)
            for (int c = 0; c < planes; ++c)
                img.floats[(size_t(y) * s.width + x) * planes + c] = raw[c * s.plane() + size_t(y) * s.pitch + x];
    return img;
}

io::Image Renderer::readUintPlanes(const std::vector<const cl::Buffer*>& bufs, std::vector<std::string> channels) {
    const FrameSize& s = gbuffer_.size;
    io::Image img;
    img.width = s.width;
    img.height = s.height;
    img.channels = std::move(channels);
    img.isUint = true;
    const size_t nc = bufs.size();
    img.uints.resize(img.pixelCount() * nc);
    for (size_t c = 0; c < nc; ++c) {
        const auto raw = ctx_.read<uint32_t>(*bufs[c], s.plane());
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x)
                img.uints[(size_t(y) * s.width + x) * nc + c] = raw[size_t(y) * s.pitch + x];
    }
    return img;
}

io::Image Renderer::readAov(const std::string& name) {
    if (name == "position") return readPlanes(gbuffer_.position, 3, {"X", "Y", "Z"});
    if (name == "normal") return readPlanes(gbuffer_.normal, 3, {"X", "Y", "Z"});
    if (name == "depth") return readPlanes(gbuffer_.depth, 1, {"Z"});
    if (name == "id") return readUintPlanes({&gbuffer_.instanceId, &gbuffer_.atomId}, {"instance", "atom"});
    if (name == "albedo" || name == "final") {
        const io::Image packed = readUintPlanes({&gbuffer_.albedo}, {"rgba"});
        const io::Image normal = name == "final" ? readPlanes(gbuffer_.normal, 3, {"X", "Y", "Z"}) : io::Image{};
        io::Image img;
        img.width = packed.width;
        img.height = packed.height;
        img.channels = {"R", "G", "B"};
        img.floats.resize(img.pixelCount() * 3);
        for (size_t i = 0; i < img.pixelCount(); ++i) {
            const uint32_t c = packed.uints[i];
            float rgb[3] = {srgbToLinear((c & 255) / 255.0f), srgbToLinear((c >> 8 & 255) / 255.0f),
                            srgbToLinear((c >> 16 & 255) / 255.0f)};
            if (name == "final") {
                // Preview shading until the composite pass exists: a head light, Lambert, on a
                // dark background, display-encoded.
                const bool bg = (c >> 24) == 0;
                const float ndl = bg ? 0.0f : std::max(0.0f, -normal.floats[i * 3 + 2]);
                for (float& v : rgb) v = bg ? 0.06f : linearToSrgb(v * (0.15f + 0.85f * ndl));
            }
            for (int k = 0; k < 3; ++k) img.floats[i * 3 + k] = rgb[k];
        }
        return img;
    }
    throw std::invalid_argument("unknown buffer '" + name + "'");
}

} // namespace semshade
