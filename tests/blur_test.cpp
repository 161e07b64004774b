// BilateralBlurPass against a double-precision reference of the same separable weights
// (kernels/shared/blur_types.h: the parameter struct the pass builds and the weight macro the
// kernel uses). A separable bilateral blur is not the 2-D bilateral filter, so the reference is
// the same two 1-D passes, horizontal then vertical, in double. Also: depth steps stay sharp,
// background and padding are untouched (even when they hold NaN), neighbourhoods whose weights
// all vanish return the centre, image borders, 16 and 1 lanes agree, launch bookkeeping.
#include "TestDevice.hpp"
#include "passes/BilateralBlurPass.hpp"
#include "support/SyntheticFrame.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <sstream>

namespace semshade {
namespace {

using test::HostFrame;
using test::Primitive;

/// The test device compiled for one lane per work-item (GPU-style code on PoCL).
cl::Context& scalarDevice() {
    return test::deviceWithLanes(1);
}

/// Device buffers of one synthetic frame.
struct Rig {
    cl::Context& ctx;
    HostFrame frame;
    GBuffer g;
    RegionBuffers r;
    Rig(cl::Context& c, HostFrame f) : ctx(c), frame(std::move(f)) { test::upload(ctx, frame, g, r); }
    FrameInputs inputs() const { return test::frameInputs(frame, g, r); }
};

/// One 1-D pass of the reference along x (axis 0) or y (axis 1), in double.
std::vector<double> referencePass(const HostFrame& f, const SemshadeBlurParams& P,
                                  const std::vector<double>& src, int planes, int axis) {
    const size_t plane = f.size.plane();
    std::vector<double> out(src);
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x) {
            const size_t c = size_t(y) * f.size.pitch + x;
            const double zc = f.depth[c];
            if (!(zc > 0)) continue; // background receives nothing
            const glm::dvec3 nc = f.normalAt(x, y);
            double sum = 1.0, acc[SEMSHADE_BLUR_MAX_PLANES] = {};
            for (int k = 0; k < planes; ++k)
                acc[k] = src[c + k * plane];
            for (int d = -P.radius; d <= P.radius; ++d) {
                const int qx = axis == 0 ? x + d : x, qy = axis == 1 ? y + d : y;
                if (d == 0 || qx < 0 || qy < 0 || qx >= f.size.width || qy >= f.size.height) continue;
                const size_t q = size_t(qy) * f.size.pitch + qx;
                const double zq = f.depth[q];
                if (!(zq > 0)) continue; // background contributes nothing
                const double cosN = glm::dot(nc, f.normalAt(qx, qy));
                if (P.normalPower != 0.0f && !(cosN > 0)) continue;
                const double dzRel = (zq - zc) / zc, d2 = double(d) * d;
                double w = std::exp2(SEMSHADE_BLUR_LOG2_WEIGHT(&P, d2, dzRel));
                if (P.normalPower != 0.0f) w *= std::pow(cosN, double(P.normalPower));
                if (!(w > SEMSHADE_BLUR_MIN_WEIGHT)) continue;
                sum += w;
                for (int k = 0; k < planes; ++k)
                    acc[k] += w * src[q + k * plane];
            }
            for (int k = 0; k < planes; ++k)
                out[c + k * plane] = acc[k] / sum;
        }
    return out;
}

std::vector<double> referenceBlur(const HostFrame& f, const SemshadeBlurParams& P,
                                  const std::vector<float>& src, int planes) {
    const std::vector<double> s(src.begin(), src.end());
    return referencePass(f, P, referencePass(f, P, s, planes, 0), planes, 1);
}

std::vector<float> runBlur(Rig& rig, const std::vector<float>& src, int planes, const BlurOptions& o,
                           const std::string& pass = "blur-test") {
    cl::Buffer in = rig.ctx.createBuffer(src.size() * 4), tmp, out;
    rig.ctx.write(in, src);
    BilateralBlurPass blur(rig.ctx);
    blur.run(pass, rig.inputs(), in, planes, o, tmp, out);
    return rig.ctx.read<float>(out, src.size());
}

/// Worst |a − b| over image pixels, naming the pixel; NaN anywhere counts as infinitely wrong.
struct Worst {
    double err = 0;
    int x = -1, y = -1, plane = -1;
    std::string str() const {
        std::ostringstream s;
        s << "worst error " << err << " at (" << x << ", " << y << ") plane " << plane;
        return s.str();
    }
};
template <typename A, typename B> Worst compare(const HostFrame& f, const A& a, const B& b, int planes) {
    Worst w;
    for (int k = 0; k < planes; ++k)
        for (int y = 0; y < f.size.height; ++y)
            for (int x = 0; x < f.size.width; ++x) {
                const size_t i = size_t(y) * f.size.pitch + x + k * f.size.plane();
                double e = std::abs(double(a[i]) - double(b[i]));
                if (!std::isfinite(double(a[i])) || !std::isfinite(double(b[i]))) e = INFINITY;
                if (e > w.err || w.x < 0) w = {e, x, y, k};
            }
    return w;
}

std::vector<float> randomField(const HostFrame& f, int planes, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> v(f.size.plane() * planes);
    for (float& x : v)
        x = u(rng);
    return v;
}

/// A tilted plane behind two spheres: smooth depth and normals, silhouettes, and background
/// in the corners (the plane leaves the view at the top).
HostFrame scene(int w, int h) {
    Primitive wall;
    wall.kind = Primitive::Plane;
    wall.centre = {0, 0, 80};
    wall.normal = glm::normalize(glm::dvec3(0.3, -0.6, -1.0));
    Primitive a, b;
    a.centre = {-8, -3, 55};
    a.radius = 9;
    b.centre = {9, 5, 60};
    b.radius = 6;
    HostFrame f = test::raycast(w, h, {wall, a, b});
    // Background where the wall is farther than 95 Å (a corner of the image).
    for (size_t i = 0; i < f.depth.size(); ++i)
        if (f.depth[i] > 95.0f) {
            f.depth[i] = 0;
            for (int c = 0; c < 3; ++c)
                f.normal[i + c * f.size.plane()] = f.position[i + c * f.size.plane()] = 0;
            f.instance[i] = SEMSHADE_BACKGROUND;
            f.flags[i] = 0;
        }
    return f;
}

struct Case {
    int planes, radius;
    float depthSigma, normalPower;
};
void PrintTo(const Case& c, std::ostream* os) {
    *os << c.planes << " planes, radius " << c.radius << ", σ_rel " << c.depthSigma << ", p "
        << c.normalPower;
}

class BlurReference : public ::testing::TestWithParam<Case> {};

TEST_P(BlurReference, MatchesSeparableDoubleReference) {
    const Case c = GetParam();
    Rig rig(test::device(), scene(83, 61));
    const std::vector<float> src = randomField(rig.frame, c.planes, 7u + c.radius);
    const BlurOptions o{c.radius, c.depthSigma, c.normalPower};
    const std::vector<float> got = runBlur(rig, src, c.planes, o);
    const std::vector<double> ref =
        referenceBlur(rig.frame, BilateralBlurPass::params(rig.inputs(), o), src, c.planes);
    const Worst w = compare(rig.frame, got, ref, c.planes);
    EXPECT_LT(w.err, 2e-5) << w.str();
}

INSTANTIATE_TEST_SUITE_P(Blur, BlurReference,
                         ::testing::Values(Case{1, 1, 0.02f, 8.0f}, Case{3, 4, 0.02f, 8.0f},
                                           Case{4, 4, 0.02f, 8.0f}, Case{4, 7, 0.05f, 2.5f},
                                           Case{1, 3, 1.0f, 0.0f}, Case{2, 12, 0.1f, 1.0f},
                                           Case{1, 32, 0.3f, 8.0f}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                             return "planes" + std::to_string(i.param.planes) + "_radius" +
                                    std::to_string(i.param.radius) + "_" + std::to_string(i.index);
                         });

/// A frame written directly: every pixel foreground, depth and normal from functions.
template <typename DepthFn, typename NormalFn>
HostFrame customFrame(int w, int h, DepthFn depth, NormalFn normal) {
    HostFrame f = test::raycast(w, h, {});
    const size_t plane = f.size.plane();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * f.size.pitch + x;
            const double z = depth(x, y);
            if (z <= 0) continue;
            const glm::dvec3 n = normal(x, y);
            f.depth[i] = float(z);
            for (int c = 0; c < 3; ++c)
                f.normal[i + c * plane] = float(n[c]);
            f.instance[i] = 0;
            f.flags[i] = 15;
        }
    return f;
}

const auto facing = [](int, int) { return glm::dvec3(0, 0, -1); };

TEST(Blur, DepthAndNormalStepsStaySharp) {
    // Left of x = 37 at 50 Å, right at 60 Å: a 20 % jump, e^-(0.2/0.02)² = e^-100 across it.
    // Second frame: one depth, but the right half's normals are orthogonal (weight 0 for p > 0).
    const auto step = [](int x, int) { return x < 37 ? 50.0 : 60.0; };
    const auto crease = [](int x, int) { return x < 37 ? glm::dvec3(0, 0, -1) : glm::dvec3(1, 0, 0); };
    const std::vector<HostFrame> frames{customFrame(77, 40, step, facing),
                                        customFrame(
                                            77, 40, [](int, int) { return 50.0; }, crease)};
    for (const HostFrame& f : frames)
        for (cl::Context* ctx : {&test::device(), &scalarDevice()}) {
            Rig rig(*ctx, f);
            const size_t plane = f.size.plane();
            std::vector<float> src(plane * 2);
            for (int y = 0; y < 40; ++y)
                for (int x = 0; x < 77; ++x) {
                    const size_t i = size_t(y) * f.size.pitch + x;
                    src[i] = x < 37 ? 0.0f : 1.0f;
                    src[i + plane] = x < 37 ? 0.25f + 0.01f * (y % 3) : 0.75f;
                }
            const std::vector<float> got = runBlur(rig, src, 2, {6, 0.02f, 8.0f});
            for (int y = 0; y < 40; ++y)
                for (int x = 0; x < 77; ++x) {
                    const size_t i = size_t(y) * f.size.pitch + x;
                    // The left side stays exactly 0; the right side's weighted mean of equal
                    // values is that value up to rounding.
                    if (x < 37)
                        ASSERT_EQ(got[i], 0.0f) << "(" << x << ", " << y << ") lanes " << ctx->lanes();
                    else
                        ASSERT_NEAR(got[i], 1.0f, 1e-6)
                            << "(" << x << ", " << y << ") lanes " << ctx->lanes();
                    if (x >= 37)
                        ASSERT_NEAR(got[i + plane], 0.75f, 1e-6) << "(" << x << ", " << y << ")";
                    else
                        ASSERT_NEAR(got[i + plane], 0.26f, 0.0101f) << "(" << x << ", " << y << ")";
                }
        }
}

TEST(Blur, BackgroundAndPaddingUntouchedEvenWhenNaN) {
    Rig rig(test::device(), scene(70, 45));
    const HostFrame& f = rig.frame;
    std::vector<float> src = randomField(f, 3, 11);
    // Background and padding hold garbage; foreground must not see it and it must survive.
    for (int k = 0; k < 3; ++k)
        for (int y = 0; y < f.size.paddedHeight; ++y)
            for (int x = 0; x < f.size.pitch; ++x) {
                const size_t i = size_t(y) * f.size.pitch + x;
                const bool outside = x >= f.size.width || y >= f.size.height;
                if (outside || f.instance[i] == SEMSHADE_BACKGROUND)
                    src[i + k * f.size.plane()] =
                        (x + y) % 2 ? std::numeric_limits<float>::quiet_NaN() : 1e30f;
            }
    size_t background = 0;
    const std::vector<float> got = runBlur(rig, src, 3, {5, 0.05f, 4.0f});
    for (size_t i = 0; i < src.size(); ++i) {
        const size_t p = i % f.size.plane();
        const int x = int(p % f.size.pitch), y = int(p / f.size.pitch);
        const bool outside = x >= f.size.width || y >= f.size.height;
        if (outside || f.instance[p] == SEMSHADE_BACKGROUND) {
            ++background;
            ASSERT_EQ(std::memcmp(&got[i], &src[i], 4), 0) << "pixel (" << x << ", " << y << ") changed";
        } else {
            ASSERT_TRUE(std::isfinite(got[i]) && got[i] >= 0.0f && got[i] <= 1.0f)
                << "(" << x << ", " << y << ")";
        }
    }
    EXPECT_GT(background, size_t(0));
    const std::vector<double> ref =
        referenceBlur(f, BilateralBlurPass::params(rig.inputs(), {5, 0.05f, 4.0f}), src, 3);
    // compare() treats NaN as infinitely wrong, so compare foreground only.
    for (int k = 0; k < 3; ++k)
        for (int y = 0; y < f.size.height; ++y)
            for (int x = 0; x < f.size.width; ++x) {
                const size_t i = size_t(y) * f.size.pitch + x;
                if (f.instance[i] == SEMSHADE_BACKGROUND) continue;
                ASSERT_NEAR(got[i + k * f.size.plane()], ref[i + k * f.size.plane()], 2e-5)
                    << "(" << x << ", " << y << ")";
            }
}

TEST(Blur, VanishingWeightsReturnTheCentre) {
    // Depths growing 30 % per pixel along both axes: every neighbour of every pixel lies across
    // a jump of ≥ 30 % (weight e^-(0.3/0.02)² → 0). Isolated pixels farther apart than the
    // radius: no foreground neighbour at all. Tiny σ_rel with 1 %-per-pixel depths.
    const auto steep = [](int x, int y) { return 10.0 * std::pow(1.3, x + y); };
    const auto isolated = [](int x, int y) { return x % 10 == 3 && y % 10 == 3 ? 40.0 : 0.0; };
    const auto gentle = [](int x, int y) { return 50.0 * (1.0 + 0.01 * x) * (1.0 + 0.01 * y); };
    struct Variant {
        HostFrame f;
        BlurOptions o;
    };
    std::vector<Variant> variants;
    variants.push_back({customFrame(45, 29, steep, facing), {8, 0.02f, 8.0f}});
    variants.push_back({customFrame(45, 29, isolated, facing), {8, 1.0f, 0.0f}});
    variants.push_back({customFrame(45, 29, gentle, facing), {8, 1e-4f, 8.0f}});
    for (Variant& v : variants)
        for (cl::Context* ctx : {&test::device(), &scalarDevice()}) {
            Rig rig(*ctx, v.f);
            const std::vector<float> src = randomField(rig.frame, 4, 3);
            const std::vector<float> got = runBlur(rig, src, 4, v.o);
            const Worst w = compare(rig.frame, got, src, 4);
            EXPECT_LT(w.err, 1e-6) << w.str() << " lanes " << ctx->lanes();
        }
}

TEST(Blur, BordersAndTinyImages) {
    // Widths below one vector and below the radius: every work-item takes the border path.
    for (const auto& [w, h, radius] :
         std::vector<std::array<int, 3>>{{1, 1, 8}, {5, 3, 8}, {16, 16, 4}, {17, 2, 16}, {33, 9, 5}})
        for (cl::Context* ctx : {&test::device(), &scalarDevice()}) {
            Rig rig(*ctx, customFrame(
                              w, h, [](int x, int y) { return 40.0 + 0.3 * x + 0.2 * y; },
                              [](int x, int) { return glm::normalize(glm::dvec3(0.05 * x, 0, -1)); }));
            const std::vector<float> src = randomField(rig.frame, 1, 5);
            const BlurOptions o{radius, 0.05f, 4.0f};
            const std::vector<float> got = runBlur(rig, src, 1, o);
            const std::vector<double> ref =
                referenceBlur(rig.frame, BilateralBlurPass::params(rig.inputs(), o), src, 1);
            const Worst e = compare(rig.frame, got, ref, 1);
            EXPECT_LT(e.err, 2e-5) << w << "×" << h << " radius " << radius << " lanes " << ctx->lanes()
                                   << ": " << e.str();
        }
}

TEST(Blur, SixteenAndOneLanesAgree) {
    const HostFrame f = scene(131, 67);
    const std::vector<float> src = randomField(f, 4, 21);
    Rig wide(test::device(), f), narrow(scalarDevice(), f);
    ASSERT_EQ(wide.ctx.lanes(), 16);
    ASSERT_EQ(narrow.ctx.lanes(), 1);
    for (int radius : {1, 4, 9}) {
        const BlurOptions o{radius, 0.02f, 8.0f};
        const std::vector<float> a = runBlur(wide, src, 4, o), b = runBlur(narrow, src, 4, o);
        const Worst w = compare(f, a, b, 4);
        EXPECT_LT(w.err, 1e-6) << "radius " << radius << ": " << w.str();
    }
}

TEST(Blur, LaunchesUnderTheCallersPassNameAndRadiusZeroCopies) {
    cl::Context& ctx = test::device();
    Rig rig(ctx, scene(40, 30));
    const std::vector<float> src = randomField(rig.frame, 4, 1);
    ctx.finish();
    ctx.clearLaunches();
    runBlur(rig, src, 4, {3, 0.02f, 8.0f}, "blur-occlusion");
    ASSERT_EQ(ctx.launches().size(), 2u);
    EXPECT_EQ(ctx.launches()[0].pass, "blur-occlusion");
    EXPECT_EQ(ctx.launches()[0].kernel, "blur_horizontal");
    EXPECT_EQ(ctx.launches()[1].kernel, "blur_vertical");
    ctx.clearLaunches();
    const std::vector<float> same = runBlur(rig, src, 4, {0, 0.02f, 8.0f}, "blur-shadow");
    EXPECT_TRUE(ctx.launches().empty());
    EXPECT_EQ(same, src);
}

TEST(Blur, InPlaceMatchesOutOfPlace) {
    cl::Context& ctx = test::device();
    Rig rig(ctx, scene(50, 37));
    const std::vector<float> src = randomField(rig.frame, 3, 9);
    const BlurOptions o{4, 0.02f, 8.0f};
    const std::vector<float> expected = runBlur(rig, src, 3, o);
    cl::Buffer buf = ctx.createBuffer(src.size() * 4), tmp;
    ctx.write(buf, src);
    BilateralBlurPass(ctx).run("blur-test", rig.inputs(), buf, 3, o, tmp, buf);
    EXPECT_EQ(ctx.read<float>(buf, src.size()), expected);
}

TEST(Blur, RejectsBadArguments) {
    cl::Context& ctx = test::device();
    Rig rig(ctx, scene(20, 20));
    cl::Buffer src = ctx.createBuffer(rig.frame.size.plane() * 4 * 4), tmp, dst;
    BilateralBlurPass blur(ctx);
    EXPECT_THROW(blur.run("b", rig.inputs(), src, 0, {}, tmp, dst), std::invalid_argument);
    EXPECT_THROW(blur.run("b", rig.inputs(), src, 5, {}, tmp, dst), std::invalid_argument);
    EXPECT_THROW(blur.run("b", rig.inputs(), src, 1, {-1}, tmp, dst), std::invalid_argument);
    EXPECT_THROW(blur.run("b", rig.inputs(), src, 1, {}, src, dst), std::invalid_argument);
    cl::Buffer small = ctx.createBuffer(16);
    EXPECT_THROW(blur.run("b", rig.inputs(), small, 1, {}, tmp, dst), std::invalid_argument);
}

} // namespace
} // namespace semshade
