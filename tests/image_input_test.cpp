// Images as `semshade clutter` reads them (io::readImage, metrics::readClutterImage): the limits
// and refusals of README "Bad input and fuzzing", each against a file built here whose defect
// is known exactly (where the NaN is, how many bytes were cut, what the header claims).
#include "io/Image.hpp"
#include "metrics/FeatureCongestion.hpp"
#include "scene/SceneSource.hpp"

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <limits>
#include <random>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

namespace semshade {
namespace {

namespace fs = std::filesystem;

class ImageInput : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("semshade_image_input_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // Writes `nc` float channels (or 8-bit when `type` says so) through OIIO, as other tools would.
    fs::path write(const std::string& name, int w, int h, int nc, const std::vector<float>& px,
                   OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT) {
        const fs::path p = dir_ / name;
        auto out = OIIO::ImageOutput::create(p.string());
        EXPECT_TRUE(out);
        OIIO::ImageSpec spec(w, h, nc, type);
        EXPECT_TRUE(out->open(p.string(), spec));
        EXPECT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
        EXPECT_TRUE(out->close());
        return p;
    }
    static std::vector<float> noise(int w, int h, int nc) {
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        std::vector<float> px(size_t(w) * h * nc);
        for (float& v : px)
            v = u(rng);
        return px;
    }
    static std::string bytesOf(const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    }
    static void put(const fs::path& p, const std::string& bytes) {
        std::ofstream(p, std::ios::binary | std::ios::trunc)
            .write(bytes.data(), std::streamsize(bytes.size()));
    }
    template <typename F> static std::string errorOf(F&& f) {
        try {
            f();
        } catch (const std::invalid_argument& e) {
            return e.what();
        }
        return "(no error)";
    }
    fs::path dir_;
};

TEST_F(ImageInput, NanSampleIsRefusedNamingTheFirstBadPixel) {
    std::vector<float> px(5 * 4 * 3, 0.5f);
    px[(2 * 5 + 3) * 3 + 1] = std::numeric_limits<float>::quiet_NaN(); // (3, 2), G
    px[(3 * 5 + 4) * 3 + 0] = std::numeric_limits<float>::infinity();  // later in row order
    const fs::path p = write("nan.exr", 5, 4, 3, px);
    const std::string m = errorOf([&] { metrics::readClutterImage(p); });
    EXPECT_NE(m.find(p.string() + ": pixel (3, 2) channel G is nan"), std::string::npos) << m;
    // Without the NaN the first bad sample is the infinity.
    px[(2 * 5 + 3) * 3 + 1] = 0.5f;
    const fs::path q = write("inf.exr", 5, 4, 3, px);
    EXPECT_NE(errorOf([&] { metrics::readClutterImage(q); }).find("pixel (4, 3) channel R is inf"),
              std::string::npos);
    // The generic reader keeps such values (depth buffers hold infinities); only clutter refuses.
    EXPECT_TRUE(std::isinf(io::readImage(q).floats[(3 * 5 + 4) * 3]));
}

TEST_F(ImageInput, TruncatedJpegIsAnErrorNotAGreyImage) {
    const fs::path whole = write("whole.jpg", 96, 64, 3, noise(96, 64, 3), OIIO::TypeDesc::UINT8);
    const std::string bytes = bytesOf(whole);
    ASSERT_GT(bytes.size(), 3000u);
    EXPECT_NO_THROW(metrics::readClutterImage(whole));
    const fs::path cut = dir_ / "cut.jpg";
    put(cut, bytes.substr(0, bytes.size() / 3));
    const std::string m = errorOf([&] { metrics::readClutterImage(cut); });
    EXPECT_NE(m.find("image " + cut.string() + ": "), std::string::npos) << m;
    EXPECT_NE(m.find("Premature end of JPEG file"), std::string::npos) << m;
}

TEST_F(ImageInput, TruncatedPngIsOneLineAndLibpngPrintsNothing) {
    const fs::path whole = write("whole.png", 64, 64, 3, noise(64, 64, 3), OIIO::TypeDesc::UINT8);
    const fs::path cut = dir_ / "cut.png";
    put(cut, bytesOf(whole).substr(0, 400));
    ::testing::internal::CaptureStderr();
    const std::string m = errorOf([&] { io::readImage(cut); });
    const std::string printed = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(printed, "");
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_NE(m.find("image " + cut.string() + ": "), std::string::npos) << m;
    EXPECT_NE(m.find("PNG read error"), std::string::npos) << m;
}

TEST_F(ImageInput, HeaderSizeIsCappedBeforeAllocating) {
    const fs::path small = write("small.png", 4, 3, 3, noise(4, 3, 3), OIIO::TypeDesc::UINT8);
    // The pixel cap is inclusive: 12 pixels pass a cap of 12 and fail one of 11.
    EXPECT_EQ(io::readImage(small, false, 12).pixelCount(), 12u);
    EXPECT_NE(errorOf([&] {
                  io::readImage(small, false, 11);
              }).find("4x3 pixels, more than the limit of 11 pixels"),
              std::string::npos);
    // Channels count too: 3x2 pixels of 9 channels are 54 samples, over 4 x 6.
    const fs::path wide = write("wide.exr", 3, 2, 9, std::vector<float>(3 * 2 * 9, 0.5f));
    EXPECT_EQ(io::readImage(wide, false, 14).channelCount(), 9); // 54 <= 4 x 14
    EXPECT_NE(errorOf([&] {
                  io::readImage(wide, false, 13);
              }).find("3x2 pixels of 9 channels, more than the limit"),
              std::string::npos);
    // IHDR claims 100000 x 100000 (10^10 pixels, 120 GB as float RGB); its CRC recomputed.
    std::string bytes = bytesOf(small);
    ASSERT_EQ(bytes.substr(12, 4), "IHDR");
    const auto be32 = [&](size_t at, uint32_t v) {
        for (int i = 0; i < 4; ++i)
            bytes[at + size_t(i)] = char((v >> (24 - 8 * i)) & 0xff);
    };
    be32(16, 100000);
    be32(20, 100000);
    be32(29, uint32_t(crc32(0, reinterpret_cast<const Bytef*>(bytes.data() + 12), 17)));
    // A GIF's logical screen is checked before OIIO opens it (its reader allocates it then).
    const fs::path gif = dir_ / "huge.gif";
    put(gif, std::string("GIF89a\x60\xea\x60\xea\x80\0\0\0\0\0\xff\xff\xff;", 19));
    EXPECT_NE(errorOf([&] { io::readImage(gif); }).find("a GIF screen of 60000x60000 pixels"),
              std::string::npos);
    const fs::path huge = dir_ / "huge.png";
    put(huge, bytes);
    EXPECT_NE(errorOf([&] {
                  io::readImage(huge);
              }).find(huge.string() + ": 100000x100000 pixels, more than the limit of 67108864 pixels"),
              std::string::npos);
}

TEST_F(ImageInput, OnlyRegularFilesReachTheDecoder) {
    // Each would block or read forever if OIIO opened it; the checks of io/InputFile refuse first.
    const fs::path fifo = dir_ / "fifo.png", folder = dir_ / "folder.png", zero = dir_ / "zero.png";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    fs::create_directories(folder);
    fs::create_symlink("/dev/zero", zero);
    EXPECT_NE(errorOf([&] { io::readImage(fifo); }).find("fifo.png: is a FIFO, not a regular file"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { io::readImage(folder); }).find("folder.png: is a directory"), std::string::npos);
    EXPECT_NE(errorOf([&] { io::readImage(zero); }).find("zero.png: is a character device"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { io::readImage(dir_ / "missing.png"); }).find("missing.png: no such file"),
              std::string::npos);
}

TEST(SceneSpecInput, ResolvesWithoutBuildingOrReading) {
    // A structure spec is checked, not read: the file need not exist yet.
    const SceneRequest r = resolveSceneSpec("nowhere/1abc.pdb?model=2&assembly=1");
    EXPECT_EQ(r.kind, SceneRequest::Kind::Structure);
    EXPECT_EQ(r.structure.model, 2);
    EXPECT_EQ(r.structure.assembly, 1);
    EXPECT_EQ(resolveSceneSpec("builtin:spheres?atoms=50000000").atoms, 50'000'000);
    // Too large for an int is out of range, not "not a number".
    try {
        resolveSceneSpec("builtin:spheres?atoms=1000000000000");
        ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("atoms='1000000000000' is outside [1, 50000000]"),
                  std::string::npos)
            << e.what();
    }
}

} // namespace
} // namespace semshade
