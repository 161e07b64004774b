// The whole pipeline through Renderer: the pass graph runs only what the preset and the
// requested buffers call for (proved by counting kernels actually enqueued), and hard cases
// stay finite and in range in every buffer.
#include "TestDevice.hpp"
#include "render/Renderer.hpp"
#include "scene/SceneSource.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <set>

namespace semshade {
namespace {

std::map<std::string, int> launchesByPass(cl::Context& ctx) {
    std::map<std::string, int> m;
    for (const auto& r : ctx.launches())
        m[r.pass]++;
    return m;
}

std::set<std::string> kernelsLaunched(cl::Context& ctx) {
    std::set<std::string> k;
    for (const auto& r : ctx.launches())
        k.insert(r.kernel);
    return k;
}

struct Fixture {
    Scene scene = makeSpheresScene(1500, 3);
    Renderer renderer{test::device(), scene};
    Camera camera = makeCamera(scene, CameraSpec{}, 96, 64);
    FrameSize size = FrameSize::of(96, 64);

    std::map<std::string, int> run(const Settings& s, const std::vector<std::string>& aovs = {}) {
        renderer.setSettings(s);
        renderer.render(camera, size, aovs);
        return launchesByPass(test::device());
    }
};

TEST(PipelineCulling, FullPresetRunsEveryPass) {
    Fixture f;
    const auto m = f.run(Settings{});
    for (const char* p : {"gbuffer", "regions", "occlusion", "bounce", "shadow", "blur-occlusion",
                          "blur-bounce", "blur-shadow", "composite"})
        EXPECT_GT(m.count(p) ? m.at(p) : 0, 0) << p;
    EXPECT_EQ(m.at("blur-occlusion"), 2); // horizontal + vertical
    EXPECT_EQ(m.at("composite"), 1);
}

TEST(PipelineCulling, BounceStrengthZeroRemovesBounceAndItsBlur) {
    Fixture f;
    Settings s;
    s.bounceStrength = 0.0f;
    const auto m = f.run(s);
    EXPECT_EQ(m.count("bounce"), 0u);
    EXPECT_EQ(m.count("blur-bounce"), 0u);
    EXPECT_GT(m.count("occlusion"), 0u);
}

TEST(PipelineCulling, NoShadowCasterOrKeyLightOffRemovesTheMarch) {
    Fixture f;
    Settings s;
    for (const char* top : {"cluster", "satellite"})
        s.regionFlags[top].castsShadow = false;
    auto m = f.run(s);
    EXPECT_EQ(m.count("shadow"), 0u);
    EXPECT_EQ(m.count("blur-shadow"), 0u);
    Settings k;
    k.key.intensity = 0.0f;
    m = f.run(k);
    EXPECT_EQ(m.count("shadow"), 0u);
}

TEST(PipelineCulling, BlurRadiusZeroRemovesThatBlurOnly) {
    Fixture f;
    Settings s;
    s.occlusionBlurRadius = 0;
    const auto m = f.run(s);
    EXPECT_EQ(m.count("blur-occlusion"), 0u);
    EXPECT_GT(m.count("blur-shadow"), 0u);
    EXPECT_GT(m.count("occlusion"), 0u);
}

TEST(PipelineCulling, OcclusionOffWhenStrengthZeroOrNoCasterOrFlat) {
    Fixture f;
    Settings s;
    s.occlusionStrength = 0.0f;
    EXPECT_EQ(f.run(s).count("occlusion"), 0u);
    Settings c;
    for (const char* top : {"cluster", "satellite"})
        c.regionFlags[top].castsOcclusion = false;
    EXPECT_EQ(f.run(c).count("occlusion"), 0u);
    Settings flat;
    flat.mode = ShadingMode::Flat;
    const auto m = f.run(flat);
    for (const char* p : {"occlusion", "bounce", "shadow", "blur-occlusion", "blur-bounce", "blur-shadow"})
        EXPECT_EQ(m.count(p), 0u) << p;
    EXPECT_EQ(m.at("composite"), 1);
}

TEST(PipelineCulling, BlendEndpointsEvaluateOneRegionSet) {
    Fixture f;
    CameraSpec spec;
    spec.distance = 256.0; // exactly representable as a float threshold too
    f.camera = makeCamera(f.scene, spec, 96, 64);
    Settings s;
    const double d = f.camera.distance;
    // Camera exactly on a threshold → one level; halfway between two → both.
    s.thresholds = {float(d * 4), float(d), float(d / 4), float(d / 8)};
    s.levels = {0, 1, 2, 3}; // builtin:spheres: compartment depths 0 and 1, molecules, atoms
    f.run(s);
    auto k = kernelsLaunched(test::device());
    EXPECT_TRUE(k.count("occlusion_one_level")) << "one-level kernel expected";
    EXPECT_FALSE(k.count("occlusion_two_levels"));
    s.thresholds = {float(d * 4), float(d * 1.5), float(d / 2), float(d / 8)};
    f.run(s);
    k = kernelsLaunched(test::device());
    EXPECT_TRUE(k.count("occlusion_two_levels"));
}

TEST(PipelineCulling, RequestedBufferPinsItsProducer) {
    Fixture f;
    Settings s;
    s.bounceStrength = 0.0f;
    const auto m = f.run(s, {"bounce"});
    EXPECT_GT(m.count("bounce"), 0u); // asked for: runs although the composite does not read it
    EXPECT_EQ(m.count("blur-bounce"), 0u);
    // Asking only for the G-buffer on a flat preset runs the G-buffer and the composite.
    Settings flat;
    flat.mode = ShadingMode::Flat;
    const auto g = f.run(flat, {"depth"});
    EXPECT_EQ(g.size(), 2u);
}

void expectFiniteAndInRange(Renderer& r) {
    for (const auto& name : Renderer::aovNames()) {
        const io::Image img = r.readAov(name);
        if (img.isUint) continue;
        float lo = 1e30f, hi = -1e30f;
        for (float v : img.floats) {
            ASSERT_TRUE(std::isfinite(v)) << name;
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
        if (name == "visibility" || name == "shadow" || name == "shadow-blurred" || name == "final") {
            EXPECT_GE(lo, 0.0f) << name;
            EXPECT_LE(hi, 1.0f) << name;
        }
        if (name == "occlusion" || name == "bounce" || name == "composite" || name == "bounce-blurred" ||
            name == "occlusion-blurred") {
            EXPECT_GE(lo, 0.0f) << name;
        }
    }
}

TEST(PipelineHardCases, EveryBufferFiniteAndInRange) {
    const Scene scene = makeSpheresScene(2000, 5);
    Renderer r(test::device(), scene);
    const auto& all = Renderer::aovNames();
    struct Case {
        const char* what;
        CameraSpec spec;
        int w, h;
    };
    std::vector<Case> cases;
    cases.push_back({"default", CameraSpec{}, 80, 48});
    CameraSpec grazing;
    grazing.viewDir = {0.0, -0.02, -1.0};
    grazing.distance = 30.0;
    cases.push_back({"grazing, close", grazing, 64, 40});
    CameraSpec inside;
    inside.distance = 0.0; // camera at the scene centre, inside the cluster
    cases.push_back({"camera inside", inside, 48, 32});
    cases.push_back({"1x1", CameraSpec{}, 1, 1});
    CameraSpec ortho;
    ortho.orthoHeight = 120.0;
    cases.push_back({"orthographic", ortho, 61, 37});
    for (const auto& c : cases) {
        SCOPED_TRACE(c.what);
        const Camera cam = makeCamera(scene, c.spec, c.w, c.h);
        r.setSettings(Settings{});
        r.render(cam, FrameSize::of(c.w, c.h), all);
        expectFiniteAndInRange(r);
    }
    // Extreme parameters: tiny and huge radii, zero and one sample, light behind the camera
    // and parallel to the view plane.
    std::vector<Settings> extremes(5);
    extremes[0].nearRadius = extremes[0].farRadius = 0.01f;
    extremes[1].nearRadius = 1e5f;
    extremes[1].farRadius = 1e6f;
    extremes[2].samples = 1;
    extremes[3].key.direction = {0.0f, 0.0f, 1.0f};
    extremes[4].key.direction = {1.0f, 0.0f, 0.0f};
    const Camera cam = makeCamera(scene, CameraSpec{}, 48, 32);
    for (size_t i = 0; i < extremes.size(); ++i) {
        SCOPED_TRACE("extreme settings " + std::to_string(i));
        r.setSettings(extremes[i]);
        r.render(cam, FrameSize::of(48, 32), all);
        expectFiniteAndInRange(r);
    }
}

TEST(PipelineHardCases, FarFromOriginMatchesSameSceneAtOrigin) {
    Scene a = makeSpheresScene(800, 9), b = a;
    for (auto& inst : b.instances)
        inst.position += glm::dvec3(1e5, -1e5, 1e5);
    b.finalize();
    Renderer ra(test::device(), a), rb(test::device(), b);
    const Camera ca = makeCamera(a, CameraSpec{}, 64, 48), cb = makeCamera(b, CameraSpec{}, 64, 48);
    ra.render(ca, FrameSize::of(64, 48), {"visibility"});
    const io::Image va = ra.readAov("visibility"), fa = ra.readAov("final");
    rb.render(cb, FrameSize::of(64, 48), {"visibility"});
    const io::Image vb = rb.readAov("visibility"), fb = rb.readAov("final");
    double worst = 0.0;
    for (size_t i = 0; i < va.floats.size(); ++i)
        worst = std::max(worst, double(std::abs(va.floats[i] - vb.floats[i])));
    EXPECT_LT(worst, 0.02);
    int differing = 0;
    for (size_t i = 0; i < fa.floats.size(); ++i)
        differing += std::abs(fa.floats[i] - fb.floats[i]) > 2.5f / 255;
    EXPECT_LT(differing, int(fa.floats.size() / 200));
}

TEST(PipelineHardCases, BlendSweepChangesVisibilityContinuously) {
    // V = (1 - t) V_k + t V_k+1 per pixel, so a step Δt can change no pixel by more than Δt.
    // Thresholds move instead of the camera so the geometry stays fixed and only t changes.
    const Scene scene = makeSpheresScene(1500, 11);
    Renderer r(test::device(), scene);
    const Camera cam = makeCamera(scene, CameraSpec{}, 48, 32);
    const float d = float(cam.distance);
    std::vector<float> previous;
    const int steps = 20;
    for (int i = 0; i <= steps; ++i) {
        const float t = float(i) / steps;
        Settings s;
        // Levels 0 (compartments) and 3 (molecules) bracket the camera: t = (T0 - d) / (T0 - T1).
        s.levels = {0, 3};
        s.thresholds = {d + 100.0f * t, d + 100.0f * t - 100.0f};
        // Level 3 is the atom level, where LOD draws atoms only: with LOD on, t > 0 would also
        // change the geometry (that switch is bounded in lod_test); here only t may change.
        s.lodEnabled = false;
        r.setSettings(s);
        const FrameStats st = r.render(cam, FrameSize::of(48, 32), {"visibility"});
        EXPECT_NEAR(st.levels.t == 0.0f && i == steps ? 1.0f : st.levels.t, t, 1e-3f);
        const io::Image v = r.readAov("visibility");
        for (size_t p = 0; p < previous.size(); ++p)
            ASSERT_LE(std::abs(v.floats[p] - previous[p]), 1.0f / steps + 2e-3f)
                << "pixel " << p << " t " << t;
        previous = v.floats;
    }
}

} // namespace
} // namespace semshade

namespace semshade {
namespace {

// The display image is the composite, exposed, tone mapped (ACES fit) and sRGB-encoded with
// exact rounding: check every pixel against the host's double-precision encoding.
TEST(PipelineComposite, DisplayIsExactlyRoundedEncodingOfComposite) {
    const Scene scene = makeSpheresScene(1500, 4);
    Renderer r(test::device(), scene);
    Settings s;
    s.exposure = 0.5f;
    r.setSettings(s);
    r.render(makeCamera(scene, CameraSpec{}, 80, 56), FrameSize::of(80, 56), {"composite", "id"});
    const io::Image lin = r.readAov("composite"), disp = r.readAov("final"), id = r.readAov("id");
    int checked = 0;
    for (size_t p = 0; p < lin.pixelCount(); ++p) {
        if (id.uints[2 * p] == 0xffffffffu) continue;
        for (int c = 0; c < 3; ++c) {
            const double x = double(lin.floats[3 * p + c]) * std::exp2(0.5);
            const double y = (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14);
            const double t = std::clamp(y, 0.0, 1.0);
            const double e = t <= 0.0031308 ? 12.92 * t : 1.055 * std::pow(t, 1 / 2.4) - 0.055;
            const double code = e * 255.0;
            if (std::abs(code - std::floor(code) - 0.5) < 2e-3) continue; // a float-rounding tie
            ASSERT_EQ(int(std::lround(disp.floats[3 * p + c] * 255.0f)), int(std::lround(code)))
                << "pixel " << p << " channel " << c << " linear " << lin.floats[3 * p + c];
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000);
}

} // namespace
} // namespace semshade
