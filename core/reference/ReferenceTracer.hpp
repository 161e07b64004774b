// Object-space ground truth for the screen-space passes: traces the scene's actual spheres
// (instances × template atoms through a two-level BVH, templates stored once) from the exact
// surface point of every pixel, in double precision on the host's cores.
//
// What it estimates, per pixel x with normal n, in view space (the passes' space):
//
//  - occlusion, with the rules of kernels/occlusion.cl: cosine-distributed directions ω
//    (Malley), a near and a far radius whose visibilities multiply, only occluders that cast
//    occlusion and (semantic mode) lie in another region than x at the evaluated level count,
//    the two levels k, k+1 blended with the same t, the same directional environment light
//    (unoccluded near directions, times V_far), the same strength blend and receives flag.
//    The distance semantics is a ReferenceMode:
//      Matched   — the kernel's own estimator: sample points q = x + λ R ω, λ uniform in
//                  [0, 1); q is occluded iff it lies inside a counting sphere. This is what the
//                  screen-space kernel approximates (it replaces "inside a sphere" by "behind
//                  the depth buffer by less than R"), so errors against it are the screen-space
//                  approximation and sampling errors alone.
//      Hit       — ray-traced AO with a maximum distance: ω is blocked iff the ray hits a
//                  counting sphere within R (near and far multiplied).
//      Unbounded — the usual ray-tracer AO: ω is blocked iff the ray hits a counting sphere at
//                  any distance (one set of rays, no far factor), comparable with other renderers.
//    Differences that are inherent to screen space (the kernel cannot do better): occluders off
//    screen, behind the eye or hidden behind other surfaces; the depth buffer's unknown
//    thickness; the region of a sample taken from the visible surface in front of it; the
//    depth bias (occlusion.bias); 16-bit packed region ids (one collision in 65535).
//  - key-light shadow: one ray from x toward the key light, blocked iff it hits a sphere that
//    casts shadows (and, semantic, lies in another region) within shadow.max_distance; only
//    receives-shadow pixels; levels blended with t. Exact per pixel (no sampling noise).
//
// Standard error: each pixel's estimate is a smooth function of per-ray means; its standard
// error is the delta-method one from the per-ray sample covariance (ReferenceFrame::visibilityError).
#pragma once

#include "preset/Settings.hpp"
#include "reference/Bvh.hpp"
#include "render/Camera.hpp"
#include "scene/RegionLevels.hpp"
#include "scene/Scene.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace semshade {

class ProgressSink;

enum class ReferenceMode { Matched, Hit, Unbounded };
ReferenceMode parseReferenceMode(const std::string& name); ///< matched|hit|unbounded, else throws
const char* toString(ReferenceMode m);

struct ReferenceOptions {
    ReferenceMode mode = ReferenceMode::Matched;
    int rays = 1024;   ///< per pixel and radius
    uint64_t seed = 1; ///< pseudo-random stream (independent per pixel)
    int threads = 0;   ///< 0: every hardware thread
    /// Where the rows traced so far are reported (optional), as a step of this name.
    ProgressSink* progress = nullptr;
    std::string progressName = "tracing reference";
};

/// One pixel's estimate.
struct ReferenceSample {
    double visibility = 1.0;   ///< V after strength (1 on non-receivers and background)
    double error = 0.0;        ///< standard error of `visibility`
    double rgb[3] = {0, 0, 0}; ///< directional environment light (occlusion planes 0..2)
    double shadow = 0.0;       ///< blocked fraction of the key light
};

struct ReferenceFrame {
    int width = 0, height = 0;
    ReferenceMode mode = ReferenceMode::Matched;
    int rays = 0;
    double seconds = 0.0;
    std::vector<uint8_t> surface;         ///< 1 where the pixel-centre ray hit a sphere
    std::vector<uint32_t> instance, atom; ///< the sphere hit (SEMSHADE_BACKGROUND elsewhere)
    std::vector<float> depth;             ///< view z of the hit, 0 on background
    std::vector<float> visibility, visibilityError, shadow; ///< one per pixel
    std::vector<float> occlusionRgb;                        ///< 3 per pixel (interleaved)
    double meanError() const; ///< mean standard error of visibility over surface pixels
    double maxError() const;
};

class ReferenceTracer {
  public:
    /// Builds one BVH per template (template-local, camera-independent). Keeps a reference to
    /// `scene`, which must outlive the tracer.
    explicit ReferenceTracer(const Scene& scene);
    ~ReferenceTracer();

    /// Places every instance in the camera's view space and builds the instance BVH; takes the
    /// region levels (selected by the camera distance), the region flags and the shading
    /// parameters. Throws std::invalid_argument for invalid levels (as Renderer::setSettings).
    void setView(const Camera& camera, const Settings& settings);

    /// Nearest sphere hit by the ray o + t d (view space, d unit), t ≥ 0 and view z ≥ zMin.
    struct Hit {
        bool hit = false;
        uint32_t instance = 0, atom = 0;
        double t = 0.0;
        glm::dvec3 point{0.0}, normal{0.0};
    };
    Hit closestHit(const glm::dvec3& o, const glm::dvec3& d, double zMin = -1e300) const;

    /// The estimate at a surface point x with unit normal n of sphere (instance, atom), which
    /// is never its own occluder. `stream` selects the pseudo-random numbers.
    ReferenceSample shade(const glm::dvec3& x, const glm::dvec3& n, uint32_t instance, uint32_t atom,
                          ReferenceMode mode, int rays, uint64_t stream) const;

    /// Every pixel of a width × height image of the camera given to setView (pixel centres, as
    /// kernels/shared/view.h), in parallel.
    ReferenceFrame render(int width, int height, const ReferenceOptions& options) const;

    size_t bytes() const; ///< BVHs and per-instance data

  private:
    struct Query;
    struct Impl;
    uint32_t pointOccluders(const glm::dvec3& q, const Query& query) const;
    uint32_t rayBlockers(const glm::dvec3& o, const glm::dvec3& d, double tMax, const Query& query) const;
    uint32_t instanceMask(uint32_t instance, const Query& query, uint32_t& perAtom) const;

    const Scene& scene_;
    std::vector<Bvh> templateBvh_;
    std::unique_ptr<Impl> view_;
};

} // namespace semshade
