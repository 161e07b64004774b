// Progressive refinement (Renderer::refine): the accumulated buffers are the means of single
// frames rendered with frameIndex 0..N-1, their error against a high-sample render shrinks
// with N, the reported standard error is the one the single frames imply, and any change of
// settings or camera restarts the estimate. These are the effects' means with the pixel grid
// fixed (image.antialias off); the antialiased path is tests/antialias_test.cpp.
#include "TestDevice.hpp"
#include "render/Renderer.hpp"
#include "scene/SceneSource.hpp"
#include "shared/gbuffer_types.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <map>

namespace semshade {
namespace {

// Default settings but for a fixed pixel grid.
Settings effectsOnly() {
    Settings s;
    s.antialias = false;
    return s;
}

struct Fixture {
    Fixture() { renderer.setSettings(effectsOnly()); }
    Scene scene = makeSpheresScene(1500, 3);
    Renderer renderer{test::device(), scene};
    Camera camera = makeCamera(scene, CameraSpec{}, 96, 64);
    FrameSize size = FrameSize::of(96, 64);

    std::vector<float> read(const std::string& aov) { return renderer.readAov(aov).floats; }
    std::vector<bool> covered() {
        const io::Image id = renderer.readAov("id");
        std::vector<bool> c(id.pixelCount());
        for (size_t i = 0; i < c.size(); ++i)
            c[i] = id.uints[2 * i] != SEMSHADE_BACKGROUND;
        return c;
    }
};

ProgressiveOptions neverConverge() {
    ProgressiveOptions o;
    o.maxFrames = 1000;
    o.tolerance = -1.0;
    return o;
}

double rmsDifference(const std::vector<float>& a, const std::vector<double>& b,
                     const std::vector<bool>& mask) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < a.size(); ++i)
        if (mask[i]) {
            sum += (a[i] - b[i]) * (a[i] - b[i]);
            ++n;
        }
    return std::sqrt(sum / double(std::max<size_t>(n, 1)));
}

TEST(Progressive, AccumulatedBuffersAreTheMeansOfSingleFrames) {
    Fixture f;
    constexpr int N = 6;
    const std::vector<std::string> aovs = {"visibility", "shadow", "bounce", "id"};
    // Independent computation: N plain renders with frameIndex 0..N-1, averaged in double,
    // and the per-pixel sample variance across them.
    std::map<std::string, std::vector<double>> sum, sumSq;
    std::vector<std::vector<float>> visibility;
    for (int frame = 0; frame < N; ++frame) {
        f.renderer.render(f.camera, f.size, aovs, uint32_t(frame));
        for (const char* a : {"visibility", "shadow", "bounce"}) {
            const std::vector<float> v = f.read(a);
            sum[a].resize(v.size());
            sumSq[a].resize(v.size());
            for (size_t i = 0; i < v.size(); ++i) {
                sum[a][i] += v[i];
                sumSq[a][i] += double(v[i]) * v[i];
            }
            if (std::string(a) == "visibility") visibility.push_back(v);
        }
    }
    // The frames really differ (frameIndex reaches the kernels).
    const std::vector<bool> covered = f.covered();
    size_t differing = 0, coveredCount = 0;
    for (size_t i = 0; i < covered.size(); ++i) {
        coveredCount += covered[i];
        differing += covered[i] && visibility[0][i] != visibility[1][i];
    }
    EXPECT_GT(coveredCount, 100u);
    EXPECT_GT(differing, coveredCount / 10); // unoccluded pixels (V = 1) are equal in every frame

    FrameStats stats;
    for (int frame = 0; frame < N; ++frame)
        stats = f.renderer.refine(f.camera, f.size, aovs, neverConverge());
    EXPECT_EQ(stats.progress.frames, N);
    EXPECT_FALSE(stats.progress.converged);
    for (const char* a : {"visibility", "shadow", "bounce"}) {
        const std::vector<float> acc = f.read(a);
        ASSERT_EQ(acc.size(), sum[a].size()) << a;
        double worst = 0.0;
        for (size_t i = 0; i < acc.size(); ++i)
            worst = std::max(worst, std::abs(acc[i] - sum[a][i] / N));
        EXPECT_LT(worst, 2e-5) << a; // float running mean vs double mean
    }
    // The reported error: RMS over covered pixels of the mean's standard error, the larger of
    // visibility and shadow.
    double expected = 0.0;
    for (const char* a : {"visibility", "shadow"}) {
        double s2 = 0.0;
        size_t n = 0;
        for (size_t i = 0; i < covered.size(); ++i) {
            if (!covered[i]) continue;
            const double mean = sum[a][i] / N;
            const double var = std::max(0.0, (sumSq[a][i] - N * mean * mean) / (N - 1));
            s2 += var / N;
            ++n;
        }
        expected = std::max(expected, std::sqrt(s2 / double(n)));
    }
    EXPECT_GT(expected, 1e-3); // a noisy view, or the comparison says nothing
    EXPECT_NEAR(stats.progress.standardError, expected, 0.02 * expected);
    EXPECT_GT(stats.progress.blurredError, 0.0);
    EXPECT_LT(stats.progress.blurredError, stats.progress.standardError);
}

TEST(Progressive, ErrorAgainstAHighSampleRenderShrinksWithFrames) {
    Fixture f;
    // Reference: 4 × 256 samples per radius at frame indices far from those accumulated.
    Settings ref = effectsOnly();
    ref.samples = 256;
    f.renderer.setSettings(ref);
    std::vector<double> reference;
    for (uint32_t frame = 1000; frame < 1004; ++frame) {
        f.renderer.render(f.camera, f.size, {"visibility", "id"}, frame);
        const std::vector<float> v = f.read("visibility");
        reference.resize(v.size());
        for (size_t i = 0; i < v.size(); ++i)
            reference[i] += v[i] / 4.0;
    }
    const std::vector<bool> covered = f.covered();

    f.renderer.setSettings(effectsOnly()); // 16 samples per frame
    std::vector<double> error;
    int frames = 0;
    for (int target : {1, 4, 16}) {
        while (frames < target) {
            f.renderer.refine(f.camera, f.size, {"visibility"}, neverConverge());
            ++frames;
        }
        error.push_back(rmsDifference(f.read("visibility"), reference, covered));
    }
    std::printf("visibility RMS error vs 4x256 samples after 1, 4, 16 frames: %.5f %.5f %.5f\n", error[0],
                error[1], error[2]);
    EXPECT_GT(error[0], 1e-3);
    EXPECT_LT(error[1], error[0]);
    EXPECT_LT(error[2], error[1]);
    EXPECT_LT(error[2], 0.6 * error[0]) << error[0] << " " << error[1] << " " << error[2];
}

TEST(Progressive, ChangesRestartAndConvergedViewsRenderNothing) {
    Fixture f;
    cl::Context& ctx = test::device();
    ProgressiveOptions o = neverConverge();
    for (int i = 0; i < 3; ++i)
        f.renderer.refine(f.camera, f.size, {}, o);
    // Frames after the first reuse the G-buffer: no G-buffer launch.
    EXPECT_EQ(f.renderer.refine(f.camera, f.size, {}, o).progress.frames, 4);
    bool gbufferRan = false;
    for (const auto& r : ctx.launches())
        gbufferRan |= r.pass == "gbuffer";
    EXPECT_FALSE(gbufferRan);
    // The same settings again, or ones that differ only in what renders no pixel (name,
    // description, camera bookmarks): the estimate continues.
    f.renderer.setSettings(effectsOnly());
    EXPECT_EQ(f.renderer.refine(f.camera, f.size, {}, o).progress.frames, 5);
    Settings named = effectsOnly();
    named.presetName = "renamed";
    named.bookmarks.push_back({"view", 100.0, {0.0f, 0.0f, -1.0f}, {0.0f, 1.0f, 0.0f}});
    f.renderer.setSettings(named);
    EXPECT_EQ(f.renderer.refine(f.camera, f.size, {}, o).progress.frames, 6);
    // A settings change restarts.
    Settings s = effectsOnly();
    s.shadowStrength = 0.5f;
    f.renderer.setSettings(s);
    FrameStats st = f.renderer.refine(f.camera, f.size, {}, o);
    EXPECT_EQ(st.progress.frames, 1);
    EXPECT_TRUE(st.progress.restarted);
    EXPECT_EQ(f.renderer.refine(f.camera, f.size, {}, o).progress.frames, 2);
    // A camera change restarts; so do a new size and a plain render() in between.
    Camera moved = f.camera;
    moved.position.x += 1.0;
    EXPECT_EQ(f.renderer.refine(moved, f.size, {}, o).progress.frames, 1);
    EXPECT_EQ(f.renderer.refine(moved, FrameSize::of(80, 64), {}, o).progress.frames, 1);
    f.renderer.refine(moved, FrameSize::of(80, 64), {}, o);
    f.renderer.render(moved, FrameSize::of(80, 64));
    EXPECT_EQ(f.renderer.refine(moved, FrameSize::of(80, 64), {}, o).progress.frames, 1);

    // maxFrames stops it; a converged view launches nothing more.
    o.maxFrames = 3;
    f.renderer.refine(f.camera, f.size, {}, o);
    f.renderer.refine(f.camera, f.size, {}, o);
    st = f.renderer.refine(f.camera, f.size, {}, o);
    EXPECT_EQ(st.progress.frames, 3);
    EXPECT_TRUE(st.progress.converged);
    ctx.clearLaunches();
    st = f.renderer.refine(f.camera, f.size, {"visibility"}, o);
    EXPECT_TRUE(ctx.launches().empty());
    EXPECT_EQ(st.progress.frames, 3);
    EXPECT_NO_THROW(f.read("visibility"));
}

TEST(Progressive, ConvergesAtTheToleranceAndAtOnceWithoutNoise) {
    Fixture f;
    ProgressiveOptions o;
    o.maxFrames = 200;
    o.minFrames = 2;
    o.tolerance = 0.004;
    FrameStats st;
    do
        st = f.renderer.refine(f.camera, f.size, {}, o);
    while (!st.progress.converged);
    EXPECT_LT(st.progress.frames, 200);
    EXPECT_GE(st.progress.frames, 2);
    EXPECT_LE(st.progress.blurredError, 0.004);
    EXPECT_GE(st.progress.blurredError, 0.0);
    // Blurs remove noise: the criterion is below the raw error (radius 4: 0.148, 3: 0.195 of it).
    EXPECT_LT(st.progress.blurredError, 0.2 * st.progress.standardError);

    // Flat shading has nothing that varies per frame: converged after one frame.
    Settings flat = effectsOnly();
    flat.mode = ShadingMode::Flat;
    f.renderer.setSettings(flat);
    st = f.renderer.refine(f.camera, f.size, {}, o);
    EXPECT_TRUE(st.progress.converged);
    EXPECT_EQ(st.progress.frames, 1);
}

} // namespace
} // namespace semshade
