// BouncePass against a double-precision host reference of the same estimator: the same
// directions (kernels/shared/sampling.h sequences and rotations, φ via cos/sin rather than the
// kernel's angle sums), the same fixed-step sender search over the uploaded depthRegion, and
// the documented form factor, in double. A direction whose search float arithmetic cannot
// decide (a depth within a band of the hit window, a projection at a pixel edge whose
// neighbour would change the outcome or the sender, a step at the near plane) makes its pixel
// ambiguous; those are excluded and counted, every other pixel must match. Both lane widths.
#include "TestDevice.hpp"
#include "passes/BouncePass.hpp"
#include "shared/sampling.h"
#include "support/SyntheticFrame.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <memory>
#include <sstream>

namespace semshade {
namespace {

using test::HostFrame;
using test::Primitive;

std::vector<cl::Context*> contexts() {
    return test::bothLaneWidths();
}

struct Options {
    float t = 0.0f;
    bool semantic = true;
    std::string buildOptions;
};

FrameInputs inputsFor(const HostFrame& f, const GBuffer& g, const RegionBuffers& r, const Options& o) {
    FrameInputs in = test::frameInputs(f, g, r, o.t);
    in.semantic = o.semantic;
    return in;
}

struct DeviceResult {
    std::vector<float> out; ///< 3 planes
    std::vector<uint32_t> packed;
};

DeviceResult runDevice(cl::Context& ctx, const HostFrame& f, const Settings& s, const Options& o = {}) {
    GBuffer g;
    RegionBuffers r;
    test::upload(ctx, f, g, r);
    BouncePass pass(ctx, o.buildOptions);
    cl::Buffer out;
    ctx.clearLaunches();
    pass.run(inputsFor(f, g, r, o), s, out);
    EXPECT_EQ(ctx.launches().size(), 1u);
    if (!ctx.launches().empty()) {
        EXPECT_EQ(ctx.launches()[0].kernel, BouncePass::kKernel);
    }
    return {ctx.read<float>(out, 3 * f.size.plane()), ctx.read<uint32_t>(r.depthRegion, 2 * f.size.plane())};
}

double bitsToFloat(uint32_t b) {
    float f;
    std::memcpy(&f, &b, 4);
    return f;
}

double srgbToLinear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

struct RefPixel {
    double rgb[3] = {0, 0, 0};
    bool ambiguous = false;
};

/// The reference for one pixel; see the file comment.
RefPixel referencePixel(const HostFrame& f, const std::vector<uint32_t>& packed,
                        const SemshadeBounceParams& P, bool halton, int x, int y) {
    RefPixel out;
    const size_t i = size_t(y) * f.size.pitch + x;
    if (packed[2 * i] == SEMSHADE_FAR_DEPTH_BITS || !(f.flags[i] & SEMSHADE_FLAG_RECEIVES_OCCLUSION))
        return out;
    if (P.samples == 0 || P.steps == 0) return out;
    const double W = f.size.width, H = f.size.height;
    const double z = bitsToFloat(packed[2 * i]);
    auto pixelPos = [&](int px, int py, double d) {
        const double u = ((px + 0.5) * (2.0 / W) - 1.0) * P.view.sx,
                     v = (1.0 - (py + 0.5) * (2.0 / H)) * P.view.sy;
        return P.view.orthographic ? glm::dvec3(u, v, d) : glm::dvec3(u * d, v * d, d);
    };
    const glm::dvec3 X = pixelPos(x, y, z), n = f.normalAt(x, y);
    const double sg = std::copysign(1.0, n.z), a = -1.0 / (sg + n.z), c = n.x * n.y * a;
    const glm::dvec3 T{1.0 + sg * n.x * n.x * a, sg * c, -sg * n.x}, B{c, sg + n.y * n.y * a, -n.y};
    const uint32_t reg = packed[2 * i + 1];
    const uint32_t self[2] = {P.semantic ? reg & 0xffffu : 0x10000u, P.semantic ? reg >> 16 : 0x10000u};
    uint32_t rho[2] = {0, 0};
    if (P.rotate)
        for (uint32_t d = 0; d < 2; ++d)
            rho[d] = semshade_pixel_rotation(uint32_t(x), uint32_t(y), SEMSHADE_SALT_BOUNCE, d);

    for (uint32_t m = 0; m < P.samples; ++m) {
        const uint32_t index = semshade_sequence_index(m, P.samples, 0);
        const double r2 = semshade_unit(semshade_sequence(index, 0, halton) + rho[0]);
        const double phi =
            2 * M_PI * (double(semshade_unit(semshade_sequence(index, 1, halton))) + semshade_unit(rho[1]));
        const double rd = std::sqrt(r2);
        const glm::dvec3 w = T * (rd * std::cos(phi)) + B * (rd * std::sin(phi)) + n * std::sqrt(1 - r2);
        auto hitAt = [&](int px, int py, double qz, bool& edge) {
            const double delta = qz - bitsToFloat(packed[2 * (size_t(py) * f.size.pitch + px)]);
            const double band = 4e-6 * std::abs(qz) + 2e-5 * P.stepLength * P.steps;
            edge = std::abs(delta - P.bias) < band || std::abs(delta - P.bias - P.thickness) < band;
            return delta > P.bias && delta < P.bias + P.thickness;
        };
        int hx = -1, hy = -1;
        for (uint32_t k = 1; k <= P.steps && hx < 0; ++k) {
            const glm::dvec3 q = X + double(k * P.stepLength) * w;
            const double bandPx = 5e-4;
            if (std::abs(q.z - P.view.nearZ) < 1e-5 * (1 + std::abs(q.z))) out.ambiguous = true;
            if (!(q.z > P.view.nearZ)) continue;
            const double iz = P.view.orthographic ? 1.0 : 1.0 / q.z;
            const double fx = (q.x * iz / P.view.sx + 1) * 0.5 * W, fy = (1 - q.y * iz / P.view.sy) * 0.5 * H;
            if (!(fx >= 0 && fx < W && fy >= 0 && fy < H)) continue;
            const int px = int(fx), py = int(fy);
            bool edge = false;
            const bool hit = hitAt(px, py, q.z, edge);
            out.ambiguous |= edge;
            // Within bandPx of a pixel edge the kernel may read the neighbour across it: the
            // sender would change if this step hits, and the outcome if the neighbour hits.
            const int nx = fx - px < bandPx ? px - 1 : fx - px > 1 - bandPx ? px + 1 : px;
            const int ny = fy - py < bandPx ? py - 1 : fy - py > 1 - bandPx ? py + 1 : py;
            if ((nx != px || ny != py) && hit) out.ambiguous = true;
            for (const auto& [ax, ay] : {std::pair{nx, py}, std::pair{px, ny}, std::pair{nx, ny}}) {
                if ((ax == px && ay == py) || ax < 0 || ay < 0 || ax >= W || ay >= H) continue;
                bool e2;
                if (hitAt(ax, ay, q.z, e2)) out.ambiguous = true;
            }
            if (hit) {
                hx = px;
                hy = py;
            }
        }
        if (hx < 0) continue;
        const size_t s = size_t(hy) * f.size.pitch + hx;
        const uint32_t sreg = packed[2 * s + 1];
        const uint32_t rk[2] = {sreg & 0xffffu, sreg >> 16};
        const double weight =
            (1 - P.t) * (rk[0] != 0 && rk[0] != self[0]) + P.t * (rk[1] != 0 && rk[1] != self[1]);
        if (weight == 0) continue;
        const glm::dvec3 v = pixelPos(hx, hy, bitsToFloat(packed[2 * s])) - X, ns = f.normalAt(hx, hy);
        const double dd = glm::dot(v, v);
        const double ff = P.area / (M_PI * dd + P.area) *
                          (std::max(0.0, glm::dot(n, v)) * std::max(0.0, -glm::dot(ns, v)) / dd);
        const uint32_t rgba = f.albedo[s];
        for (int ch = 0; ch < 3; ++ch) {
            double e = 0;
            for (int l = 0; l < 3; ++l)
                e += P.lightColor[l][ch] * std::max(0.0, ns.x * P.lightDir[l][0] + ns.y * P.lightDir[l][1] +
                                                             ns.z * P.lightDir[l][2]);
            out.rgb[ch] += P.strength * weight * ff * srgbToLinear(((rgba >> (8 * ch)) & 0xffu) / 255.0) * e;
        }
    }
    return out;
}

float at(const DeviceResult& d, const HostFrame& f, int x, int y, int c) {
    return d.out[c * f.size.plane() + size_t(y) * f.size.pitch + x];
}

/// Finite, ≥ 0 and ≤ the bound F ≤ 1 per direction gives; then the reference where decidable.
void checkAll(const DeviceResult& d, const HostFrame& f, const Settings& s, const Options& o = {}) {
    GBuffer g;
    RegionBuffers r;
    const SemshadeBounceParams P = BouncePass::params(inputsFor(f, g, r, o), s);
    double maxE = 0;
    for (int l = 0; l < 3; ++l)
        maxE += std::max({P.lightColor[l][0], P.lightColor[l][1], P.lightColor[l][2]});
    const double hi = P.strength * P.samples * maxE * (1 + 1e-5) + 1e-6;
    int bad = 0, mismatched = 0, ambiguous = 0;
    double worst = 0;
    std::ostringstream msg;
    for (int c = 0; c < 3; ++c)
        for (int y = 0; y < f.size.paddedHeight; ++y)
            for (int x = 0; x < f.size.pitch; ++x) {
                const float v = at(d, f, x, y, c);
                if (!(std::isfinite(v) && v >= 0 && v <= hi) && bad++ < 5)
                    msg << " (" << x << "," << y << ") plane " << c << " = " << v << ";";
            }
    EXPECT_EQ(bad, 0) << "values not finite or out of range:" << msg.str();
    msg.str("");
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x) {
            const RefPixel ref = referencePixel(f, d.packed, P, s.halton, x, y);
            if (ref.ambiguous) {
                ++ambiguous;
                continue;
            }
            for (int c = 0; c < 3; ++c) {
                const double err = std::abs(at(d, f, x, y, c) - ref.rgb[c]);
                worst = std::max(worst, err);
                if (err > 2e-5 + 1e-4 * ref.rgb[c] && mismatched++ < 6)
                    msg << " (" << x << "," << y << ") plane " << c << ": got " << at(d, f, x, y, c)
                        << " want " << ref.rgb[c] << ";";
            }
        }
    EXPECT_EQ(mismatched, 0) << "worst error " << worst << ":" << msg.str();
    EXPECT_LE(ambiguous, 0.03 * f.size.width * f.size.height) << ambiguous << " ambiguous pixels";
}

constexpr int kW = 128, kH = 96;

/// A red wall (facing +x and the camera) beside a white sphere, 1 Å apart.
std::vector<Primitive> redWallWhiteSphere(uint32_t wallRegion = 1, uint32_t wallNext = 1) {
    Primitive wall;
    wall.kind = Primitive::Plane;
    wall.centre = {-10, 0, 60};
    wall.normal = glm::normalize(glm::dvec3(1, 0, -0.3));
    wall.region = wallRegion;
    wall.regionNext = wallNext;
    wall.albedo = 0xff0000ffu; // red
    Primitive ball;
    ball.centre = {-10 + 6 + 1, 0, 60};
    ball.radius = 6;
    ball.region = ball.regionNext = 2;
    ball.albedo = 0xffffffffu;
    return {wall, ball};
}

Settings bounceSettings() {
    Settings s;
    s.bounceRadius = 12.0f;
    s.bounceSamples = 16;
    s.bounceSteps = 8;
    s.bounceStrength = 1.0f;
    s.occlusionBias = 0.1f;
    s.key.direction = {0.7f, 0.3f, -0.6f}; // lights the wall
    return s;
}

struct SphereBounce {
    double leftRed = 0, rightRed = 0, maxGreenBlue = 0;
};
/// Mean red on the sphere's half facing the wall vs the far half; max green/blue on the sphere.
SphereBounce sphereBounce(const DeviceResult& d, const HostFrame& f) {
    SphereBounce b;
    int nl = 0, nr = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            if (f.instance[size_t(y) * f.size.pitch + x] != 1) continue;
            b.maxGreenBlue = std::max({b.maxGreenBlue, double(at(d, f, x, y, 1)), double(at(d, f, x, y, 2))});
            const double nx = f.normalAt(x, y).x;
            if (nx < -0.5) {
                b.leftRed += at(d, f, x, y, 0);
                ++nl;
            } else if (nx > 0.5) {
                b.rightRed += at(d, f, x, y, 0);
                ++nr;
            }
        }
    b.leftRed /= std::max(nl, 1);
    b.rightRed /= std::max(nr, 1);
    return b;
}

TEST(Bounce, RedWallBleedsOntoWhiteSphere) {
    const HostFrame f = test::raycast(kW, kH, redWallWhiteSphere());
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE("lanes " + std::to_string(ctx->lanes()));
        const Settings s = bounceSettings();
        const DeviceResult d = runDevice(*ctx, f, s);
        checkAll(d, f, s);
        const SphereBounce b = sphereBounce(d, f);
        EXPECT_GT(b.leftRed, 0.01) << "no red bleeding on the side facing the wall";
        EXPECT_GT(b.leftRed, 10 * b.rightRed);
        EXPECT_EQ(b.maxGreenBlue, 0.0) << "a red sender bled green or blue";
    }
}

TEST(Bounce, SemanticRegionRules) {
    const HostFrame same = test::raycast(kW, kH, redWallWhiteSphere(2, 2));
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE("lanes " + std::to_string(ctx->lanes()));
        const Settings s = bounceSettings();
        const DeviceResult d = runDevice(*ctx, same, s);
        checkAll(d, same, s);
        for (int c = 0; c < 3; ++c)
            for (int y = 0; y < kH; ++y)
                for (int x = 0; x < kW; ++x)
                    ASSERT_EQ(at(d, same, x, y, c), 0.0f) << "same-region sender at " << x << "," << y;
        Options plain;
        plain.semantic = false;
        const DeviceResult p = runDevice(*ctx, same, s, plain);
        checkAll(p, same, s, plain);
        EXPECT_GT(sphereBounce(p, same).leftRed, 0.01) << "without the region test the wall must bleed";
    }
}

TEST(Bounce, FlagsAndLevelBlend) {
    auto prims = redWallWhiteSphere();
    prims[0].flags &= ~SEMSHADE_FLAG_CASTS_OCCLUSION;
    const HostFrame noCast = test::raycast(kW, kH, prims);
    prims = redWallWhiteSphere();
    prims[1].flags &= ~SEMSHADE_FLAG_RECEIVES_OCCLUSION;
    const HostFrame noReceive = test::raycast(kW, kH, prims);
    const HostFrame levels = test::raycast(kW, kH, redWallWhiteSphere(1, 2)); // sender valid at level k only
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE("lanes " + std::to_string(ctx->lanes()));
        const Settings s = bounceSettings();
        EXPECT_EQ(sphereBounce(runDevice(*ctx, noCast, s), noCast).leftRed, 0.0);
        EXPECT_EQ(sphereBounce(runDevice(*ctx, noReceive, s), noReceive).leftRed, 0.0);
        Options o0, o1, oh;
        o1.t = 1.0f;
        oh.t = 0.5f;
        const DeviceResult k0 = runDevice(*ctx, levels, s, o0), k1 = runDevice(*ctx, levels, s, o1),
                           half = runDevice(*ctx, levels, s, oh);
        checkAll(half, levels, s, oh);
        EXPECT_GT(sphereBounce(k0, levels).leftRed, 0.01);
        EXPECT_EQ(sphereBounce(k1, levels).leftRed, 0.0);
        double worst = 0;
        for (size_t i = 0; i < k0.out.size(); ++i)
            worst = std::max(worst, std::abs(half.out[i] - 0.5 * k0.out[i]));
        EXPECT_LT(worst, 1e-6) << "t = 0.5 is not half the level-k bounce";
    }
}

TEST(Bounce, HardCases) {
    struct Case {
        std::string name;
        int w, h, samples, steps;
        float radius;
        std::string options;
    };
    const std::vector<Case> cases = {
        {"zero samples", kW, kH, 0, 8, 12, ""},
        {"one sample, one step", kW, kH, 1, 1, 12, ""},
        {"tiny radius", kW, kH, 16, 8, 0.01f, ""},
        {"huge radius", kW, kH, 16, 8, 1e5f, ""},
        {"1x1 image", 1, 1, 16, 8, 12, ""},
        {"denormals flushed", kW, kH, 16, 8, 12, "-cl-denorms-are-zero"},
    };
    const HostFrame scene = test::raycast(kW, kH, redWallWhiteSphere());
    // The camera inside a sphere (radius 20): its inner surface, facing the eye, two regions.
    HostFrame inside = test::raycast(kW, kH, {});
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const glm::dvec3 d{((x + 0.5) * 2.0 / kW - 1.0) * inside.view.sx,
                               (1.0 - (y + 0.5) * 2.0 / kH) * inside.view.sy, 1.0};
            const glm::dvec3 p = d * (20.0 / glm::length(d));
            const size_t k = size_t(y) * inside.size.pitch + x, plane = inside.size.plane();
            inside.depth[k] = float(p.z);
            for (int c = 0; c < 3; ++c) {
                inside.position[k + c * plane] = float(p[c]);
                inside.normal[k + c * plane] = float(-p[c] / 20.0);
            }
            inside.region[k] = inside.regionNext[k] = p.x < 0 ? 1 : 2;
            inside.flags[k] = 15;
            inside.albedo[k] = p.x < 0 ? 0xff00ff00u : 0xffffffffu;
            inside.instance[k] = 0;
        }
    const HostFrame nearPlane = test::raycast(kW, kH, {redWallWhiteSphere()[0], [] {
                                                           Primitive p;
                                                           p.centre = {0, 0, 0.5};
                                                           p.radius = 1.0;
                                                           p.region = p.regionNext = 3;
                                                           return p;
                                                       }()});
    for (cl::Context* ctx : contexts()) {
        for (const Case& c : cases) {
            SCOPED_TRACE("lanes " + std::to_string(ctx->lanes()) + ", " + c.name);
            const HostFrame f = c.w == kW ? scene : test::raycast(c.w, c.h, redWallWhiteSphere());
            Settings s = bounceSettings();
            s.bounceSamples = c.samples;
            s.bounceSteps = c.steps;
            s.bounceRadius = c.radius;
            Options o;
            o.buildOptions = c.options;
            checkAll(runDevice(*ctx, f, s, o), f, s, o);
        }
        SCOPED_TRACE("lanes " + std::to_string(ctx->lanes()) + ", geometry at the near plane, camera inside");
        checkAll(runDevice(*ctx, nearPlane, bounceSettings()), nearPlane, bounceSettings());
        const DeviceResult in = runDevice(*ctx, inside, bounceSettings());
        checkAll(in, inside, bounceSettings());
        EXPECT_GT(*std::max_element(in.out.begin(), in.out.end()), 0.0f)
            << "no bounce between the two halves";
        Settings off = bounceSettings();
        off.bounceStrength = 0.0f;
        const DeviceResult z = runDevice(*ctx, scene, off);
        EXPECT_EQ(*std::max_element(z.out.begin(), z.out.end()), 0.0f);
    }
}

} // namespace
} // namespace semshade
