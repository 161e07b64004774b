// Image outputs: formats and bit depths by extension (round trips through OIIO), metadata read
// back, supersampling's downsample, and transparent output with straight alpha that composites
// over white and black exactly as the opaque renders with those backgrounds (no fringe).
#include "TestDevice.hpp"
#include "io/Image.hpp"
#include "io/OutputSet.hpp"
#include "io/Resample.hpp"
#include "io/Srgb.hpp"
#include "scene/SceneSource.hpp"
#include "workspace/FrameOutput.hpp"

#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <unistd.h>

namespace semshade {
namespace {

namespace fs = std::filesystem;

struct TempDir {
    fs::path path = fs::temp_directory_path() / ("semshade-imaging-" + std::to_string(::getpid()));
    TempDir() { fs::create_directories(path); }
    ~TempDir() { fs::remove_all(path); }
};

io::Image ramp(int w, int h, int channels) {
    io::Image img;
    img.width = w;
    img.height = h;
    img.channels = channels == 4 ? std::vector<std::string>{"R", "G", "B", "A"}
                                 : std::vector<std::string>{"R", "G", "B"};
    img.floats.resize(img.pixelCount() * size_t(channels));
    for (size_t i = 0; i < img.floats.size(); ++i)
        img.floats[i] = float(i % 65536) / 65535.0f;
    return img;
}

TEST(Imaging, SixteenBitPngAndTiffRoundTripExactly) {
    TempDir dir;
    const io::Image img = ramp(256, 256, 3); // every 16-bit code once
    for (const char* name : {"r.png", "r.tif"}) {
        io::ImageWriteOptions o;
        o.bitDepth = 16;
        const fs::path p = dir.path / name;
        io::writeImage(p, img, o);
        auto in = OIIO::ImageInput::open(p.string());
        ASSERT_TRUE(in) << name;
        EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT16) << name;
        std::vector<uint16_t> words(img.floats.size());
        ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT16, words.data()));
        for (size_t i = 0; i < words.size(); ++i)
            ASSERT_EQ(words[i], uint16_t(std::lround(img.floats[i] * 65535.0))) << name << " sample " << i;
    }
}

TEST(Imaging, BitDepthsOfEachFormat) {
    TempDir dir;
    const io::Image img = ramp(16, 8, 3);
    const struct {
        const char* name;
        int bits;
        OIIO::TypeDesc type;
    } cases[] = {{"a.png", 0, OIIO::TypeDesc::UINT8},  {"a.tif", 8, OIIO::TypeDesc::UINT8},
                 {"b.tif", 32, OIIO::TypeDesc::FLOAT}, {"a.jpg", 0, OIIO::TypeDesc::UINT8},
                 {"a.exr", 16, OIIO::TypeDesc::HALF},  {"b.exr", 0, OIIO::TypeDesc::FLOAT},
                 {"a.webp", 0, OIIO::TypeDesc::UINT8}};
    for (const auto& c : cases) {
        io::ImageWriteOptions o;
        o.bitDepth = c.bits;
        io::writeImage(dir.path / c.name, img, o);
        auto in = OIIO::ImageInput::open((dir.path / c.name).string());
        ASSERT_TRUE(in) << c.name;
        EXPECT_EQ(in->spec().format, c.type) << c.name;
        EXPECT_EQ(in->spec().width, 16);
    }
    io::ImageWriteOptions bad;
    bad.bitDepth = 16;
    EXPECT_THROW(io::writeImage(dir.path / "x.jpg", img, bad), std::runtime_error);
    EXPECT_THROW(io::writeImage(dir.path / "x.bmp", img), std::runtime_error);
    EXPECT_FALSE(fs::exists(dir.path / "x.jpg"));
}

TEST(Imaging, MetadataIsReadBackFromPngTiffAndExr) {
    TempDir dir;
    io::ImageWriteOptions o;
    o.metadata = {
        {"Software", "semshade test"}, {"semshade:scene", "builtin:hiv"}, {"semshade:frames", "16"}};
    for (const char* name : {"m.png", "m.tif", "m.exr"}) {
        const fs::path p = dir.path / name;
        io::writeImage(p, ramp(8, 8, 3), o);
        auto in = OIIO::ImageInput::open(p.string());
        ASSERT_TRUE(in) << name;
        const OIIO::ImageSpec& spec = in->spec();
        EXPECT_EQ(spec.get_string_attribute("Software"), "semshade test") << name;
        // Every format keeps the description with all of it.
        const std::string d = spec.get_string_attribute("ImageDescription");
        EXPECT_NE(d.find("semshade:scene: builtin:hiv"), std::string::npos) << name << ": " << d;
        EXPECT_NE(d.find("semshade:frames: 16"), std::string::npos) << name;
        if (std::string(name) != "m.tif") { // TIFF has no free-form attributes
            EXPECT_EQ(spec.get_string_attribute("semshade:frames"), "16") << name;
        }
    }
}

TEST(Imaging, LayeredExrKeepsEveryBufferAsNamedChannelsInItsOwnType) {
    TempDir dir;
    io::Image depth;
    depth.width = 3;
    depth.height = 2;
    depth.channels = {"Z"};
    depth.floats = {1.5f, 2.5f, 3.5f, 4.5f, 5.5f, 6.5f};
    io::Image ids;
    ids.width = 3;
    ids.height = 2;
    ids.isUint = true;
    ids.channels = {"instance", "atom"};
    ids.uints = {0xffffffffu, 1u, 2u, 3u, 16777217u, 5u, 6u, 7u, 8u, 9u, 10u, 11u}; // not exact in float
    io::OutputSet set;
    const fs::path p = dir.path / "x.aovs.exr";
    io::writeLayeredExr(set, p, {{"depth", depth}, {"id", ids}});
    set.commit();
    auto in = OIIO::ImageInput::open(p.string());
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& spec = in->spec();
    ASSERT_EQ(spec.nchannels, 3);
    // OpenEXR stores the channels of a layer sorted by name: look them up by name.
    EXPECT_EQ(spec.channelnames[0], "depth.Z");
    const auto at = [&](const std::string& n) {
        return int(std::find(spec.channelnames.begin(), spec.channelnames.end(), n) -
                   spec.channelnames.begin());
    };
    ASSERT_LT(at("id.instance"), 3);
    ASSERT_LT(at("id.atom"), 3);
    ASSERT_EQ(spec.channelformats.size(), 3u);
    EXPECT_EQ(spec.channelformats[0], OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(spec.channelformats[size_t(at("id.instance"))], OIIO::TypeDesc::UINT32);
    std::vector<float> z(6);
    std::vector<uint32_t> id(12);
    ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, z.data()));
    ASSERT_TRUE(in->read_image(0, 0, 1, 3, OIIO::TypeDesc::UINT32, id.data()));
    EXPECT_EQ(z, depth.floats);
    for (size_t p = 0; p < 6; ++p) {
        EXPECT_EQ(id[p * 2 + size_t(at("id.instance") - 1)], ids.uints[p * 2]) << p;
        EXPECT_EQ(id[p * 2 + size_t(at("id.atom") - 1)], ids.uints[p * 2 + 1]) << p;
    }
    io::OutputSet bad;
    depth.width = 2;
    EXPECT_THROW(io::writeLayeredExr(bad, dir.path / "y.exr", {{"depth", depth}, {"id", ids}}),
                 std::runtime_error);
}

TEST(Imaging, DownsampleKeepsConstantsAndAveragesFineDetail) {
    io::Image img;
    img.width = 12;
    img.height = 12;
    img.channels = {"Y"};
    img.floats.assign(144, 0.25f);
    io::Image half = io::downsample(img, 2, io::SampleKind::Linear);
    ASSERT_EQ(half.width, 6);
    for (float v : half.floats)
        EXPECT_NEAR(v, 0.25f, 1e-6f);
    // A one-pixel checkerboard of 0 and 1 has mean 1/2: the filter removes it entirely at 2×.
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 12; ++x)
            img.floats[size_t(y * 12 + x)] = float((x + y) % 2);
    half = io::downsample(img, 2, io::SampleKind::Linear);
    for (int y = 1; y < 5; ++y)
        for (int x = 1; x < 5; ++x)
            EXPECT_NEAR(half.floats[size_t(y * 6 + x)], 0.5f, 1e-3f) << x << "," << y;
    // sRGB-encoded values average in linear light: codes 0 and 1 give encode(1/2), not 1/2.
    half = io::downsample(img, 2, io::SampleKind::SrgbEncoded);
    EXPECT_NEAR(half.floats[6 * 2 + 2], io::linearToSrgb(0.5f), 2e-3f);
    // Ids take the block's centre sample.
    io::Image ids;
    ids.width = 4;
    ids.height = 2;
    ids.isUint = true;
    ids.channels = {"id"};
    ids.uints = {1, 2, 3, 4, 5, 6, 7, 8};
    const io::Image one = io::downsample(ids, 2, io::SampleKind::Nearest);
    ASSERT_EQ(one.uints.size(), 2u);
    EXPECT_EQ(one.uints[0], 6u);
    EXPECT_EQ(one.uints[1], 8u);
    EXPECT_THROW(io::downsample(ids, 3, io::SampleKind::Nearest), std::invalid_argument);
}

// Renders builtin spheres to `path` through renderFrameToFiles (the CLI's and studio's path).
void renderTo(const Scene& scene, const Settings& s, const fs::path& path, int refine) {
    Renderer renderer(test::device(), scene);
    renderer.setSettings(s);
    FrameJob job;
    job.size = FrameSize::of(64, 48);
    job.camera = makeCamera(scene, CameraSpec{}, 64, 48);
    job.progressive.maxFrames = refine;
    job.progressive.tolerance = -1.0;
    job.files = framePlanForImage(path, {});
    renderFrameToFiles(renderer, job);
}

TEST(Imaging, TransparentEdgesCompositeLikeOpaqueRendersWithoutFringe) {
    TempDir dir;
    const Scene scene = makeSpheresScene(400, 9);
    Settings s;
    s.samples = 8;
    s.transparent = true;
    renderTo(scene, s, dir.path / "t.png", 8);
    s.transparent = false;
    s.backgroundColor = {1.0f, 1.0f, 1.0f};
    renderTo(scene, s, dir.path / "white.png", 8);
    s.backgroundColor = {0.0f, 0.0f, 0.0f};
    renderTo(scene, s, dir.path / "black.png", 8);
    const io::Image t = io::readImage(dir.path / "t.png", true);
    const io::Image white = io::readImage(dir.path / "white.png"),
                    black = io::readImage(dir.path / "black.png");
    ASSERT_EQ(t.channelCount(), 4);
    size_t partial = 0;
    double worst = 0.0;
    for (size_t i = 0; i < t.pixelCount(); ++i) {
        const double a = t.floats[i * 4 + 3];
        partial += a > 0.02 && a < 0.98;
        for (int c = 0; c < 3; ++c) {
            // Straight colour over a background, in linear light.
            const double fg = io::srgbToLinear(double(t.floats[i * 4 + size_t(c)]));
            const double overWhite = io::linearToSrgb(a * fg + (1.0 - a));
            const double overBlack = io::linearToSrgb(a * fg);
            worst = std::max({worst, std::abs(overWhite - white.floats[i * 3 + size_t(c)]),
                              std::abs(overBlack - black.floats[i * 3 + size_t(c)])});
        }
    }
    EXPECT_GT(partial, 50u); // antialiased edges are partly transparent
    // 8-bit rounding of colour and alpha (and of the straight colour where alpha is small):
    // a fringe (premultiplied colour stored as straight, or the background left in the
    // colour) would be off by a large fraction of the background.
    EXPECT_LT(worst, 6.0 / 255.0);
}

// Outlines lie on the outer side of a silhouette, on background pixels: a transparent image must
// keep them (alpha = the line's coverage there), single-frame and refined alike, so the image over
// white or black is the opaque render with that background, lines included.
TEST(Imaging, TransparentOutlinesOverTheBackgroundKeepTheirCoverage) {
    TempDir dir;
    const Scene scene = makeSpheresScene(400, 9);
    for (const int frames : {1, 8}) {
        Settings s;
        s.samples = 8;
        s.outlineEnabled = true;
        s.outlineBoundary.width = 2.0f;
        s.outlineBoundary.color = {0.0f, 0.0f, 0.0f};
        s.outlineBoundary.opacity = 1.0f;
        s.transparent = true;
        renderTo(scene, s, dir.path / "t.png", frames);
        s.transparent = false;
        s.backgroundColor = {1.0f, 1.0f, 1.0f};
        renderTo(scene, s, dir.path / "white.png", frames);
        s.backgroundColor = {0.0f, 0.0f, 0.0f};
        renderTo(scene, s, dir.path / "black.png", frames);
        const io::Image t = io::readImage(dir.path / "t.png", true);
        const io::Image white = io::readImage(dir.path / "white.png"),
                        black = io::readImage(dir.path / "black.png");
        ASSERT_EQ(t.channelCount(), 4);
        double worst = 0.0;
        for (size_t i = 0; i < t.pixelCount(); ++i) {
            const double a = t.floats[i * 4 + 3];
            for (int c = 0; c < 3; ++c) {
                const double fg = io::srgbToLinear(double(t.floats[i * 4 + size_t(c)]));
                worst = std::max(
                    {worst, std::abs(io::linearToSrgb(a * fg + (1.0 - a)) - white.floats[i * 3 + size_t(c)]),
                     std::abs(io::linearToSrgb(a * fg) - black.floats[i * 3 + size_t(c)])});
            }
        }
        EXPECT_LT(worst, 6.0 / 255.0) << frames << " frame(s)";
    }
}

TEST(Imaging, SupersampledStillIsFilteredAndHasTheOutputSize) {
    TempDir dir;
    const Scene scene = makeSpheresScene(400, 9);
    Renderer renderer(test::device(), scene);
    Settings s;
    s.samples = 8;
    renderer.setSettings(s);
    FrameJob job;
    job.size = FrameSize::of(40, 30);
    job.camera = makeCamera(scene, CameraSpec{}, 40, 30);
    job.supersample = 3;
    job.aovs = {"depth"};
    job.files = framePlanForImage(dir.path / "ss.png", {"depth"});
    const FrameJobResult r = renderFrameToFiles(renderer, job);
    EXPECT_EQ(r.stats.gbuffer.visibleInstances > 0, true);
    const io::Image img = io::readImage(dir.path / "ss.png");
    EXPECT_EQ(img.width, 40);
    EXPECT_EQ(img.height, 30);
    const io::Image depth = io::readImage(dir.path / "ss.depth.exr");
    EXPECT_EQ(depth.width, 40);
    EXPECT_EQ(renderer.pixelScale(), 1.0f); // restored for the next job
}

} // namespace
} // namespace semshade
