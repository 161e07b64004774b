// The object-space reference tracer (core/reference) against analytic visibility, and its
// semantic rule against the screen-space kernel's.
//
// Analytic answers used (receiver x with unit normal n, occluder ball of radius r whose centre
// lies at distance d from x, at angle α from n, wholly above x's tangent plane):
//  - cosine-weighted fraction of directions that hit the ball (its projected solid angle / π,
//    the differential-area-to-sphere form factor): (r/d)² cos α. Unbounded AO, and Hit mode with
//    R ≥ d + r, give V = 1 − (r/d)² cos α; Hit mode with R < d − r gives V = 1 exactly.
//  - Matched mode (points x + λ R ω, λ uniform): E[fraction of [0, R] inside the ball] =
//    (1/(π R)) ∫_ball cos θ / |p − x|² dV. The integrand is n · (p − x)/|p − x|³, a harmonic
//    field away from x, so by the mean-value property the integral is the ball's volume times its
//    value at the centre: V_R = 1 − 4 r³ cos α / (3 R d²) for R ≥ d + r. Near and far multiply.
#include "TestDevice.hpp"
#include "reference/ReferenceTracer.hpp"
#include "render/Renderer.hpp"
#include "shared/frame_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <limits>
#include <vector>

namespace semshade {
namespace {

// A scene of single-atom templates: ground = a huge ball whose top is the plane y = 0 (the
// receiver's own sphere never occludes it, and points of its upper hemisphere never see it).
struct Balls {
    Scene scene;
    Camera camera;
    glm::dmat3 view{1.0};

    int node(const std::string& path) {
        const int found = scene.findNode(path);
        if (found >= 0) return found;
        const auto slash = path.rfind('/');
        const int parent = slash == std::string::npos ? -1 : node(path.substr(0, slash));
        return scene.addNode(slash == std::string::npos ? path : path.substr(slash + 1), parent);
    }
    uint32_t add(const std::string& path, glm::dvec3 centre, double radius) {
        MoleculeTemplate t;
        t.name = "ball" + std::to_string(scene.templates.size());
        t.atoms = {glm::vec4(0, 0, 0, float(radius))};
        t.colors = {0xffb0b0b0u};
        scene.templates.push_back(t);
        Instance inst;
        inst.templateIndex = uint32_t(scene.templates.size() - 1);
        inst.node = uint32_t(node(path));
        inst.position = centre;
        scene.instances.push_back(inst);
        return uint32_t(scene.instances.size() - 1);
    }
    void finish(const CameraSpec& spec = {}, int w = 64, int h = 64) {
        scene.finalize();
        camera = makeCamera(scene, spec, w, h);
        view = camera.viewRotation();
    }
    glm::dvec3 toView(glm::dvec3 p) const { return camera.toView(p); }
    glm::dvec3 dirToView(glm::dvec3 d) const { return view * d; }
};

constexpr double kGround = 1e5;

Settings plainSettings(ShadingMode mode = ShadingMode::Semantic) {
    Settings s;
    s.mode = mode;
    s.levels = {0};
    s.thresholds = {1.0f};
    s.shadowStrength = 0.0f;
    return s;
}

// Occluder ball of radius r at distance d from the origin, at angle α from +y (in the x–y plane).
struct PlaneUnderBall : Balls {
    uint32_t ground = 0;
    PlaneUnderBall(double r, double d, double alpha, const std::string& ballPath = "ball") {
        ground = add("ground", {0, -kGround, 0}, kGround);
        add(ballPath, {d * std::sin(alpha), d * std::cos(alpha), 0}, r);
        finish();
    }
    ReferenceSample at(ReferenceTracer& tracer, ReferenceMode mode, int rays, uint64_t stream = 7) const {
        return tracer.shade(toView({0, 0, 0}), dirToView({0, 1, 0}), ground, 0, mode, rays, stream);
    }
};

TEST(ReferenceBvh, VisitsOnlyBoxesOnTheRayOrAroundThePoint) {
    // 1000 unit boxes on a line along x; rays with an infinite tMax must still skip missed boxes.
    std::vector<glm::vec3> lo, hi;
    for (int i = 0; i < 1000; ++i) {
        lo.push_back({float(2 * i), 0, 0});
        hi.push_back({float(2 * i + 1), 1, 1});
    }
    Bvh bvh;
    bvh.build(lo, hi);
    std::vector<uint32_t> seen;
    double tMax = std::numeric_limits<double>::infinity();
    bvh.visitRay({-1, 0.5, 0.5}, {1, 0, 0}, tMax, [&](uint32_t i) { return seen.push_back(i), true; });
    EXPECT_EQ(seen.size(), 1000u); // along the line: every box
    seen.clear();
    bvh.visitRay({10.5, -1, 0.5}, {0, 1, 0}, tMax, [&](uint32_t i) { return seen.push_back(i), true; });
    // Across it: the one leaf (of at most 4 boxes) holding box 5; callers test the primitive.
    EXPECT_LE(seen.size(), 4u);
    EXPECT_NE(std::find(seen.begin(), seen.end(), 5u), seen.end());
    seen.clear();
    bvh.visitRay({0, 5, 0}, {1, 0, 0}, tMax, [&](uint32_t i) { return seen.push_back(i), true; });
    EXPECT_TRUE(seen.empty()); // parallel, beside it: none
    bvh.visitPoint({40.5, 0.5, 0.5}, [&](uint32_t i) { return seen.push_back(i), true; });
    EXPECT_LE(seen.size(), 4u);
    EXPECT_NE(std::find(seen.begin(), seen.end(), 20u), seen.end());
}

TEST(Reference, UnoccludedPlaneIsExactlyOne) {
    Balls b;
    const uint32_t g = b.add("ground", {0, -kGround, 0}, kGround);
    b.add("ball", {0, -50, 500}, 5.0); // below the horizon: never in the upper hemisphere
    b.finish();
    ReferenceTracer tracer(b.scene);
    tracer.setView(b.camera, plainSettings());
    for (ReferenceMode m : {ReferenceMode::Matched, ReferenceMode::Hit, ReferenceMode::Unbounded}) {
        const ReferenceSample s = tracer.shade(b.toView({0, 0, 0}), b.dirToView({0, 1, 0}), g, 0, m, 512, 3);
        EXPECT_EQ(s.visibility, 1.0) << toString(m);
        EXPECT_EQ(s.error, 0.0) << toString(m);
    }
}

TEST(Reference, PlaneUnderBallMatchesTheFormFactor) {
    const double r = 4.0;
    for (double d : {8.0, 20.0})
        for (double alpha : {0.0, 0.6}) {
            PlaneUnderBall p(r, d, alpha);
            ReferenceTracer tracer(p.scene);
            Settings s = plainSettings();
            s.nearRadius = float(d + r + 1); // the ball lies wholly within both radii
            s.farRadius = float(3 * (d + r));
            tracer.setView(p.camera, s);
            const double hitFraction = (r / d) * (r / d) * std::cos(alpha);
            const ReferenceSample u = p.at(tracer, ReferenceMode::Unbounded, 8192);
            EXPECT_NEAR(u.visibility, 1 - hitFraction, 4 * u.error) << d << " " << alpha;
            // One binary ray per sample: the standard error is the binomial one.
            EXPECT_NEAR(u.error, std::sqrt(hitFraction * (1 - hitFraction) / 8192), 0.1 * u.error);
            const ReferenceSample h = p.at(tracer, ReferenceMode::Hit, 8192);
            const double both = (1 - hitFraction) * (1 - hitFraction);
            EXPECT_NEAR(h.visibility, both, 4 * h.error) << d << " " << alpha;
            const ReferenceSample m = p.at(tracer, ReferenceMode::Matched, 8192);
            const auto matched = [&](double R) {
                return 1 - 4 * r * r * r * std::cos(alpha) / (3 * R * d * d);
            };
            EXPECT_NEAR(m.visibility, matched(s.nearRadius) * matched(s.farRadius), 4 * m.error)
                << d << " " << alpha;
            EXPECT_GT(m.error, 0.0);
        }
}

TEST(Reference, BallBeyondTheRadiiDoesNotOcclude) {
    PlaneUnderBall p(3.0, 20.0, 0.3);
    ReferenceTracer tracer(p.scene);
    Settings s = plainSettings();
    s.nearRadius = 10.0f;
    s.farRadius = 16.0f; // < d − r
    tracer.setView(p.camera, s);
    EXPECT_EQ(p.at(tracer, ReferenceMode::Hit, 1024).visibility, 1.0);
    EXPECT_EQ(p.at(tracer, ReferenceMode::Matched, 1024).visibility, 1.0);
    EXPECT_LT(p.at(tracer, ReferenceMode::Unbounded, 1024).visibility, 1.0);
}

TEST(Reference, TwoBallsFollowTheSemanticRuleAndFlags) {
    // Receiver: the top of ball A; occluder: ball B straight above it.
    const double rA = 3.0, rB = 2.0, d = 9.0;
    const auto build = [&](const std::string& pathA, const std::string& pathB) {
        auto b = std::make_unique<Balls>();
        b->add(pathA, {0, 0, 0}, rA);
        b->add(pathB, {0, rA + d, 0}, rB);
        CameraSpec spec;
        spec.distance = 1000.0;
        b->finish(spec);
        return b;
    };
    const double expected = 1 - (rB / d) * (rB / d);
    const auto vis = [&](Balls& b, const Settings& s) {
        ReferenceTracer tracer(b.scene);
        tracer.setView(b.camera, s);
        return tracer.shade(b.toView({0, rA, 0}), b.dirToView({0, 1, 0}), 0, 0, ReferenceMode::Unbounded,
                            8192, 11);
    };
    auto other = build("a", "b");
    const ReferenceSample diff = vis(*other, plainSettings());
    EXPECT_NEAR(diff.visibility, expected, 4 * diff.error);
    auto same = build("a", "a");
    EXPECT_EQ(vis(*same, plainSettings()).visibility, 1.0); // same region: no occlusion
    EXPECT_NEAR(vis(*same, plainSettings(ShadingMode::Ssdo)).visibility, expected, 4 * diff.error);
    Settings noCast = plainSettings();
    noCast.regionFlags["b"].castsOcclusion = false;
    EXPECT_EQ(vis(*other, noCast).visibility, 1.0);
    Settings noReceive = plainSettings();
    noReceive.regionFlags["a"].receivesOcclusion = false;
    EXPECT_EQ(vis(*other, noReceive).visibility, 1.0);
    Settings half = plainSettings();
    half.occlusionStrength = 0.5f;
    EXPECT_NEAR(vis(*other, half).visibility, 1 - 0.5 * (1 - expected), 4 * diff.error);

    // Two levels: compartment depth 0 ("x" holds both: same region) and depth 1 (a ≠ b),
    // blended with t: only the level-1 share occludes.
    auto nested = build("x/a", "x/b");
    Settings blend = plainSettings();
    blend.levels = {0, 1};
    blend.thresholds = {float(nested->camera.distance + 100), float(nested->camera.distance - 300)};
    const double t = 100.0 / 400.0;
    const ReferenceSample two = vis(*nested, blend);
    EXPECT_NEAR(two.visibility, (1 - t) * 1.0 + t * expected, 4 * two.error + 1e-12);
}

TEST(Reference, StandardErrorShrinksAsOneOverSqrtN) {
    PlaneUnderBall p(4.0, 9.0, 0.2);
    ReferenceTracer tracer(p.scene);
    Settings s = plainSettings();
    s.nearRadius = 8.0f;
    s.farRadius = 30.0f;
    tracer.setView(p.camera, s);
    for (ReferenceMode m : {ReferenceMode::Matched, ReferenceMode::Hit}) {
        // Mean reported errors over independent streams (one estimate of the error is itself noisy).
        double e256 = 0, e4096 = 0;
        std::vector<double> v;
        for (uint64_t k = 0; k < 200; ++k) {
            const ReferenceSample r = p.at(tracer, m, 256, 100 + k);
            v.push_back(r.visibility);
            e256 += r.error / 200;
        }
        for (uint64_t k = 0; k < 20; ++k)
            e4096 += p.at(tracer, m, 4096, 1000 + k).error / 20;
        EXPECT_NEAR(e256 / e4096, 4.0, 0.2) << toString(m);
        // The reported error is the real spread of independent estimates.
        double mean = 0, var = 0;
        for (double x : v)
            mean += x / v.size();
        for (double x : v)
            var += (x - mean) * (x - mean) / (v.size() - 1);
        EXPECT_NEAR(std::sqrt(var), e256, 0.15 * e256) << toString(m);
    }
}

TEST(Reference, ShadowRayFollowsLightDistanceAndFlags) {
    PlaneUnderBall p(4.0, 30.0, 0.5);
    Settings s = plainSettings();
    s.shadowStrength = 0.85f;
    s.occlusionStrength = 0.0f;
    const glm::dvec3 toBall = p.dirToView({std::sin(0.5), std::cos(0.5), 0});
    s.key.direction = {float(toBall.x), float(toBall.y), float(toBall.z)};
    s.shadowMaxDistance = 100.0f;
    ReferenceTracer tracer(p.scene);
    tracer.setView(p.camera, s);
    EXPECT_EQ(p.at(tracer, ReferenceMode::Matched, 1).shadow, 1.0);
    s.shadowMaxDistance = 20.0f; // ends before the ball (d − r = 26)
    tracer.setView(p.camera, s);
    EXPECT_EQ(p.at(tracer, ReferenceMode::Matched, 1).shadow, 0.0);
    s.shadowMaxDistance = 100.0f;
    s.regionFlags["ball"].castsShadow = false;
    tracer.setView(p.camera, s);
    EXPECT_EQ(p.at(tracer, ReferenceMode::Matched, 1).shadow, 0.0);
    s.regionFlags.clear();
    const glm::dvec3 beside = p.dirToView(glm::normalize(glm::dvec3(-1, 1, 0)));
    s.key.direction = {float(beside.x), float(beside.y), float(beside.z)};
    tracer.setView(p.camera, s);
    EXPECT_EQ(p.at(tracer, ReferenceMode::Matched, 1).shadow, 0.0);
}

TEST(Reference, PrimaryRaysSeeTheAnalyticDisc) {
    Balls b;
    b.add("ball", {0, 0, 0}, 10.0);
    CameraSpec spec;
    spec.distance = 60.0;
    b.finish(spec, 48, 32);
    ReferenceTracer tracer(b.scene);
    tracer.setView(b.camera, plainSettings());
    ReferenceOptions o;
    o.rays = 4;
    const ReferenceFrame f = tracer.render(48, 32, o);
    int mismatches = 0, hits = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 48; ++x) {
            const double u = ((x + 0.5) * 2.0 / 48 - 1) * b.camera.tanHalfFovY * 1.5;
            const double v = (1 - (y + 0.5) * 2.0 / 32) * b.camera.tanHalfFovY;
            const glm::dvec3 d = glm::normalize(glm::dvec3(u, v, 1));
            // Distance of the ball centre (0, 0, 60) from the ray: hit iff below the radius.
            const double along = 60.0 * d.z, perp = std::sqrt(60.0 * 60.0 - along * along);
            const bool hit = perp < 10.0;
            const size_t i = size_t(y) * 48 + x;
            mismatches += hit != bool(f.surface[i]);
            if (hit && f.surface[i]) {
                ++hits;
                const double t = along - std::sqrt(100.0 - perp * perp);
                EXPECT_NEAR(f.depth[i], t * d.z, 1e-3);
            }
        }
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(hits, 100);
}

// Screen space sees everything here (an orthographic view from above onto a ground and balls
// larger than the radii, nothing hidden or off screen), so the screen-space kernel and the
// reference must agree on whose occlusion counts: exactly 1 where the rule admits no occluder,
// and the same mean darkening around the balls where it does.
TEST(Reference, SemanticRuleMatchesTheScreenSpaceKernel) {
    Balls b;
    b.add("ground", {0, -kGround, 0}, kGround);
    b.add("balls/a", {-5.5, 5.2, 0}, 5.0);
    b.add("balls/b", {5.5, 5.2, 0}, 5.0);
    CameraSpec spec;
    spec.viewDir = {0, -1, 0};
    spec.up = {0, 0, -1};
    spec.orthoHeight = 32.0;
    spec.distance = kGround + 4000.0; // camera 4000 Å above the ground's top
    const int W = 96, H = 96;
    b.finish(spec, W, H);
    Renderer renderer(test::device(), b.scene);
    ReferenceTracer tracer(b.scene);

    struct Case {
        std::string name;
        int level;
        bool castsOff;
    };
    for (const Case& c :
         {Case{"level 0", 0, false}, Case{"level 1", 1, false}, Case{"balls cast nothing", 1, true}}) {
        Settings s = plainSettings();
        s.levels = {c.level};
        s.nearRadius = 3.0f;
        s.farRadius = 6.0f;
        s.samples = 256;
        s.occlusionBlurRadius = 0;
        s.bounceStrength = 0.0f;
        if (c.castsOff) s.regionFlags["balls"].castsOcclusion = false;
        renderer.setSettings(s);
        renderer.render(b.camera, FrameSize::of(W, H), {"visibility", "id"});
        const io::Image vis = renderer.readAov("visibility"), id = renderer.readAov("id");
        tracer.setView(b.camera, s);
        ReferenceOptions o;
        o.rays = 256;
        const ReferenceFrame ref = tracer.render(W, H, o);

        // Per receiver (ground, ball a, ball b): mean visibility over pixels both see it on.
        double ss[3] = {0, 0, 0}, rs[3] = {0, 0, 0}, ssMin[3] = {1, 1, 1}, rsMin[3] = {1, 1, 1};
        double ringSs[3] = {0, 0, 0}, ringRs[3] = {0, 0, 0}; // over pixels either method darkens
        int count[3] = {0, 0, 0}, ring[3] = {0, 0, 0};
        for (int i = 0; i < W * H; ++i) {
            if (!ref.surface[i] || id.uints[2 * i] != ref.instance[i]) continue;
            const int k = int(ref.instance[i]);
            ss[k] += vis.floats[i];
            rs[k] += ref.visibility[i];
            if (vis.floats[i] < 1.0f || ref.visibility[i] < 1.0f) {
                ringSs[k] += vis.floats[i];
                ringRs[k] += ref.visibility[i];
                ++ring[k];
            }
            ssMin[k] = std::min(ssMin[k], double(vis.floats[i]));
            rsMin[k] = std::min(rsMin[k], double(ref.visibility[i]));
            ++count[k];
        }
        for (int k = 0; k < 3; ++k) {
            ASSERT_GT(count[k], 100) << c.name;
            ss[k] /= count[k];
            rs[k] /= count[k];
            ringSs[k] /= std::max(ring[k], 1);
            ringRs[k] /= std::max(ring[k], 1);
        }
        SCOPED_TRACE(c.name);
        char summary[512] = "";
        for (int k = 0, n = 0; k < 3; ++k)
            n += std::snprintf(
                summary + n, sizeof summary - n,
                "receiver %d: mean %.4f screen / %.4f reference, darkened pixels %.4f / %.4f (%d); ", k,
                ss[k], rs[k], ringSs[k], ringRs[k], ring[k]);
        SCOPED_TRACE(summary);
        // Ground: occluded by the balls (another region) unless they cast nothing.
        if (c.castsOff) {
            EXPECT_EQ(ssMin[0], 1.0);
            EXPECT_EQ(rsMin[0], 1.0);
        } else {
            EXPECT_LT(ssMin[0], 0.9);
            EXPECT_LT(rsMin[0], 0.9);
            EXPECT_NEAR(ss[0], rs[0], 0.01);
            EXPECT_NEAR(ringSs[0], ringRs[0], 0.03);
        }
        // Balls seen from above: each other only when a and b are different regions (level 1).
        for (int k = 1; k < 3; ++k) {
            if (c.level == 0 || c.castsOff) {
                EXPECT_EQ(ssMin[k], 1.0);
                EXPECT_EQ(rsMin[k], 1.0);
            } else {
                EXPECT_LT(ssMin[k], 0.95);
                EXPECT_LT(rsMin[k], 0.95);
                EXPECT_NEAR(ss[k], rs[k], 0.01);
                EXPECT_NEAR(ringSs[k], ringRs[k], 0.03);
            }
        }
    }
}

// Rows are tasks of the task system and every pixel has its own stream: the frame is the same
// bit for bit on one thread or several.
TEST(Reference, FrameDoesNotDependOnTheThreadCount) {
    Balls b; // two touching balls: occlusion varies across the frame
    b.add("ball", {0, 0, 0}, 10.0);
    b.add("other", {9, 9, 6}, 6.0);
    CameraSpec spec;
    spec.distance = 60.0;
    b.finish(spec, 40, 30);
    ReferenceTracer tracer(b.scene);
    tracer.setView(b.camera, plainSettings());
    ReferenceOptions o;
    o.rays = 8;
    o.threads = 1;
    const ReferenceFrame one = tracer.render(40, 30, o);
    for (const int threads : {3, 0}) {
        o.threads = threads;
        const ReferenceFrame f = tracer.render(40, 30, o);
        EXPECT_EQ(f.surface, one.surface) << threads;
        EXPECT_EQ(f.instance, one.instance) << threads;
        EXPECT_EQ(f.atom, one.atom) << threads;
        EXPECT_EQ(f.depth, one.depth) << threads;
        EXPECT_EQ(f.visibility, one.visibility) << threads;
        EXPECT_EQ(f.visibilityError, one.visibilityError) << threads;
        EXPECT_EQ(f.shadow, one.shadow) << threads;
        EXPECT_EQ(f.occlusionRgb, one.occlusionRgb) << threads;
    }
    int surface = 0;
    for (const uint8_t v : one.surface)
        surface += v;
    EXPECT_GT(surface, 100); // the frame sees the balls, not only background
    EXPECT_LT(*std::min_element(one.visibility.begin(), one.visibility.end()), 0.9f); // and some occlusion
}

} // namespace
} // namespace semshade
