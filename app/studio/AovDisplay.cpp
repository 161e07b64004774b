// Buffer display for the inspector (AovDisplay.hpp): any AOV to 8-bit RGBA, raw values under a pixel.
#include "AovDisplay.hpp"

#include "io/Resample.hpp"
#include "render/Renderer.hpp"
#include "shared/gbuffer_types.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace semshade::studio {
namespace {

uint8_t toByte(float v) {
    return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

void put(DisplayImage& d, size_t p, float r, float g, float b) {
    d.rgba[p * 4 + 0] = toByte(r);
    d.rgba[p * 4 + 1] = toByte(g);
    d.rgba[p * 4 + 2] = toByte(b);
    d.rgba[p * 4 + 3] = 255;
}

bool isBackgroundId(uint32_t v) {
    return v == SEMSHADE_BACKGROUND || v == 0u;
}

} // namespace

uint32_t hashColor(uint32_t id) {
    // Murmur3 finaliser, then lift every channel above 48 so no id is (near) black.
    uint32_t h = id;
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    const uint32_t r = 48 + (h & 255u) * 207 / 255, g = 48 + (h >> 8 & 255u) * 207 / 255,
                   b = 48 + (h >> 16 & 255u) * 207 / 255;
    return r | g << 8 | b << 16 | 0xff000000u;
}

DisplayImage toDisplay(const std::string& name, const io::Image& img) {
    DisplayImage d;
    d.width = img.width;
    d.height = img.height;
    const size_t n = img.pixelCount();
    d.rgba.assign(n * 4, 0);
    for (size_t p = 0; p < n; ++p)
        d.rgba[p * 4 + 3] = 255;
    const size_t c = size_t(std::max(img.channelCount(), 1));
    if (img.isUint) {
        // id: colour by instance (first channel); region ids colour directly.
        for (size_t p = 0; p < n; ++p) {
            const uint32_t v = img.uints[p * c];
            if (isBackgroundId(v) && name != "id") continue;
            if (v == SEMSHADE_BACKGROUND) continue;
            const uint32_t col = hashColor(v);
            for (int k = 0; k < 3; ++k)
                d.rgba[p * 4 + k] = uint8_t(col >> (8 * k) & 255u);
        }
        return d;
    }
    if (img.floats.size() < n * c) return d;
    const auto f = [&](size_t p, size_t k) { return img.floats[p * c + std::min(k, c - 1)]; };
    if (name == "final") {
        for (size_t p = 0; p < n; ++p)
            put(d, p, f(p, 0), f(p, 1), f(p, 2));
        return d;
    }
    if (name == "normal") {
        for (size_t p = 0; p < n; ++p) {
            if (f(p, 0) == 0.0f && f(p, 1) == 0.0f && f(p, 2) == 0.0f) continue;
            put(d, p, 0.5f * f(p, 0) + 0.5f, 0.5f * f(p, 1) + 0.5f, 0.5f * f(p, 2) + 0.5f);
        }
        return d;
    }
    if (name == "depth" || name == "position") {
        // Normalised over the foreground (depth 0 / position 0 is background): near bright.
        std::vector<float> lo(c, std::numeric_limits<float>::max()),
            hi(c, std::numeric_limits<float>::lowest());
        const auto fg = [&](size_t p) {
            for (size_t k = 0; k < c; ++k)
                if (f(p, k) != 0.0f) return true;
            return false;
        };
        for (size_t p = 0; p < n; ++p)
            if (fg(p))
                for (size_t k = 0; k < c; ++k)
                    lo[k] = std::min(lo[k], f(p, k)), hi[k] = std::max(hi[k], f(p, k));
        for (size_t p = 0; p < n; ++p) {
            if (!fg(p)) continue;
            float v[3];
            for (size_t k = 0; k < 3; ++k) {
                const size_t kk = std::min(k, c - 1);
                const float range = hi[kk] - lo[kk];
                v[k] = range > 0.0f ? (f(p, kk) - lo[kk]) / range : 0.5f;
                if (name == "depth") v[k] = 1.0f - 0.85f * v[k];
            }
            put(d, p, v[0], v[1], v[2]);
        }
        return d;
    }
    // Linear quantities (composite, albedo, occlusion, bounce, shadow, visibility): clamp and
    // sRGB-encode; one channel is grey. Occlusion's fourth channel (visibility) is not shown.
    for (size_t p = 0; p < n; ++p) {
        if (c == 1) {
            const float v = linearToSrgb(f(p, 0));
            put(d, p, v, v, v);
        } else {
            put(d, p, linearToSrgb(f(p, 0)), linearToSrgb(f(p, 1)), linearToSrgb(f(p, 2)));
        }
    }
    return d;
}

std::string probeText(const io::Image& img, int x, int y) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return {};
    const size_t c = size_t(img.channelCount());
    const size_t p = size_t(y) * size_t(img.width) + size_t(x);
    std::string out;
    char buf[96];
    for (size_t k = 0; k < c; ++k) {
        const std::string& ch = img.channels[k];
        if (img.isUint) {
            const uint32_t v = img.uints[p * c + k];
            if (v == SEMSHADE_BACKGROUND)
                std::snprintf(buf, sizeof buf, "%s background", ch.c_str());
            else
                std::snprintf(buf, sizeof buf, "%s %u", ch.c_str(), v);
        } else {
            std::snprintf(buf, sizeof buf, "%s %.5g", ch.c_str(), double(img.floats[p * c + k]));
        }
        out += (out.empty() ? "" : "  ") + std::string(buf);
    }
    return out;
}

io::Image shrinkNearest(const io::Image& image, int width) {
    if (width <= 0 || image.width <= width) return image;
    const int height = std::max(1, int(std::lround(double(image.height) * width / image.width)));
    return io::resizeNearest(image, width, height);
}

} // namespace semshade::studio
