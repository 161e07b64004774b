// ShadowMarchPass known answers. The main scene: a sphere (r 4 Å at z 60 Å) hovering above a
// plane tilted 45° toward the camera, key light straight up in view space. Its shadow on the
// plane is the set of plane points whose upward ray hits the sphere, computed here in double.
//
// A depth buffer knows only the sphere's front surface; the march assumes every surface is
// `thickness` deep. So behind the sphere's centre depth the screen-space answer is the shadow
// of that slab, not of the sphere (a ray passing just behind the sphere's rim is "blocked").
// The test therefore checks the kernel against two double-precision answers: the true shadow
// wherever the plane lies in front of the sphere's centre (where the two models agree), and
// the slab's shadow everywhere; both except within 2 px of the respective boundary.
#include "TestDevice.hpp"
#include "passes/ShadowMarchPass.hpp"
#include "support/SyntheticFrame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <gtest/gtest.h>
#include <sstream>

namespace semshade {
namespace {

using test::HostFrame;
using test::Primitive;

/// The test device compiled for one lane per work-item (GPU-style code on PoCL).
cl::Context& scalarDevice() {
    return test::deviceWithLanes(1);
}

const glm::dvec3 kCentre{0, 0, 60};
constexpr double kRadius = 4;
const glm::dvec3 kTilt = glm::normalize(glm::dvec3(0, 1, -1));

Primitive tiltedPlane(glm::dvec3 normal = kTilt, double clearance = 1.0) {
    Primitive p;
    p.kind = Primitive::Plane;
    p.normal = normal;
    p.centre = kCentre - normal * (kRadius + clearance);
    p.region = p.regionNext = 1;
    return p;
}
Primitive hoveringSphere() {
    Primitive s;
    s.centre = kCentre;
    s.radius = kRadius;
    s.region = s.regionNext = 2;
    return s;
}

Settings upLight() {
    Settings s;
    s.shadowSteps = 200;
    s.shadowMaxDistance = 30;
    s.shadowThickness = 20;
    s.key.direction = {0, 1, 0};
    return s;
}

struct Options {
    bool semantic = true;
    float t = 0;
    bool twoLevels = false;
    uint32_t frameIndex = 0;
};

/// Runs the pass on a frame; returns the whole padded plane.
std::vector<float> march(cl::Context& ctx, const HostFrame& f, const Settings& s, const Options& o = {}) {
    GBuffer g;
    RegionBuffers r;
    test::upload(ctx, f, g, r);
    FrameInputs in = test::frameInputs(f, g, r);
    in.semantic = o.semantic;
    in.t = o.t;
    in.twoLevels = o.twoLevels;
    in.frameIndex = o.frameIndex;
    cl::Buffer out;
    ShadowMarchPass(ctx).run(in, s, out);
    return ctx.read<float>(out, f.size.plane());
}

/// Every value finite and in [0, 1]; padding and non-receivers exactly 0.
void expectValid(const HostFrame& f, const std::vector<float>& v, const std::string& what) {
    size_t bad = 0;
    std::ostringstream first;
    for (int y = 0; y < f.size.paddedHeight; ++y)
        for (int x = 0; x < f.size.pitch; ++x) {
            const size_t i = size_t(y) * f.size.pitch + x;
            const bool inside = x < f.size.width && y < f.size.height;
            const bool receives =
                inside && !f.background(x, y) && (f.flags[i] & SEMSHADE_FLAG_RECEIVES_SHADOW);
            const bool ok = std::isfinite(v[i]) && v[i] >= 0.0f && v[i] <= 1.0f && (receives || v[i] == 0.0f);
            if (!ok && bad++ == 0) first << " first at (" << x << ", " << y << ") = " << v[i];
        }
    EXPECT_EQ(bad, 0u) << what << ":" << first.str();
}

size_t countBlocked(const HostFrame& f, const std::vector<float>& v, uint32_t instance) {
    size_t n = 0;
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x) {
            const size_t i = size_t(y) * f.size.pitch + x;
            if (f.instance[i] == instance && v[i] > 0.0f) ++n;
        }
    return n;
}

/// Double-precision plane point seen through pixel (x, y) (perspective view of raycast()).
glm::dvec3 planePoint(const HostFrame& f, const Primitive& p, int x, int y) {
    const double sy = f.view.sy, sx = f.view.sx;
    const double u = ((x + 0.5) * 2.0 / f.size.width - 1.0) * sx;
    const double v = (1.0 - (y + 0.5) * 2.0 / f.size.height) * sy;
    const glm::dvec3 d(u, v, 1);
    return d * (glm::dot(p.centre, p.normal) / glm::dot(d, p.normal));
}

/// Does the ray x + s·L, 0 < s ≤ maxDist, hit the sphere?
bool trueShadow(glm::dvec3 x, glm::dvec3 L, double maxDist) {
    const glm::dvec3 oc = x - kCentre;
    const double b = glm::dot(oc, L), c = glm::dot(oc, oc) - kRadius * kRadius, disc = b * b - c;
    if (disc < 0) return false;
    const double s0 = -b - std::sqrt(disc), s1 = -b + std::sqrt(disc);
    return s1 > 0 && s0 <= maxDist;
}

/// Front depth of the sphere along the eye ray through q, or +inf.
double sphereFrontDepth(glm::dvec3 q) {
    const glm::dvec3 d = q / q.z;
    const double a = glm::dot(d, d), b = glm::dot(d, kCentre),
                 c = glm::dot(kCentre, kCentre) - kRadius * kRadius;
    const double disc = b * b - a * c;
    return disc < 0 ? INFINITY : (b - std::sqrt(disc)) / a;
}

/// The depth-buffer model's answer: some point of the ray lies behind the sphere's visible
/// surface by less than the thickness. Sampled every 0.005 Å: far finer than a pixel.
bool slabShadow(glm::dvec3 x, glm::dvec3 L, double maxDist, double thickness) {
    for (double s = 0.005; s <= maxDist; s += 0.005) {
        const glm::dvec3 q = x + s * L;
        const double behind = q.z - sphereFrontDepth(q);
        if (behind > 0 && behind < thickness) return true;
    }
    return false;
}

/// Pixels of `instance` where `expected` holds a definite answer: 0 or 1, not within `band`
/// pixels of a pixel of that instance with the other answer.
struct Agreement {
    size_t compared = 0, shadowed = 0, wrong = 0;
    std::string firstWrong;
};
Agreement agree(const HostFrame& f, const std::vector<float>& got, const std::vector<int>& expected,
                int band) {
    Agreement a;
    const int W = f.size.width, H = f.size.height;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int e = expected[size_t(y) * W + x];
            if (e < 0) continue;
            bool nearEdge = false;
            for (int dy = -band; dy <= band && !nearEdge; ++dy)
                for (int dx = -band; dx <= band; ++dx) {
                    const int qx = x + dx, qy = y + dy;
                    if (qx < 0 || qy < 0 || qx >= W || qy >= H) continue;
                    const int q = expected[size_t(qy) * W + qx];
                    if (q >= 0 && q != e) nearEdge = true;
                }
            if (nearEdge) continue;
            ++a.compared;
            a.shadowed += e;
            const float g = got[size_t(y) * f.size.pitch + x];
            if (g != float(e) && a.wrong++ == 0) {
                std::ostringstream s;
                s << "(" << x << ", " << y << ") got " << g << " expected " << e;
                a.firstWrong = s.str();
            }
        }
    return a;
}

TEST(Shadow, SphereAbovePlaneLandsWhereGeometrySays) {
    const Primitive plane = tiltedPlane(), sphere = hoveringSphere();
    const HostFrame f = test::raycast(200, 160, {plane, sphere});
    const Settings s = upLight();
    const glm::dvec3 L(0, 1, 0);
    const int W = f.size.width, H = f.size.height;
    std::vector<int> front(size_t(W) * H, -1), slab(size_t(W) * H, -1);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (f.instance[size_t(y) * f.size.pitch + x] != 0) continue;
            const glm::dvec3 p = planePoint(f, plane, x, y);
            // Far from the sphere's column nothing can block: skip the slab sampling there.
            if (std::abs(p.x) > 2 * kRadius) {
                slab[size_t(y) * W + x] = 0;
            } else {
                slab[size_t(y) * W + x] = slabShadow(p, L, s.shadowMaxDistance, s.shadowThickness);
            }
            // In front of the sphere's centre the visible surface is the one the ray meets.
            if (p.z < kCentre.z) front[size_t(y) * W + x] = trueShadow(p, L, s.shadowMaxDistance);
        }
    for (cl::Context* ctx : {&test::device(), &scalarDevice()}) {
        const std::vector<float> got = march(*ctx, f, s);
        expectValid(f, got, "sphere above plane");
        const Agreement a = agree(f, got, front, 2), b = agree(f, got, slab, 2);
        EXPECT_EQ(a.wrong, 0u) << "true shadow, " << a.compared << " px compared: " << a.firstWrong;
        EXPECT_EQ(b.wrong, 0u) << "slab shadow, " << b.compared << " px compared: " << b.firstWrong;
        EXPECT_GT(a.shadowed, 250u) << "the front part of the shadow must be large enough to test";
        EXPECT_GT(a.compared - a.shadowed, 10000u);
        // The sphere's own detail is its own region: no self-shadowing in semantic mode.
        EXPECT_EQ(countBlocked(f, got, 1), 0u);
    }
}

TEST(Shadow, PlainModeShadowsTheSpheresUnderside) {
    const HostFrame f = test::raycast(200, 160, {tiltedPlane(), hoveringSphere()});
    const std::vector<float> got = march(test::device(), f, upLight(), {false});
    expectValid(f, got, "plain");
    size_t under = 0, top = 0;
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x) {
            const size_t i = size_t(y) * f.size.pitch + x;
            if (f.instance[i] != 1) continue;
            const glm::dvec3 n = f.normalAt(x, y);
            if (n.z > -0.5) continue; // near the silhouette
            // Near the equator the ray's path inside the sphere lies less than the bias (one
            // pixel footprint) behind the visible surface: undetectable, and unlit anyway.
            if (n.y < -0.7) {
                EXPECT_EQ(got[i], 1.0f) << "underside (" << x << ", " << y << ")";
                ++under;
            }
            if (n.y > 0.3) {
                EXPECT_EQ(got[i], 0.0f) << "top (" << x << ", " << y << ")";
                ++top;
            }
        }
    EXPECT_GT(under, 10u);
    EXPECT_GT(top, 100u);
}

TEST(Shadow, FlagsDecideWhoCastsAndWhoReceives) {
    const Primitive plane = tiltedPlane(), sphere = hoveringSphere();
    const Settings s = upLight();
    const HostFrame base = test::raycast(160, 128, {plane, sphere});
    const std::vector<float> ref = march(test::device(), base, s, {false});
    ASSERT_GT(countBlocked(base, ref, 0), 300u);

    Primitive noCast = sphere;
    noCast.flags &= ~SEMSHADE_FLAG_CASTS_SHADOW;
    const HostFrame a = test::raycast(160, 128, {plane, noCast});
    const std::vector<float> va = march(test::device(), a, s, {true});
    expectValid(a, va, "non-casting sphere");
    EXPECT_EQ(countBlocked(a, va, 0), 0u) << "a non-casting sphere shadows the plane";

    Primitive noReceive = plane;
    noReceive.flags &= ~SEMSHADE_FLAG_RECEIVES_SHADOW;
    const HostFrame b = test::raycast(160, 128, {noReceive, sphere});
    const std::vector<float> vb = march(test::device(), b, s, {false});
    expectValid(b, vb, "non-receiving plane");
    EXPECT_EQ(countBlocked(b, vb, 0), 0u);
    // The sphere still shadows itself (plain mode) exactly as before.
    for (size_t i = 0; i < vb.size(); ++i)
        if (b.instance[i] == 1) {
            ASSERT_EQ(vb[i], ref[i]) << "sphere pixel " << i;
        }
}

TEST(Shadow, SameRegionBlockerIgnoredWhenSemanticCountedWhenNot) {
    Primitive plane = tiltedPlane(), sphere = hoveringSphere();
    const Settings s = upLight();
    const HostFrame differ = test::raycast(160, 128, {plane, sphere});
    sphere.region = sphere.regionNext = plane.region;
    const HostFrame same = test::raycast(160, 128, {plane, sphere});
    const std::vector<float> semanticDiffer = march(test::device(), differ, s, {true});
    const std::vector<float> semanticSame = march(test::device(), same, s, {true});
    const std::vector<float> plainSame = march(test::device(), same, s, {false});
    EXPECT_GT(countBlocked(differ, semanticDiffer, 0), 300u);
    EXPECT_EQ(countBlocked(same, semanticSame, 0), 0u);
    EXPECT_EQ(countBlocked(same, semanticSame, 1), 0u);
    // Without the region test the same-region sphere blocks exactly the same plane pixels (the
    // plane casts no false shadow onto itself either).
    for (size_t i = 0; i < plainSame.size(); ++i)
        if (same.instance[i] == 0) {
            ASSERT_EQ(plainSame[i], semanticDiffer[i]) << "plane pixel " << i;
        }
}

TEST(Shadow, TwoLevelsBlendWithT) {
    // Level k: sphere and plane in one region (no shadow); level k+1: different (shadow).
    Primitive plane = tiltedPlane(), sphere = hoveringSphere();
    plane.region = sphere.region = 1;
    plane.regionNext = 5;
    sphere.regionNext = 6;
    const Settings s = upLight();
    const HostFrame f = test::raycast(160, 128, {plane, sphere});
    const HostFrame ref = test::raycast(160, 128, {tiltedPlane(), hoveringSphere()});
    const std::vector<float> mask = march(test::device(), ref, s, {true});
    ASSERT_GT(countBlocked(ref, mask, 0), 300u);
    struct Case {
        float t;
        bool two;
        float scale; // expected = scale × mask on the plane
    };
    for (const Case c : {Case{0.25f, true, 0.25f}, Case{0.8f, true, 0.8f}, Case{0.0f, false, 0.0f},
                         Case{1.0f, false, 1.0f}}) {
        const std::vector<float> got = march(test::device(), f, s, {true, c.t, c.two});
        expectValid(f, got, "t = " + std::to_string(c.t));
        for (size_t i = 0; i < got.size(); ++i)
            if (f.instance[i] == 0) {
                ASSERT_FLOAT_EQ(got[i], c.scale * mask[i]) << "t " << c.t << " plane pixel " << i;
            }
    }
    // Swapped: regions differ at level k only; t = 0.25 keeps three quarters of the shadow.
    std::swap(plane.region, plane.regionNext);
    std::swap(sphere.region, sphere.regionNext);
    const HostFrame g = test::raycast(160, 128, {plane, sphere});
    const std::vector<float> got = march(test::device(), g, s, {true, 0.25f, true});
    for (size_t i = 0; i < got.size(); ++i)
        if (g.instance[i] == 0) {
            ASSERT_FLOAT_EQ(got[i], 0.75f * mask[i]) << "plane pixel " << i;
        }
}

/// Pixels of `instance` farther than `margin` pixels from any pixel of another instance.
size_t countBlockedAwayFromEdges(const HostFrame& f, const std::vector<float>& v, uint32_t instance,
                                 int margin) {
    size_t n = 0;
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x) {
            const size_t i = size_t(y) * f.size.pitch + x;
            if (f.instance[i] != instance || !(v[i] > 0.0f)) continue;
            bool edge = false;
            for (int dy = -margin; dy <= margin; ++dy)
                for (int dx = -margin; dx <= margin; ++dx) {
                    const int qx = std::clamp(x + dx, 0, f.size.width - 1),
                              qy = std::clamp(y + dy, 0, f.size.height - 1);
                    edge |= f.instance[size_t(qy) * f.size.pitch + qx] != instance;
                }
            n += !edge;
        }
    return n;
}

TEST(Shadow, DegenerateLightsStayFiniteAndSensible) {
    const Primitive plane = tiltedPlane(), sphere = hoveringSphere();
    const HostFrame full = test::raycast(160, 128, {plane, sphere});
    const HostFrame alone = test::raycast(160, 128, {plane});
    const size_t planePixels = 160 * 128;
    struct Light {
        const char* name;
        Vec3f dir;
    };
    // Parallel to the plane (up the slope), toward the camera, none at all: a lone plane never
    // shadows itself (0.2 % slack for pixels where depth quantisation beats the bias).
    for (const Light& l : {Light{"parallel", {0.0f, 0.70710678f, 0.70710678f}},
                           Light{"toward camera", {0, 0, -1}}, Light{"zero", {0, 0, 0}}}) {
        Settings s = upLight();
        s.key.direction = l.dir;
        for (bool semantic : {true, false}) {
            const std::vector<float> a = march(test::device(), full, s, {semantic});
            expectValid(full, a, l.name);
            const std::vector<float> b = march(test::device(), alone, s, {semantic});
            expectValid(alone, b, l.name);
            EXPECT_LE(countBlocked(alone, b, 0), semantic ? 0u : planePixels / 500) << l.name;
        }
    }
    // Behind the scene, the lit side faces away from the camera: every visible plane point
    // marches into its own plane, an attached shadow in plain mode, and its own region (so no
    // shadow) in semantic mode.
    Settings behind = upLight();
    behind.key.direction = {0, 0, 1};
    for (bool semantic : {true, false}) {
        expectValid(full, march(test::device(), full, behind, {semantic}), "behind");
        const std::vector<float> b = march(test::device(), alone, behind, {semantic});
        expectValid(alone, b, "behind");
        if (semantic)
            EXPECT_EQ(countBlocked(alone, b, 0), 0u);
        else
            EXPECT_GE(countBlocked(alone, b, 0), planePixels * 99 / 100);
    }
    // Toward the camera the sphere's shadow falls behind it, where no pixel sees the plane. Only
    // plane pixels touching the sphere's silhouette may read the sphere's depth at the first
    // step (the start offset moves them by a fraction of a pixel).
    Settings toward = upLight();
    toward.key.direction = {0, 0, -1};
    EXPECT_EQ(countBlockedAwayFromEdges(full, march(test::device(), full, toward), 0, 2), 0u);
}

TEST(Shadow, GrazingViewDoesNotSelfShadow) {
    // A floor seen at ~2° from edge on: the depth changes by many Å per pixel row.
    Primitive floor;
    floor.kind = Primitive::Plane;
    floor.normal = glm::normalize(glm::dvec3(0, 1, -0.03));
    floor.centre = {0, -5, 60};
    const HostFrame f = test::raycast(160, 120, {floor});
    size_t floorPixels = 0;
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x)
            floorPixels += f.instance[size_t(y) * f.size.pitch + x] == 0;
    ASSERT_GT(floorPixels, 4000u);
    for (Vec3f dir : {Vec3f{0, 1, 0}, Vec3f{0.3f, 0.9f, 0.3f}, Vec3f{0.5f, 0.2f, 0.8f}, Vec3f{0, 0.08f, 1},
                      Vec3f{1, 0.05f, 0}, Vec3f{0, 0.1f, -1}}) {
        Settings s = upLight();
        s.key.direction = dir;
        s.shadowMaxDistance = 150;
        s.shadowSteps = 32;
        const std::vector<float> v = march(test::device(), f, s, {false});
        expectValid(f, v, "grazing");
        EXPECT_LE(countBlocked(f, v, 0), floorPixels / 500) << dir[0] << " " << dir[1] << " " << dir[2];
    }
}

TEST(Shadow, ExtremeSizesAndCountsStayValid) {
    const Primitive plane = tiltedPlane(), sphere = hoveringSphere();
    struct Frame {
        int w, h;
        double ortho;
    };
    for (const Frame fr :
         {Frame{1, 1, 0}, Frame{3, 2, 0}, Frame{17, 1, 0}, Frame{64, 48, 0}, Frame{64, 48, 30}})
        for (int steps : {1, 2, 32, 256})
            for (float maxDist : {0.01f, 30.0f, 1e6f}) {
                const HostFrame f = test::raycast(fr.w, fr.h, {plane, sphere}, 40.0, fr.ortho);
                Settings s = upLight();
                s.shadowSteps = steps;
                s.shadowMaxDistance = maxDist;
                for (cl::Context* ctx : {&test::device(), &scalarDevice()}) {
                    const std::string what = std::to_string(fr.w) + "×" + std::to_string(fr.h) + " steps " +
                                             std::to_string(steps) + " max " + std::to_string(maxDist) +
                                             " lanes " + std::to_string(ctx->lanes());
                    expectValid(f, march(*ctx, f, s, {true, 0.5f, true}), what);
                    expectValid(f, march(*ctx, f, s, {false}), what);
                }
            }
}

TEST(Shadow, OrthographicShadowLandsUnderTheSphere) {
    const Primitive plane = tiltedPlane(), sphere = hoveringSphere();
    const HostFrame f = test::raycast(128, 128, {plane, sphere}, 40.0, 24.0);
    const Settings s = upLight();
    const std::vector<float> got = march(test::device(), f, s);
    expectValid(f, got, "ortho");
    std::vector<int> front(128 * 128, -1);
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) {
            if (f.instance[size_t(y) * f.size.pitch + x] != 0) continue;
            const double u = ((x + 0.5) * 2.0 / 128 - 1.0) * f.view.sx,
                         v = (1.0 - (y + 0.5) * 2.0 / 128) * f.view.sy;
            const glm::dvec3 o(u, v, 0), d(0, 0, 1);
            const glm::dvec3 p =
                o + d * (glm::dot(plane.centre - o, plane.normal) / glm::dot(d, plane.normal));
            if (p.z < kCentre.z) front[size_t(y) * 128 + x] = trueShadow(p, {0, 1, 0}, s.shadowMaxDistance);
        }
    const Agreement a = agree(f, got, front, 2);
    EXPECT_EQ(a.wrong, 0u) << a.compared << " px compared: " << a.firstWrong;
    EXPECT_GT(a.shadowed, 200u);
}

TEST(Shadow, SixteenAndOneLanesAgree) {
    const HostFrame f = test::raycast(150, 100, {tiltedPlane(), hoveringSphere()});
    for (Vec3f dir : {Vec3f{0, 1, 0}, Vec3f{-0.45f, 0.55f, -0.7f}, Vec3f{0.6f, 0.3f, 0.5f}})
        for (const Options o : {Options{true, 0, false, 3}, Options{true, 0.4f, true, 0}, Options{false}}) {
            Settings s = upLight();
            s.key.direction = dir;
            s.shadowSteps = 32;
            s.shadowMaxDistance = 60;
            const std::vector<float> a = march(test::device(), f, s, o), b = march(scalarDevice(), f, s, o);
            size_t differ = 0;
            for (size_t i = 0; i < a.size(); ++i)
                differ += a[i] != b[i];
            EXPECT_EQ(differ, 0u) << dir[0] << " " << dir[1] << " " << dir[2];
        }
}

TEST(Shadow, StartJitterFollowsTheFrameIndex) {
    // Few, long steps: which pixels a chord through the sphere catches depends on the start
    // jitter, so frames differ near the shadow's edge (noise for the blur, not bands), while
    // the same frame index is reproducible.
    const HostFrame f = test::raycast(160, 128, {tiltedPlane(), hoveringSphere()});
    Settings s = upLight();
    s.shadowSteps = 4;
    const std::vector<float> a = march(test::device(), f, s, {true, 0, false, 0});
    const std::vector<float> b = march(test::device(), f, s, {true, 0, false, 1});
    EXPECT_EQ(march(test::device(), f, s, {true, 0, false, 0}), a);
    size_t differ = 0;
    for (size_t i = 0; i < a.size(); ++i)
        differ += a[i] != b[i];
    EXPECT_GT(differ, 10u);
    EXPECT_GT(countBlocked(f, a, 0), 100u);
}

TEST(Shadow, OneLaunchUnderItsPassName) {
    cl::Context& ctx = test::device();
    const HostFrame f = test::raycast(40, 30, {tiltedPlane(), hoveringSphere()});
    ctx.finish();
    ctx.clearLaunches();
    march(ctx, f, upLight());
    ASSERT_EQ(ctx.launches().size(), 1u);
    EXPECT_EQ(ctx.launches()[0].pass, ShadowMarchPass::kName);
    EXPECT_EQ(ctx.launches()[0].kernel, "shadow_march");
}

} // namespace
} // namespace semshade
