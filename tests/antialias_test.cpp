// Antialiasing by progressive refinement: the Halton pixel jitter, the reconstruction filter,
// every pass following the jittered grid, and the resolved coverage of a single sphere
// against its exact filtered area fraction.
#include "TestDevice.hpp"
#include "passes/CompositePass.hpp"
#include "render/Renderer.hpp"
#include "scene/SceneSource.hpp"
#include "shared/resolve_types.h"
#include "shared/sampling.h"

#include <cmath>
#include <gtest/gtest.h>

namespace semshade {
namespace {

// The radical inverse in double, written independently of sampling.h's fixed point.
double radicalInverse(uint32_t n, uint32_t base) {
    double r = 0.0, f = 1.0 / base;
    for (; n > 0; n /= base, f /= base)
        r += f * double(n % base);
    return r;
}

TEST(Antialias, JitterIsTheShiftedHaltonSequenceAndFrameZeroIsTheCentre) {
    EXPECT_EQ(semshade_pixel_jitter(0, 0), 0.0f);
    EXPECT_EQ(semshade_pixel_jitter(0, 1), 0.0f);
    double sum[2] = {0.0, 0.0};
    for (uint32_t n = 0; n < 256; ++n)
        for (uint32_t d = 0; d < 2; ++d) {
            const double h = radicalInverse(n, d == 0 ? 2 : 3);
            const double expected = std::fmod(h + 0.5, 1.0) - 0.5;
            const float j = semshade_pixel_jitter(n, d);
            EXPECT_GE(j, -0.5f);
            EXPECT_LT(j, 0.5f);
            EXPECT_NEAR(j, expected, 1e-7) << "frame " << n << " axis " << d;
            sum[d] += j;
        }
    // Low discrepancy: 256 points average to the centre far closer than random ones would
    // (σ of a random mean ≈ 0.29 / 16 = 0.018).
    EXPECT_NEAR(sum[0] / 256, -0.5 / 256, 1e-9); // base 2: exactly the grid k/256 − 1/2, shifted
    EXPECT_NEAR(sum[1] / 256, 0.0, 0.004);
}

TEST(Antialias, BlackmanHarrisWindow) {
    EXPECT_NEAR(blackmanHarris(0.0, 3.0), 1.0, 1e-15); // the four coefficients sum to 1
    EXPECT_EQ(blackmanHarris(1.5, 3.0), 0.0);
    EXPECT_EQ(blackmanHarris(-1.6, 3.0), 0.0);
    for (double d : {0.1, 0.5, 0.9, 1.3}) {
        EXPECT_NEAR(blackmanHarris(d, 3.0), blackmanHarris(-d, 3.0), 1e-15);
        EXPECT_LT(blackmanHarris(d + 0.1, 3.0), blackmanHarris(d, 3.0)); // falls off monotonically
    }
    // Its integral is a0 · width (the cosine terms integrate to 0 over whole periods).
    double integral = 0.0;
    const int steps = 30000;
    for (int i = 0; i < steps; ++i)
        integral += blackmanHarris(-1.5 + (i + 0.5) * 3.0 / steps, 3.0) * 3.0 / steps;
    EXPECT_NEAR(integral, 0.35875 * 3.0, 1e-9);
    // The resolve's factors: the window at the neighbours' sample offsets.
    for (double j : {-0.5, -0.2, 0.0, 0.3}) {
        const std::array<float, 3> w = resolveFilterWeights(j);
        for (int d = -1; d <= 1; ++d)
            EXPECT_FLOAT_EQ(w[size_t(d + 1)], float(blackmanHarris(d + j, 3.0)));
    }
}

// Settings that make every frame cheap and keep the effects on (they must follow the jitter).
Settings quickSettings() {
    Settings s;
    s.samples = 8;
    s.bounceSamples = 4;
    s.shadowSteps = 8;
    return s;
}

TEST(Antialias, EveryPassFollowsTheJitteredGrid) {
    // Orthographic: moving every sample by j pixels is the same as moving the camera by j
    // pixel widths (x right, y down). A pass that ignored the jitter would gather from
    // neighbours a quarter pixel off and change many pixels.
    const Scene scene = makeSpheresScene(1500, 3);
    cl::Context& ctx = test::device();
    Renderer renderer(ctx, scene);
    renderer.setSettings(quickSettings());
    const int W = 96, H = 64;
    const FrameSize size = FrameSize::of(W, H);
    CameraSpec spec;
    spec.orthoHeight = 2.2 * scene.bounds().radius();
    const Camera base = makeCamera(scene, spec, W, H);
    const double pixel = 2.0 * base.orthoHalfHeight / H;
    const double jx = 0.25, jy = -0.375;
    Camera jittered = base;
    jittered.pixelJitterX = jx;
    jittered.pixelJitterY = jy;
    Camera moved = base;
    const glm::dvec3 shift = base.right * (jx * pixel) - base.up * (jy * pixel);
    moved.position += shift;
    moved.target += shift;
    const std::vector<std::string> aovs = {"depth", "visibility", "bounce", "shadow", "composite"};
    std::map<std::string, io::Image> a, b, c;
    renderer.render(jittered, size, aovs);
    for (const auto& n : aovs)
        a[n] = renderer.readAov(n);
    renderer.render(moved, size, aovs);
    for (const auto& n : aovs)
        b[n] = renderer.readAov(n);
    renderer.render(base, size, aovs);
    for (const auto& n : aovs)
        c[n] = renderer.readAov(n);
    for (const auto& n : aovs) {
        size_t same = 0, differ = 0, varied = 0, total = a[n].floats.size();
        for (size_t i = 0; i < total; ++i) {
            same += std::abs(a[n].floats[i] - b[n].floats[i]) > 1e-2f * (1.0f + std::abs(b[n].floats[i]));
            differ += std::abs(a[n].floats[i] - c[n].floats[i]) > 1e-2f * (1.0f + std::abs(c[n].floats[i]));
            varied += a[n].floats[i] != a[n].floats[0];
        }
        // Float rounding of the two camera encodings flips a few samples; a pass off the
        // grid would flip about as many as the unmoved frame differs by.
        EXPECT_LT(same, total / 50) << n;
        // (A buffer that is constant in this view, such as an unlit shadow, cannot show it.)
        if (varied > total / 20) {
            EXPECT_GT(differ, 5 * same + 10) << n << ": the jitter must change the frame";
        }
    }
}

// Exact filtered coverage of a disc (centre (cx, cy), radius r, in pixels, y down) at every
// pixel: ∫ f · 1[disc] / ∫ f over the Blackman–Harris support, by a fine midpoint rule.
std::vector<double> filteredCoverage(int W, int H, double cx, double cy, double r) {
    const int n = 240;
    std::vector<double> offset(n), weight(n);
    for (int i = 0; i < n; ++i) {
        offset[size_t(i)] = -1.5 + (i + 0.5) * 3.0 / n;
        weight[size_t(i)] = blackmanHarris(offset[size_t(i)], 3.0);
    }
    std::vector<double> out(size_t(W) * size_t(H));
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double covered = 0.0, total = 0.0;
            for (int k = 0; k < n; ++k) {
                const double py = y + 0.5 + offset[size_t(k)] - cy;
                for (int i = 0; i < n; ++i) {
                    const double px = x + 0.5 + offset[size_t(i)] - cx;
                    const double w = weight[size_t(i)] * weight[size_t(k)];
                    total += w;
                    if (px * px + py * py < r * r) covered += w;
                }
            }
            out[size_t(y) * size_t(W) + size_t(x)] = covered / total;
        }
    return out;
}

TEST(Antialias, RefinedCoverageOfASphereConvergesToItsFilteredAreaFraction) {
    const double radius = 10.0;
    const Scene scene = makeSphereScene(glm::dvec3(0.0), radius);
    cl::Context& ctx = test::device();
    Renderer renderer(ctx, scene);
    Settings s;
    s.mode = ShadingMode::Flat; // coverage alone; flat still refines (the grid moves)
    renderer.setSettings(s);
    const int W = 48, H = 40;
    const FrameSize size = FrameSize::of(W, H);
    CameraSpec spec;
    spec.orthoHeight = 30.0;
    const Camera cam = makeCamera(scene, spec, W, H);
    const double pxPerA = H / 30.0, cx = W / 2.0, cy = H / 2.0, r = radius * pxPerA;
    const std::vector<double> truth = filteredCoverage(W, H, cx, cy, r);

    ProgressiveOptions o;
    o.maxFrames = 64;
    o.tolerance = -1.0;
    FrameStats st;
    double firstMax = 0.0;
    do {
        st = renderer.refine(cam, size, {"display-linear"}, o);
        if (st.progress.frames == 1) {
            const io::Image one = renderer.readAov("display-linear");
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x)
                    firstMax = std::max(firstMax, std::abs(double(one.floats[(size_t(y) * W + x) * 4 + 3]) -
                                                           truth[size_t(y) * W + size_t(x)]));
        }
    } while (!st.progress.converged);
    ASSERT_EQ(st.progress.frames, 64);
    const io::Image img = renderer.readAov("display-linear");
    double maxErr = 0.0, sumSq = 0.0;
    int edge = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double t = truth[size_t(y) * W + size_t(x)];
            const double alpha = img.floats[(size_t(y) * W + x) * 4 + 3];
            if (t <= 0.0 || t >= 1.0) {
                EXPECT_EQ(alpha, t) << x << "," << y; // far inside or outside: exact
                continue;
            }
            ++edge;
            maxErr = std::max(maxErr, std::abs(alpha - t));
            sumSq += (alpha - t) * (alpha - t);
        }
    ASSERT_GT(edge, 100);
    // 64 Halton points: a few hundredths at worst; one frame (a single filtered grid) is off
    // by much more.
    EXPECT_LT(maxErr, 0.05);
    EXPECT_LT(std::sqrt(sumSq / edge), 0.01);
    EXPECT_GT(firstMax, 4 * maxErr);
}

TEST(Antialias, FrameZeroDrawsThePlainGridAndLaterFramesMoveIt) {
    const Scene scene = makeSpheresScene(800, 5);
    cl::Context& ctx = test::device();
    Renderer renderer(ctx, scene);
    renderer.setSettings(quickSettings());
    const FrameSize size = FrameSize::of(64, 48);
    const Camera cam = makeCamera(scene, CameraSpec{}, 64, 48);
    renderer.render(cam, size, {"depth", "visibility"});
    const io::Image plainDepth = renderer.readAov("depth"), plainVis = renderer.readAov("visibility");
    ProgressiveOptions o;
    o.maxFrames = 8;
    o.tolerance = -1.0;
    renderer.refine(cam, size, {"depth", "visibility"}, o);
    EXPECT_EQ(renderer.readAov("depth").floats, plainDepth.floats);
    EXPECT_EQ(renderer.readAov("visibility").floats, plainVis.floats); // the mean of one frame
    const FrameStats second = renderer.refine(cam, size, {"depth"}, o);
    EXPECT_NE(renderer.readAov("depth").floats, plainDepth.floats);
    // The G-buffer is drawn again for the moved grid, and the resolve runs.
    const auto ran = [&](const char* pass) {
        for (const PassTiming& p : second.passes)
            if (p.pass == pass) return true;
        return false;
    };
    EXPECT_TRUE(ran("gbuffer"));
    EXPECT_TRUE(ran("resolve"));
    EXPECT_FALSE(ran("accumulate-occlusion")); // the means are AOVs only: not requested here
    // A plain frame declares no resolve at all.
    const FrameStats plain = renderer.render(cam, size);
    for (const PassTiming& p : plain.passes)
        EXPECT_NE(p.pass, "resolve");
}

} // namespace
} // namespace semshade
