// bench accuracy's object-space ground truth for one view — traced by core/reference, or read
// from a cache directory when every input that shapes it (scene, camera, size, rays, mode and
// the preset less the screen-space passes' own knobs) matches the cached key — and how a
// screen-space image is measured against it.
#pragma once

#include "preset/Settings.hpp"
#include "reference/ReferenceTracer.hpp"
#include "render/Camera.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace semshade::cli {

struct ReferenceRequest {
    std::string scene, viewName;
    CameraSpec camera;
    int width = 0, height = 0, rays = 0, threads = 0;
    ReferenceMode mode = ReferenceMode::Matched;
    std::string cacheDir; ///< empty: always trace
    std::string tag;      ///< progress label, "[1/5] stage1"
};

/// A W×H target image: visibility and display RGB (sRGB-encoded values in [0, 1]).
struct Target {
    std::vector<float> vis, rgb;
};

struct Errors {
    double visRmse = 0, visMae = 0, imgRmse = 0, imgMae = 0;
};

/// RMSE and MAE of visibility and of the image (mean over RGB) over the pixels in `mask`.
Errors compare(const Target& a, const Target& b, const std::vector<uint8_t>& mask);
/// Bilinear resampling of an interleaved image (pixel centres aligned) to W×H.
std::vector<float> resample(const std::vector<float>& src, int sw, int sh, int channels, int W, int H);
nlohmann::json errorsJson(const Errors& e);

/// The reference for `request`, rendered with `tracer` from `camera` and `base`, or the cached one.
ReferenceFrame referenceFor(ReferenceTracer& tracer, const Camera& camera, const Settings& base,
                            const ReferenceRequest& request);

} // namespace semshade::cli
