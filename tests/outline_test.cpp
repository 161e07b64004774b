// OutlinePass and FogPass known answers. Synthetic frames with hand-placed ids and depths:
// analytic truths (a 1-px line exactly on the far column of an id change, nothing inside a
// region, t-blend weights, widths and pixel scale, flags, depth fade, fog curves), a
// double-precision host reference of the whole outline kernel on a cluttered frame, and the
// pass graph: both passes culled (no launch) when off, one launch each when on.
#include "TestDevice.hpp"
#include "passes/OutlinePass.hpp"
#include "render/Renderer.hpp"
#include "scene/SceneSource.hpp"
#include "support/SyntheticFrame.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <random>

namespace semshade {
namespace {

constexpr uint32_t kAllFlags = 15u | SEMSHADE_FLAG_OUTLINE;
constexpr int kW = 40, kH = 24;

/// A frame of one plane at depth 50 Å, region 1 / instance 0 everywhere; tests paint ids.
test::HostFrame flatFrame(int w = kW, int h = kH) {
    test::Primitive plane;
    plane.kind = test::Primitive::Plane;
    plane.centre = {0, 0, 50};
    plane.flags = kAllFlags;
    return test::raycast(w, h, {plane}, 40.0, double(h));
}

size_t at(const test::HostFrame& f, int x, int y) {
    return size_t(y) * size_t(f.size.pitch) + size_t(x);
}

/// Only the boundary line, `width` px, opaque black, no fade; molecule and crease off.
Settings boundaryOnly(float width) {
    Settings s;
    s.outlineEnabled = true;
    s.outlineBoundary = {width, {0, 0, 0}, 1.0f, 0.0f};
    s.outlineMolecule.width = 0.0f;
    s.outlineCrease.width = 0.0f;
    s.outlineMinSize = 0.0f; // every molecule outlined, whatever its size
    return s;
}

OutlineFrame oneLevel() {
    OutlineFrame of;
    of.sceneNear = 0.0;
    of.sceneFar = 100.0;
    return of;
}

/// Runs the kernel; returns its 4 planes (premultiplied RGB, coverage), padded.
std::vector<float> runOutline(const test::HostFrame& f, const SemshadeOutlineParams& P,
                              const std::vector<float>& radii = {}) {
    cl::Context& ctx = test::device();
    GBuffer g;
    RegionBuffers r;
    test::upload(ctx, f, g, r);
    const FrameInputs in = test::frameInputs(f, g, r);
    OutlinePass pass(ctx);
    pass.setInstanceRadii(radii.empty() ? std::vector<float>(64, 1.0f) : radii);
    cl::Buffer out;
    pass.run(in, P, out);
    return ctx.read<float>(out, 4 * f.size.plane());
}

float coverage(const std::vector<float>& out, const test::HostFrame& f, int x, int y) {
    return out[3 * f.size.plane() + at(f, x, y)];
}

/// Left of column `edge`: region 1 at depth 50; from `edge` on: region 2 at depth `rightZ`.
void splitRegions(test::HostFrame& f, int edge, float rightZ, uint32_t rightRegion = 2) {
    for (int y = 0; y < f.size.height; ++y)
        for (int x = edge; x < f.size.width; ++x) {
            f.region[at(f, x, y)] = f.regionNext[at(f, x, y)] = rightRegion;
            f.depth[at(f, x, y)] = rightZ;
        }
}

TEST(Outline, OnePixelLineExactlyOnTheFarSideOfARegionChange) {
    test::HostFrame f = flatFrame();
    splitRegions(f, 16, 60.0f); // the right region is behind: the line is its first column
    const auto out = runOutline(f, OutlinePass::params(boundaryOnly(1.0f), oneLevel(), f.size, f.view));
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            ASSERT_EQ(coverage(out, f, x, y), x == 16 ? 1.0f : 0.0f) << x << "," << y;
    // Reversed depths: the left region is behind, so the line moves to column 15.
    splitRegions(f, 16, 40.0f);
    const auto rev = runOutline(f, OutlinePass::params(boundaryOnly(1.0f), oneLevel(), f.size, f.view));
    for (int x = 0; x < kW; ++x)
        EXPECT_EQ(coverage(rev, f, x, 5), x == 15 ? 1.0f : 0.0f) << x;
}

TEST(Outline, WidthsAndPixelScaleInPixels) {
    test::HostFrame f = flatFrame();
    splitRegions(f, 16, 60.0f);
    // 2.5 px: two full columns, then half of the third (its box straddles the line's end).
    const auto w = runOutline(f, OutlinePass::params(boundaryOnly(2.5f), oneLevel(), f.size, f.view));
    const float expect25[] = {0, 1, 1, 0.5f, 0};
    for (int k = 0; k < 5; ++k)
        EXPECT_NEAR(coverage(w, f, 15 + k, 10), expect25[k], 1e-6) << k;
    // Width 1 at pixel scale 3 draws exactly what width 3 does at scale 1.
    OutlineFrame scaled = oneLevel();
    scaled.pixelScale = 3.0f;
    const auto a = runOutline(f, OutlinePass::params(boundaryOnly(1.0f), scaled, f.size, f.view));
    const auto b = runOutline(f, OutlinePass::params(boundaryOnly(3.0f), oneLevel(), f.size, f.view));
    EXPECT_EQ(a, b);
    for (int x = 14; x < 22; ++x)
        EXPECT_EQ(coverage(a, f, x, 10), x >= 16 && x < 19 ? 1.0f : 0.0f) << x;
}

TEST(Outline, SilhouetteOnTheBackgroundAndNothingInsideARegion) {
    test::HostFrame f = flatFrame();
    // A 10×8 rectangle of region 3 in front of the background.
    for (size_t i = 0; i < f.size.plane(); ++i)
        f.instance[i] = SEMSHADE_BACKGROUND;
    for (int y = 8; y < 16; ++y)
        for (int x = 10; x < 20; ++x) {
            f.instance[at(f, x, y)] = 0;
            f.region[at(f, x, y)] = f.regionNext[at(f, x, y)] = 3;
        }
    for (size_t i = 0; i < f.size.plane(); ++i)
        if (f.instance[i] == SEMSHADE_BACKGROUND) f.region[i] = f.regionNext[i] = 0, f.flags[i] = 0;
    const auto out = runOutline(f, OutlinePass::params(boundaryOnly(1.0f), oneLevel(), f.size, f.view));
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const bool inside = x >= 10 && x < 20 && y >= 8 && y < 16;
            const bool ring = !inside && x >= 9 && x <= 20 && y >= 7 && y <= 16;
            const bool corner = (x == 9 || x == 20) && (y == 7 || y == 16);
            const float expect = inside || !ring ? 0.0f : corner ? float(2.0 - std::sqrt(2.0)) : 1.0f;
            ASSERT_NEAR(coverage(out, f, x, y), expect, 1e-6) << x << "," << y;
        }
}

TEST(Outline, TwoLevelsBlendByT) {
    test::HostFrame f = flatFrame();
    // Level k changes at column 10, level k+1 at column 30 (depth steps back at both).
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            f.region[at(f, x, y)] = x < 10 ? 1 : 2;
            f.regionNext[at(f, x, y)] = x < 30 ? 5 : 6;
            f.depth[at(f, x, y)] = 50.0f + float(x);
        }
    OutlineFrame of = oneLevel();
    of.boundaryK1 = true;
    of.t = 0.25f;
    const auto out = runOutline(f, OutlinePass::params(boundaryOnly(1.0f), of, f.size, f.view));
    for (int x = 0; x < kW; ++x)
        EXPECT_FLOAT_EQ(coverage(out, f, x, 3), x == 10 ? 0.75f : x == 30 ? 0.25f : 0.0f) << x;
    // The atom level draws no boundaries: only level k+1's remain, at weight t.
    of.boundaryK = false;
    const auto atom = runOutline(f, OutlinePass::params(boundaryOnly(1.0f), of, f.size, f.view));
    EXPECT_FLOAT_EQ(coverage(atom, f, 10, 3), 0.0f);
    EXPECT_FLOAT_EQ(coverage(atom, f, 30, 3), 0.25f);
}

TEST(Outline, FlagOfTheNearerRegionDecides) {
    test::HostFrame f = flatFrame();
    splitRegions(f, 16, 60.0f);
    // The far region without the flag still gets the near region's silhouette...
    for (int y = 0; y < kH; ++y)
        for (int x = 16; x < kW; ++x)
            f.flags[at(f, x, y)] = 15u;
    auto out = runOutline(f, OutlinePass::params(boundaryOnly(1.0f), oneLevel(), f.size, f.view));
    EXPECT_EQ(coverage(out, f, 16, 4), 1.0f);
    // ...and without the flag on the near region there is no line at all.
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < 16; ++x)
            f.flags[at(f, x, y)] = 15u;
    out = runOutline(f, OutlinePass::params(boundaryOnly(1.0f), oneLevel(), f.size, f.view));
    for (int x = 0; x < kW; ++x)
        EXPECT_EQ(coverage(out, f, x, 4), 0.0f) << x;
}

TEST(Outline, MoleculeEdgesCreasesColoursAndDepthFade) {
    test::HostFrame f = flatFrame();
    // Same region everywhere; instance 1 from column 10 (2 Å behind); from column 30 a 20 Å
    // step back within instance 1 (a crease for a 10 Å jump threshold, not for 25 Å).
    for (int y = 0; y < kH; ++y)
        for (int x = 10; x < kW; ++x) {
            f.instance[at(f, x, y)] = 1;
            f.depth[at(f, x, y)] = x < 30 ? 52.0f : 72.0f;
        }
    Settings s = boundaryOnly(0.0f);
    s.outlineMolecule = {1.0f, {1.0f, 0.0f, 0.0f}, 0.5f, 0.0f};
    s.outlineCrease = {1.0f, {0.0f, 0.0f, 1.0f}, 1.0f, 0.0f};
    s.outlineCreaseJump = 10.0f;
    const auto out = runOutline(f, OutlinePass::params(s, oneLevel(), f.size, f.view));
    const size_t plane = f.size.plane();
    EXPECT_FLOAT_EQ(out[at(f, 10, 2)], 0.5f); // premultiplied red at half opacity
    EXPECT_FLOAT_EQ(out[3 * plane + at(f, 10, 2)], 0.5f);
    EXPECT_FLOAT_EQ(out[2 * plane + at(f, 30, 2)], 1.0f); // blue crease
    EXPECT_FLOAT_EQ(out[3 * plane + at(f, 29, 2)], 0.0f);
    s.outlineCreaseJump = 25.0f;
    EXPECT_FLOAT_EQ(
        runOutline(f, OutlinePass::params(s, oneLevel(), f.size, f.view))[3 * plane + at(f, 30, 2)], 0.0f);
    // Depth fade 0.8 over [0, 100] Å: the molecule line of a surface at 50 Å keeps 1 − 0.4.
    s.outlineMolecule.depthFade = 0.8f;
    const auto faded = runOutline(f, OutlinePass::params(s, oneLevel(), f.size, f.view));
    EXPECT_NEAR(faded[3 * plane + at(f, 10, 2)], 0.5 * 0.6, 1e-6);
}

TEST(Outline, SmallMoleculesDrawNoMoleculeLines) {
    test::HostFrame f = flatFrame(); // orthographic, 1 Å per pixel
    for (int y = 0; y < kH; ++y)
        for (int x = 10; x < kW; ++x) {
            f.instance[at(f, x, y)] = 1;
            f.depth[at(f, x, y)] = 52.0f;
        }
    Settings s = boundaryOnly(0.0f);
    s.outlineMolecule = {1.0f, {0, 0, 0}, 1.0f, 0.0f};
    s.outlineMinSize = 8.0f;
    const SemshadeOutlineParams P = OutlinePass::params(s, oneLevel(), f.size, f.view);
    const size_t a = 3 * f.size.plane() + at(f, 10, 4);
    // Instance 0 (the near one) 6 px across: below 8, no line; 12 px: half; 16 px or more: full.
    EXPECT_EQ(runOutline(f, P, {3.0f, 1.0f})[a], 0.0f);
    EXPECT_FLOAT_EQ(runOutline(f, P, {6.0f, 1.0f})[a], 0.5f);
    EXPECT_EQ(runOutline(f, P, {8.0f, 1.0f})[a], 1.0f);
    // The rule is in output pixels: at pixel scale 2 the same molecule counts half as wide.
    OutlineFrame scaled = oneLevel();
    scaled.pixelScale = 2.0f;
    EXPECT_EQ(runOutline(f, OutlinePass::params(s, scaled, f.size, f.view), {8.0f, 1.0f})[a], 0.0f);
}

// --- the whole kernel against a double-precision reference on a cluttered frame ---------------

struct HostLines {
    std::vector<double> rgb[3], alpha;
};

/// The outline kernel's definition, evaluated in double (same shared-header coverage and fade).
HostLines referenceOutline(const test::HostFrame& f, const SemshadeOutlineParams& P,
                           const std::vector<float>& radii) {
    HostLines h;
    const size_t plane = f.size.plane();
    for (auto& c : h.rgb)
        c.assign(plane, 0.0);
    h.alpha.assign(plane, 0.0);
    const auto nearer = [](double zq, double zp, bool bgP, uint32_t a, uint32_t b) {
        return bgP || zq < zp || (zq == zp && a < b);
    };
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x) {
            const size_t p = at(f, x, y);
            const bool bgP = f.instance[p] == SEMSHADE_BACKGROUND;
            double cover[3] = {0, 0, 0}, coverK1 = 0;
            const int r = int(P.radius);
            for (int qy = std::max(0, y - r); qy <= std::min(f.size.height - 1, y + r); ++qy)
                for (int qx = std::max(0, x - r); qx <= std::min(f.size.width - 1, x + r); ++qx) {
                    const size_t q = at(f, qx, qy);
                    if (q == p || f.instance[q] == SEMSHADE_BACKGROUND ||
                        !(f.flags[q] & SEMSHADE_FLAG_OUTLINE))
                        continue;
                    const double dist = std::hypot(double(qx - x), double(qy - y)), zq = f.depth[q],
                                 zp = f.depth[p];
                    const double size =
                        SEMSHADE_OUTLINE_SIZE_WEIGHT(double(radii[f.instance[q]]), zq, double(P.footprint0),
                                                     double(P.footprintPerZ), double(P.minSize));
                    const auto line = [&](uint32_t kind) {
                        const double c = SEMSHADE_OUTLINE_COVERAGE(double(P.width[kind]), dist) *
                                         (kind == SEMSHADE_LINE_BOUNDARY ? 1.0 : size);
                        return c * SEMSHADE_OUTLINE_FADE(double(P.fade[kind]), zq, double(P.fadeNear),
                                                         double(P.fadeInvRange));
                    };
                    if (f.instance[q] != f.instance[p] && nearer(zq, zp, bgP, f.instance[q], f.instance[p]))
                        cover[SEMSHADE_LINE_MOLECULE] = std::max(cover[1], line(SEMSHADE_LINE_MOLECULE));
                    if (f.region[q] != f.region[p] && nearer(zq, zp, bgP, f.region[q], f.region[p]))
                        cover[SEMSHADE_LINE_BOUNDARY] = std::max(cover[2], line(SEMSHADE_LINE_BOUNDARY));
                    if (f.regionNext[q] != f.regionNext[p] &&
                        nearer(zq, zp, bgP, f.regionNext[q], f.regionNext[p]))
                        coverK1 = std::max(coverK1, line(SEMSHADE_LINE_BOUNDARY));
                    if (!bgP && zp - zq > P.creaseJump)
                        cover[SEMSHADE_LINE_CREASE] = std::max(cover[0], line(SEMSHADE_LINE_CREASE));
                }
            cover[2] = (1.0 - P.t) * cover[2] + double(P.t) * coverK1;
            for (uint32_t k = 0; k < 3; ++k) {
                const double a = double(P.opacity[k]) * cover[k];
                for (int c = 0; c < 3; ++c)
                    h.rgb[c][p] = P.color[k][c] * a + h.rgb[c][p] * (1.0 - a);
                h.alpha[p] = a + h.alpha[p] * (1.0 - a);
            }
        }
    return h;
}

TEST(Outline, KernelMatchesDoubleReferenceOnClutter) {
    // Random overlapping discs: instances, regions at two levels, depths, some without the flag.
    test::HostFrame f = flatFrame(96, 64);
    for (size_t i = 0; i < f.size.plane(); ++i)
        f.instance[i] = SEMSHADE_BACKGROUND, f.flags[i] = 0, f.region[i] = f.regionNext[i] = 0;
    std::mt19937 rng(7);
    for (uint32_t d = 0; d < 40; ++d) {
        const int cx = int(rng() % 96), cy = int(rng() % 64), rad = 3 + int(rng() % 9);
        const float z0 = 30.0f + float(rng() % 60);
        const uint32_t region = 1 + d / 4, next = 1 + d / 8, flags = (d % 7 == 3) ? 15u : kAllFlags;
        for (int y = std::max(0, cy - rad); y < std::min(64, cy + rad); ++y)
            for (int x = std::max(0, cx - rad); x < std::min(96, cx + rad); ++x) {
                const double r2 = double((x - cx) * (x - cx) + (y - cy) * (y - cy));
                if (r2 > double(rad * rad)) continue;
                const float z = z0 - float(std::sqrt(double(rad * rad) - r2)); // a bulging disc
                const size_t p = at(f, x, y);
                if (f.instance[p] != SEMSHADE_BACKGROUND && f.depth[p] <= z) continue;
                f.instance[p] = d, f.depth[p] = z, f.region[p] = region, f.regionNext[p] = next,
                f.flags[p] = flags;
            }
    }
    Settings s;
    s.outlineEnabled = true;
    s.outlineBoundary = {2.5f, {0.1f, 0.0f, 0.2f}, 1.0f, 0.5f};
    s.outlineMolecule = {1.0f, {0.0f, 0.3f, 0.0f}, 0.8f, 0.2f};
    s.outlineCrease = {1.5f, {0.5f, 0.5f, 0.5f}, 0.6f, 0.0f};
    s.outlineCreaseJump = 3.0f;
    s.outlineMinSize = 6.0f; // with radii 2..13 Å at 1 Å per pixel: some molecules weighted, some not
    OutlineFrame of = oneLevel();
    of.boundaryK1 = true;
    of.t = 0.4f;
    of.pixelScale = 1.25f;
    const SemshadeOutlineParams P = OutlinePass::params(s, of, f.size, f.view);
    std::vector<float> radii(40);
    for (size_t d = 0; d < radii.size(); ++d)
        radii[d] = 2.0f + float(d % 12);
    const auto out = runOutline(f, P, radii);
    const HostLines ref = referenceOutline(f, P, radii);
    const size_t plane = f.size.plane();
    int lit = 0;
    for (size_t i = 0; i < plane; ++i) {
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(out[c * plane + i], ref.rgb[c][i], 2e-6) << i;
        ASSERT_NEAR(out[3 * plane + i], ref.alpha[i], 2e-6) << i;
        lit += ref.alpha[i] > 0.0;
    }
    EXPECT_GT(lit, 500); // the frame is really cluttered with lines
    EXPECT_LT(lit, int(96 * 64 * 0.8));
}

// --- fog --------------------------------------------------------------------------------------

std::vector<float> runFog(const test::HostFrame& f, const SemshadeFogParams& P) {
    cl::Context& ctx = test::device();
    GBuffer g;
    RegionBuffers r;
    test::upload(ctx, f, g, r);
    FogPass pass(ctx);
    cl::Buffer out;
    pass.run(g, P, out);
    return ctx.read<float>(out, f.size.plane());
}

TEST(Fog, LinearAndExponentialCurvesInAngstromAndSceneUnits) {
    test::HostFrame f = flatFrame();
    for (int x = 0; x < kW; ++x)
        for (int y = 0; y < kH; ++y)
            f.depth[at(f, x, y)] = 10.0f * float(x); // 0 .. 390 Å
    f.instance[at(f, 5, 5)] = SEMSHADE_BACKGROUND;
    Settings s;
    s.fogMode = FogMode::Linear;
    s.fogUnits = FogUnits::Angstrom;
    s.fogStart = 100.0f;
    s.fogEnd = 300.0f;
    s.fogStrength = 0.8f;
    OutlineFrame of;
    auto fog = runFog(f, FogPass::params(s, of, f.size));
    for (int x = 0; x < kW; ++x) {
        const double z = 10.0 * x, expect = 0.8 * std::clamp((z - 100.0) / 200.0, 0.0, 1.0);
        EXPECT_NEAR(fog[at(f, x, 3)], expect, 1e-6) << x;
    }
    EXPECT_EQ(fog[at(f, 5, 5)], 0.0f); // background
    s.fogMode = FogMode::Exponential;
    fog = runFog(f, FogPass::params(s, of, f.size));
    for (int x = 0; x < kW; ++x) {
        const double z = 10.0 * x, expect = 0.8 * (1.0 - std::exp(-3.0 * std::max((z - 100.0) / 200.0, 0.0)));
        EXPECT_NEAR(fog[at(f, x, 3)], expect, 1e-6) << x;
    }
    // Scene units: 0.5 .. 1 of a scene spanning 200..400 Å is 300..400 Å.
    s.fogMode = FogMode::Linear;
    s.fogUnits = FogUnits::Scene;
    s.fogStart = 0.5f;
    s.fogEnd = 1.0f;
    of.sceneNear = 200.0;
    of.sceneFar = 400.0;
    fog = runFog(f, FogPass::params(s, of, f.size));
    EXPECT_NEAR(fog[at(f, 35, 3)], 0.8 * 0.5, 1e-6);
    EXPECT_EQ(fog[at(f, 29, 3)], 0.0f);
}

// --- the pass graph: culled when off, one launch when on, composited in linear colour ----------

struct GraphFixture {
    Scene scene = makeSpheresScene(1500, 3);
    Renderer renderer{test::device(), scene};
    Camera camera = makeCamera(scene, CameraSpec{}, 96, 64);
    FrameSize size = FrameSize::of(96, 64);

    std::map<std::string, int> run(const Settings& s, FrameStats* stats = nullptr) {
        renderer.setSettings(s);
        const FrameStats st = renderer.render(camera, size, {});
        if (stats) *stats = st;
        std::map<std::string, int> m;
        for (const auto& r : test::device().launches())
            m[r.pass]++;
        return m;
    }
};

std::string culledReason(const FrameStats& st, const std::string& pass) {
    for (const auto& c : st.culled)
        if (c.pass == pass) return c.reason;
    return "";
}

TEST(OutlineGraph, CulledWhenOffOneLaunchWhenOn) {
    GraphFixture g;
    FrameStats st;
    auto m = g.run(Settings{}, &st);
    EXPECT_EQ(m.count("outline"), 0u);
    EXPECT_EQ(m.count("fog"), 0u);
    EXPECT_EQ(culledReason(st, "outline"), "outline.enabled is false");
    EXPECT_EQ(culledReason(st, "fog"), "fog.mode is off");
    Settings on;
    on.outlineEnabled = true;
    on.fogMode = FogMode::Linear;
    m = g.run(on, &st);
    EXPECT_EQ(m["outline"], 1);
    EXPECT_EQ(m["fog"], 1);
    EXPECT_EQ(m["composite"], 1);
    // No region with the outline flag, or fog of strength 0: culled again, with the reason.
    Settings none = on;
    for (const char* top : {"cluster", "satellite"})
        none.regionFlags[top].outline = false;
    none.fogStrength = 0.0f;
    m = g.run(none, &st);
    EXPECT_EQ(m.count("outline"), 0u);
    EXPECT_EQ(m.count("fog"), 0u);
    EXPECT_EQ(culledReason(st, "outline"), "no region has the outline flag");
    EXPECT_EQ(culledReason(st, "fog"), "fog.strength is 0");
    // Flat shading with outlines: the regions pass runs for the outline pass alone.
    Settings flat = on;
    flat.mode = ShadingMode::Flat;
    m = g.run(flat, &st);
    EXPECT_EQ(m["regions"], 1);
    EXPECT_EQ(m["outline"], 1);
    EXPECT_EQ(m.count("occlusion"), 0u);
}

TEST(OutlineGraph, CompositeLaysLinesOverTheLinearImage) {
    GraphFixture g;
    Settings s;
    s.mode = ShadingMode::Flat;
    g.run(s);
    const io::Image plain = g.renderer.readAov("composite");
    s.outlineEnabled = true;
    s.outlineBoundary.color = {1.0f, 0.5f, 0.25f};
    s.outlineMolecule.width = 0.0f;
    s.outlineCrease.width = 0.0f;
    g.run(s);
    const io::Image lined = g.renderer.readAov("composite");
    // Every pixel is either unchanged or moved toward the line colour (exactly it where opaque).
    int full = 0;
    for (size_t i = 0; i < plain.floats.size(); i += 3) {
        const float r0 = plain.floats[i], r1 = lined.floats[i];
        if (r1 == r0 || r0 > 0.9f) continue; // unchanged, or too bright to read the coverage from red
        const double a = (double(r1) - r0) / (1.0 - r0); // coverage from the red channel
        for (int c = 0; c < 3; ++c) {
            const double target = s.outlineBoundary.color[size_t(c)];
            EXPECT_NEAR(lined.floats[i + c], plain.floats[i + c] * (1.0 - a) + target * a, 1e-4) << i;
        }
        full += std::abs(a - 1.0) < 1e-6;
    }
    EXPECT_GT(full, 50);
}

} // namespace
} // namespace semshade
