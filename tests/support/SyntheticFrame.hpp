// Known-answer inputs for the shading passes: an analytic G-buffer of planes and spheres
// ray-cast on the host in double precision, uploaded in exactly the formats of
// kernels/shared/frame_layout.h (as LabelRegionsPass would write them).
#pragma once

#include "passes/FrameInputs.hpp"
#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"
#include "shared/regions.h"

#include <cmath>
#include <cstring>
#include <glm/glm.hpp>
#include <limits>
#include <vector>

namespace semshade::test {

struct Primitive {
    enum Kind { Sphere, Plane } kind = Sphere;
    glm::dvec3 centre{0.0};              ///< sphere centre, or a point on the plane (view space, Å)
    double radius = 1.0;                 ///< sphere only
    glm::dvec3 normal{0.0, 0.0, -1.0};   ///< plane only (towards the viewer)
    uint32_t region = 1, regionNext = 1; ///< full ids at level k and k+1
    uint32_t flags = 15;                 ///< SEMSHADE_FLAG_*
    uint32_t albedo = 0xffb0b0b0u;       ///< 0xAABBGGRR sRGB
};

struct HostFrame {
    FrameSize size;
    SemshadeView view{};
    std::vector<float> depth, position, normal; ///< planar like the device buffers
    std::vector<uint32_t> region, regionNext, flags, albedo, instance;

    float depthAt(int x, int y) const { return depth[size_t(y) * size.pitch + x]; }
    glm::dvec3 positionAt(int x, int y) const {
        const size_t o = size_t(y) * size.pitch + x, p = size.plane();
        return {position[o], position[o + p], position[o + 2 * p]};
    }
    glm::dvec3 normalAt(int x, int y) const {
        const size_t o = size_t(y) * size.pitch + x, p = size.plane();
        return {normal[o], normal[o + p], normal[o + 2 * p]};
    }
    bool background(int x, int y) const {
        return instance[size_t(y) * size.pitch + x] == SEMSHADE_BACKGROUND;
    }
};

/// Perspective view (fovY degrees) or orthographic (orthoHeight > 0) of `prims`.
inline HostFrame raycast(int width, int height, const std::vector<Primitive>& prims,
                         double fovYDegrees = 40.0, double orthoHeight = 0.0) {
    HostFrame f;
    f.size = FrameSize::of(width, height);
    const double aspect = double(width) / height;
    const double sy =
        orthoHeight > 0 ? 0.5 * orthoHeight : std::tan(0.5 * fovYDegrees * 3.14159265358979 / 180);
    f.view = SemshadeView{};
    f.view.width = uint32_t(width);
    f.view.height = uint32_t(height);
    f.view.pitch = uint32_t(f.size.pitch);
    f.view.orthographic = orthoHeight > 0 ? 1u : 0u;
    f.view.sx = float(sy * aspect);
    f.view.sy = float(sy);
    f.view.nearZ = orthoHeight > 0 ? 0.0f : 0.1f; // no jitter: the pixel centres
    const size_t plane = f.size.plane();
    f.depth.assign(plane, 0.0f);
    f.position.assign(3 * plane, 0.0f);
    f.normal.assign(3 * plane, 0.0f);
    f.region.assign(plane, 0);
    f.regionNext.assign(plane, 0);
    f.flags.assign(plane, 0);
    f.albedo.assign(plane, 0);
    f.instance.assign(plane, SEMSHADE_BACKGROUND);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double u = ((x + 0.5) * 2.0 / width - 1.0) * sy * aspect;
            const double v = (1.0 - (y + 0.5) * 2.0 / height) * sy;
            const glm::dvec3 o = orthoHeight > 0 ? glm::dvec3(u, v, 0) : glm::dvec3(0.0);
            const glm::dvec3 d = orthoHeight > 0 ? glm::dvec3(0, 0, 1) : glm::dvec3(u, v, 1);
            double best = std::numeric_limits<double>::max();
            int hit = -1;
            glm::dvec3 n{};
            for (size_t i = 0; i < prims.size(); ++i) {
                const Primitive& p = prims[i];
                double t = -1;
                glm::dvec3 ni{};
                if (p.kind == Primitive::Plane) {
                    const double den = glm::dot(p.normal, d);
                    if (std::abs(den) < 1e-12) continue;
                    t = glm::dot(p.centre - o, p.normal) / den;
                    ni = den < 0 ? p.normal : -p.normal;
                } else {
                    const glm::dvec3 oc = o - p.centre;
                    const double a = glm::dot(d, d), b = glm::dot(oc, d),
                                 c = glm::dot(oc, oc) - p.radius * p.radius;
                    const double disc = b * b - a * c;
                    if (disc < 0) continue;
                    t = (-b - std::sqrt(disc)) / a;
                    ni = glm::normalize(o + t * d - p.centre);
                }
                if (t > f.view.nearZ && t < best) {
                    best = t;
                    hit = int(i);
                    n = ni;
                }
            }
            if (hit < 0) continue;
            const size_t k = size_t(y) * f.size.pitch + x;
            const glm::dvec3 pos = o + best * d;
            f.depth[k] = float(pos.z);
            for (int c = 0; c < 3; ++c) {
                f.position[k + c * plane] = float(pos[c]);
                f.normal[k + c * plane] = float(n[c]);
            }
            f.region[k] = prims[hit].region;
            f.regionNext[k] = prims[hit].regionNext;
            f.flags[k] = prims[hit].flags;
            f.albedo[k] = prims[hit].albedo;
            f.instance[k] = uint32_t(hit);
        }
    return f;
}

/// Uploads `f` into device buffers, packing depthRegion as LabelRegionsPass does.
inline void upload(cl::Context& ctx, const HostFrame& f, GBuffer& g, RegionBuffers& r) {
    g.allocate(ctx, f.size);
    r.allocate(ctx, f.size);
    const size_t plane = f.size.plane();
    std::vector<uint32_t> packed(2 * plane);
    for (size_t i = 0; i < plane; ++i) {
        const bool bg = f.instance[i] == SEMSHADE_BACKGROUND;
        uint32_t bits;
        std::memcpy(&bits, &f.depth[i], 4);
        packed[2 * i] = bg ? SEMSHADE_FAR_DEPTH_BITS : bits;
        const bool casts = !bg && (f.flags[i] & SEMSHADE_FLAG_CASTS_OCCLUSION);
        packed[2 * i + 1] =
            casts ? semshade_pack_region(f.region[i]) | semshade_pack_region(f.regionNext[i]) << 16 : 0u;
    }
    ctx.write(g.depth, f.depth);
    ctx.write(g.position, f.position);
    ctx.write(g.normal, f.normal);
    ctx.write(g.albedo, f.albedo);
    ctx.write(g.instanceId, f.instance);
    ctx.write(g.atomId, f.instance);
    ctx.write(r.depthRegion, packed);
    ctx.write(r.flags, f.flags);
    ctx.write(r.regionK, f.region);
    ctx.write(r.regionK1, f.regionNext);
}

inline FrameInputs frameInputs(const HostFrame& f, const GBuffer& g, const RegionBuffers& r, float t = 0.0f) {
    FrameInputs in{g, r};
    in.view = f.view;
    in.t = t;
    in.twoLevels = t > 0.0f && t < 1.0f;
    return in;
}

} // namespace semshade::test
