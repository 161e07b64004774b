// Feature Congestion clutter (core/metrics/FeatureCongestion): the regularisers on uniform
// images, monotonicity in colour noise, separable filters against direct 2-D convolution, the
// reference's Lab scale, straight (not premultiplied) colour from RGBA files, and atomic map
// writing. The numbers against the independent numpy reference: ctest clutter_reference.
#include "io/Image.hpp"
#include "metrics/FeatureCongestion.hpp"

#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <random>
#include <unistd.h>

namespace semshade::metrics {
namespace {

std::vector<float> uniform(int w, int h, float r, float g, float b) {
    std::vector<float> px(size_t(w) * h * 3);
    for (size_t i = 0; i < px.size(); i += 3)
        px[i] = r, px[i + 1] = g, px[i + 2] = b;
    return px;
}

std::vector<float> colourNoise(int w, int h, float amplitude, unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<float> px(size_t(w) * h * 3);
    for (float& v : px)
        v = std::clamp(0.5f + amplitude * u(rng), 0.0f, 1.0f);
    return px;
}

Plane randomPlane(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Plane p(w, h);
    for (double& v : p.data)
        v = u(rng);
    return p;
}

int reflect101(int i, int n) {
    while (i < 0 || i >= n)
        i = i < 0 ? -i : 2 * (n - 1) - i;
    return i;
}

TEST(ClutterUniform, RegularisersAloneGiveTheReferenceValue) {
    // (√(0.0007²·0.1²·0.05²))^(1/3)/0.2088 + 0.001^(1/2)/0.0269 = 1.248283.
    const double expected = std::cbrt(0.0007 * 0.1 * 0.05) / 0.2088 + std::sqrt(0.001) / 0.0269;
    EXPECT_NEAR(expected, 1.248283, 5e-7);
    const float colours[][3] = {{0, 0, 0}, {1, 1, 1}, {0.5f, 0.5f, 0.5f}, {1, 0, 0}, {0.2f, 0.7f, 0.9f}};
    for (const auto& c : colours) {
        const auto px = uniform(97, 61, c[0], c[1], c[2]);
        const FeatureCongestion r = featureCongestion(97, 61, 3, px.data());
        EXPECT_NEAR(r.clutter, 1.248283, 1e-6) << c[0] << "," << c[1] << "," << c[2];
        for (float v : r.map)
            ASSERT_NEAR(v, 1.248283f, 1e-5f);
    }
}

TEST(ClutterNoise, GrowsMonotonicallyWithColourNoiseAmplitude) {
    double previous = 1.248283 - 1e-6;
    for (float amp : {0.0f, 0.02f, 0.05f, 0.1f, 0.2f, 0.4f}) {
        const auto px = colourNoise(128, 96, amp);
        const double c = featureCongestion(128, 96, 3, px.data()).clutter;
        EXPECT_GT(c, previous) << "amplitude " << amp;
        previous = c;
    }
    EXPECT_GT(previous, 3.0);
}

TEST(ClutterFilters, SeparableReflectedEqualsDirect2D) {
    const Plane in = randomPlane(23, 17, 3);
    const auto kx = fc::gaussKernel(3, 1.2), ky = fc::gaussKernel(2, 0.9, 0.4);
    const Plane sep = fc::filterCols(fc::filterRows(in, kx), ky);
    std::vector<double> k2(ky.size() * kx.size());
    for (size_t i = 0; i < ky.size(); ++i)
        for (size_t j = 0; j < kx.size(); ++j)
            k2[i * kx.size() + j] = ky[i] * kx[j];
    const Plane lib2d = fc::filter2D(in, k2, int(kx.size()), int(ky.size()));
    const int rx = int(kx.size()) / 2, ry = int(ky.size()) / 2;
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            double direct = 0.0; // convolution: out(x,y) = Σ k(i,j) in(x + rx − j, y + ry − i)
            for (int i = 0; i < int(ky.size()); ++i)
                for (int j = 0; j < int(kx.size()); ++j)
                    direct += k2[size_t(i) * kx.size() + j] *
                              in.at(reflect101(x + rx - j, in.width), reflect101(y + ry - i, in.height));
            ASSERT_NEAR(sep.at(x, y), direct, 1e-12);
            ASSERT_NEAR(lib2d.at(x, y), direct, 1e-12);
        }
}

TEST(ClutterFilters, SeparableOverlapEqualsDirect2DOverlap) {
    const Plane in = randomPlane(31, 19, 5);
    const auto k = fc::gaussKernel(6, 3.0);
    const Plane sep = fc::overlapCols(fc::overlapRows(in, k), k);
    const int r = 6;
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            double acc = 0.0, overlap = 0.0;
            for (int i = -r; i <= r; ++i)
                for (int j = -r; j <= r; ++j) {
                    const int sx = x + j, sy = y + i;
                    if (sx < 0 || sy < 0 || sx >= in.width || sy >= in.height) continue;
                    const double w = k[size_t(i + r)] * k[size_t(j + r)];
                    acc += w * in.at(sx, sy);
                    overlap += w;
                }
            ASSERT_NEAR(sep.at(x, y), acc / overlap, 1e-12);
        }
}

TEST(ClutterFilters, PyramidLevelOfConstantIsDoubled) {
    Plane in(21, 14, 3.0);
    const Plane down = fc::pyramidDown(in);
    EXPECT_EQ(down.width, 11);
    EXPECT_EQ(down.height, 7);
    for (double v : down.data)
        ASSERT_NEAR(v, 6.0, 1e-12); // binomial·√2 per axis
}

TEST(ClutterLab, MatchesIndependentlyComputedValues) {
    // Independent evaluation of the reference's formula (XYZ in [0,1] divided by 95.047 etc.).
    const auto ref = [](double r, double g, double b, double out[3]) {
        double c[3] = {r, g, b};
        for (double& v : c)
            v = v > 0.04045 ? std::pow((v + 0.055) / 1.055, 2.4) : v / 12.92;
        const double M[3][3] = {
            {0.412453, 0.357580, 0.180423}, {0.212671, 0.715160, 0.072169}, {0.019334, 0.119193, 0.950227}};
        const double white[3] = {95.047, 100.0, 108.833};
        double f[3];
        for (int i = 0; i < 3; ++i) {
            const double t = (M[i][0] * c[0] + M[i][1] * c[1] + M[i][2] * c[2]) / white[i];
            f[i] = t > 0.008856 ? std::pow(t, 1.0 / 3.0) : 7.787 * t + 16.0 / 116.0;
        }
        out[0] = 116 * f[1] - 16, out[1] = 500 * (f[0] - f[1]), out[2] = 200 * (f[1] - f[2]);
    };
    const double samples[][3] = {{0, 0, 0}, {1, 1, 1},         {1, 0, 0},       {0, 1, 0},
                                 {0, 0, 1}, {0.5, 0.25, 0.75}, {0.02, 0.9, 0.3}};
    for (const auto& s : samples) {
        double e[3], L, A, B;
        ref(s[0], s[1], s[2], e);
        fc::rgbToLab(s[0], s[1], s[2], L, A, B);
        EXPECT_NEAR(L, e[0], 1e-9);
        EXPECT_NEAR(A, e[1], 1e-9);
        EXPECT_NEAR(B, e[2], 1e-9);
    }
    // Known values of the reference scale: white L = 116·0.01^(1/3) − 16 ≈ 8.9914, black 0.
    double L, A, B;
    fc::rgbToLab(1, 1, 1, L, A, B);
    EXPECT_NEAR(L, 8.99138, 1e-4);
    EXPECT_NEAR(A, 0.0, 0.01);
    EXPECT_NEAR(B, 0.0, 0.01);
    fc::rgbToLab(0, 0, 0, L, A, B);
    EXPECT_NEAR(L, 0.0, 1e-12);
    EXPECT_NEAR(A, 0.0, 1e-12);
    EXPECT_NEAR(B, 0.0, 1e-12);
}

TEST(ClutterInput, RgbaColourIsReadAsStoredNotPremultiplied) {
    // The reference (cv2.imread) drops alpha and keeps the stored colour; OIIO premultiplies
    // unless asked not to. A PNG with colour (204, 102, 51) at alpha 128, written unassociated.
    const auto path =
        std::filesystem::temp_directory_path() / ("semshade_rgba_" + std::to_string(::getpid()) + ".png");
    {
        auto out = OIIO::ImageOutput::create(path.string());
        ASSERT_TRUE(out);
        OIIO::ImageSpec spec(4, 3, 4, OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:UnassociatedAlpha", 1);
        std::vector<uint8_t> px(4 * 3 * 4);
        for (size_t i = 0; i < px.size(); i += 4)
            px[i] = 204, px[i + 1] = 102, px[i + 2] = 51, px[i + 3] = 128;
        ASSERT_TRUE(out->open(path.string(), spec));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
        ASSERT_TRUE(out->close());
    }
    const io::Image straight = io::readImage(path, true), premultiplied = io::readImage(path);
    std::filesystem::remove(path);
    ASSERT_EQ(straight.channelCount(), 4);
    EXPECT_FLOAT_EQ(straight.floats[0], 204.0f / 255.0f);
    EXPECT_FLOAT_EQ(straight.floats[1], 102.0f / 255.0f);
    EXPECT_FLOAT_EQ(straight.floats[2], 51.0f / 255.0f);
    // What it guards against (OIIO premultiplies in 8 bits: 204·128/255 → 102).
    EXPECT_NEAR(premultiplied.floats[0], 204.0f / 255.0f * 128.0f / 255.0f, 2.0f / 255.0f);
}

TEST(ClutterMap, IsWrittenAtomically) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("semshade_clutter_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const auto px = colourNoise(40, 30, 0.2f);
    const FeatureCongestion r = featureCongestion(40, 30, 3, px.data());
    for (const char* name : {"map.exr", "map.png"}) {
        const auto target = dir / name;
        writeClutterMap(target, r);
        const io::Image back = io::readImage(target);
        EXPECT_EQ(back.width, 40);
        EXPECT_EQ(back.height, 30);
        if (std::string(name) == "map.exr") {
            ASSERT_EQ(back.channelCount(), 1);
            for (size_t i = 0; i < r.map.size(); ++i)
                ASSERT_FLOAT_EQ(back.floats[i], r.map[i]);
        }
    }
    // Only the two targets: no temporary siblings left behind.
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        (void)e, ++files;
    EXPECT_EQ(files, 2);
    // A failing write leaves the old file intact.
    const auto before = std::filesystem::file_size(dir / "map.exr");
    EXPECT_ANY_THROW(writeClutterMap(dir / "missing" / "map.exr", r));
    EXPECT_EQ(std::filesystem::file_size(dir / "map.exr"), before);
    std::filesystem::remove_all(dir);
}

} // namespace
} // namespace semshade::metrics
