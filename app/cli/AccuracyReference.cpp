// AccuracyReference (AccuracyReference.hpp): the reference cache's key and file format, and
// tracing on a miss.
#include "AccuracyReference.hpp"

#include "CliProgress.hpp"
#include "io/AtomicFile.hpp"
#include "preset/Preset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

namespace semshade::cli {
namespace {

// Everything the reference depends on: the sample counts, blur radii and march steps of the
// screen-space passes are reset first, so retuning them keeps the cache valid.
std::string referenceKey(const ReferenceRequest& r, const Settings& base) {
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
                  r.camera.distance.value_or(-1.0), r.camera.viewDir.x, r.camera.viewDir.y,
                  r.camera.viewDir.z, r.camera.up.x, r.camera.up.y, r.camera.up.z);
    return "semshade reference 1\n" + r.scene + "\n" + r.viewName + " " + cam + "\n" +
           std::to_string(r.width) + "x" + std::to_string(r.height) + " " + std::to_string(r.rays) + " " +
           toString(r.mode) + "\n" + presetToJson(s);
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

} // namespace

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

nlohmann::json errorsJson(const Errors& e) {
    return {{"visibility_rmse", e.visRmse},
            {"visibility_mae", e.visMae},
            {"image_rmse", e.imgRmse},
            {"image_mae", e.imgMae}};
}

ReferenceFrame referenceFor(ReferenceTracer& tracer, const Camera& camera, const Settings& base,
                            const ReferenceRequest& request) {
    const std::string key = referenceKey(request, base);
    const std::filesystem::path cached = request.cacheDir.empty()
                                             ? std::filesystem::path()
                                             : std::filesystem::path(request.cacheDir) /
                                                   ("reference-" + request.viewName + "-" +
                                                    std::to_string(std::hash<std::string>{}(key)) + ".bin");
    ReferenceFrame ref;
    if (!cached.empty() && loadReference(cached, key, ref)) {
        ref.mode = request.mode;
        if (!quiet())
            std::fprintf(stderr, "semshade: %s reference read from %s\n", request.tag.c_str(),
                         cached.string().c_str());
        return ref;
    }
    tracer.setView(camera, base);
    ReferenceOptions ro;
    ro.mode = request.mode;
    ro.rays = request.rays;
    ro.threads = request.threads;
    ro.progress = &progress();
    ro.progressName = request.tag + " reference";
    ref = tracer.render(request.width, request.height, ro);
    if (!cached.empty()) saveReference(cached, key, ref);
    return ref;
}

} // namespace semshade::cli
