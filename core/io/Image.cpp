// Reading and writing host images through OpenImageIO (Image.hpp); writes are atomic.
#include "io/Image.hpp"

#include "io/InputFile.hpp"
#include "io/OutputSet.hpp"

#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

namespace semshade::io {

namespace {
std::string lowerExtension(const std::filesystem::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}
} // namespace

std::optional<ImageFormat> imageFormatOf(const std::filesystem::path& path) {
    const std::string e = lowerExtension(path);
    if (e == ".png") return ImageFormat::Png;
    if (e == ".tif" || e == ".tiff") return ImageFormat::Tiff;
    if (e == ".jpg" || e == ".jpeg") return ImageFormat::Jpeg;
    if (e == ".exr") return ImageFormat::Exr;
    if (e == ".webp") return ImageFormat::Webp;
    return std::nullopt;
}

bool isSupportedImagePath(const std::filesystem::path& path) {
    return imageFormatOf(path).has_value();
}

std::string supportedImageExtensionsText() {
    return ".png, .tif, .tiff, .jpg, .jpeg, .exr or .webp";
}

bool formatHasBitDepth(ImageFormat format, int bits) {
    if (bits == 0) return true;
    switch (format) {
    case ImageFormat::Png:
        return bits == 8 || bits == 16;
    case ImageFormat::Tiff:
        return bits == 8 || bits == 16 || bits == 32;
    case ImageFormat::Exr:
        return bits == 16 || bits == 32;
    case ImageFormat::Jpeg:
    case ImageFormat::Webp:
        return bits == 8;
    }
    return false;
}

std::string formatBitDepthsText(ImageFormat format) {
    switch (format) {
    case ImageFormat::Png:
        return "PNG stores 8 or 16 bits";
    case ImageFormat::Tiff:
        return "TIFF stores 8, 16 or 32 (float) bits";
    case ImageFormat::Exr:
        return "EXR stores 16 (half) or 32 (float) bits";
    case ImageFormat::Jpeg:
        return "JPEG stores 8 bits";
    case ImageFormat::Webp:
        return "WebP stores 8 bits";
    }
    return "";
}

bool isDisplayFormat(ImageFormat format) {
    return format != ImageFormat::Exr;
}

void writeImage(const std::filesystem::path& path, const Image& image, const ImageWriteOptions& options) {
    OutputSet one;
    writeImage(one, path, image, options);
    one.commit();
}

namespace {

void addMetadata(OIIO::ImageSpec& spec, const ImageWriteOptions& options) {
    std::string description;
    for (const auto& [key, value] : options.metadata) {
        spec.attribute(key, value);
        description += (description.empty() ? "" : "\n") + key + ": " + value;
    }
    if (!description.empty()) spec.attribute("ImageDescription", description);
}

// Display values in [0, 1] quantised to `bits` (8, 16) with round to nearest.
template <typename T> std::vector<T> quantise(const std::vector<float>& values, double maxCode) {
    std::vector<T> out(values.size());
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = T(std::lround(double(std::clamp(values[i], 0.0f, 1.0f)) * maxCode));
    return out;
}

void writeDisplay(OIIO::ImageOutput& out, const std::filesystem::path& temp, const Image& image,
                  ImageFormat format, const ImageWriteOptions& options, OIIO::ImageSpec spec) {
    const int bits = options.bitDepth == 0 ? 8 : options.bitDepth;
    if (image.channelCount() == 4) {
        spec.alpha_channel = 3;
        // Straight colour as given: without this OIIO takes the values as premultiplied and
        // divides them by alpha once more on the way to PNG or TIFF.
        spec.attribute("oiio:UnassociatedAlpha", 1);
    }
    spec.channelnames =
        image.channelCount() == 4 ? std::vector<std::string>{"R", "G", "B", "A"} : spec.channelnames;
    if (format == ImageFormat::Jpeg || format == ImageFormat::Webp) {
        const int q = options.quality == 0 ? 95 : options.quality;
        spec.attribute("Compression", (format == ImageFormat::Jpeg ? "jpeg:" : "webp:") + std::to_string(q));
    }
    bool ok = false;
    if (bits == 8) {
        // The 8-bit rounding the PNG output always had: lround(v · 255) of the float value.
        std::vector<uint8_t> bytes(image.floats.size());
        for (size_t i = 0; i < bytes.size(); ++i)
            bytes[i] = uint8_t(std::lround(std::clamp(image.floats[i], 0.0f, 1.0f) * 255.0f));
        spec.set_format(OIIO::TypeDesc::UINT8);
        ok = out.open(temp.string(), spec) && out.write_image(OIIO::TypeDesc::UINT8, bytes.data());
    } else if (bits == 16) {
        const std::vector<uint16_t> words = quantise<uint16_t>(image.floats, 65535.0);
        spec.set_format(OIIO::TypeDesc::UINT16);
        ok = out.open(temp.string(), spec) && out.write_image(OIIO::TypeDesc::UINT16, words.data());
    } else {
        spec.set_format(OIIO::TypeDesc::FLOAT);
        ok = out.open(temp.string(), spec) && out.write_image(OIIO::TypeDesc::FLOAT, image.floats.data());
    }
    if (!ok) throw std::runtime_error(temp.string() + ": " + out.geterror());
}

} // namespace

void writeImage(OutputSet& outputs, const std::filesystem::path& path, const Image& image,
                const ImageWriteOptions& options) {
    const std::optional<ImageFormat> format = imageFormatOf(path);
    if (!format)
        throw std::runtime_error(path.string() + ": unsupported image type (use " +
                                 supportedImageExtensionsText() + ")");
    if (!formatHasBitDepth(*format, options.bitDepth))
        throw std::runtime_error(path.string() + ": " + std::to_string(options.bitDepth) +
                                 " bits: " + formatBitDepthsText(*format));
    const bool display = isDisplayFormat(*format);
    if (display && image.isUint) throw std::runtime_error(path.string() + ": id buffers need .exr");
    outputs.stage(path, [&](const std::filesystem::path& temp) {
        auto out = OIIO::ImageOutput::create(temp.string());
        if (!out) throw std::runtime_error(path.string() + ": " + OIIO::geterror());
        const int nc = image.channelCount();
        if (display) {
            OIIO::ImageSpec spec(image.width, image.height, nc, OIIO::TypeDesc::UINT8);
            addMetadata(spec, options);
            try {
                writeDisplay(*out, temp, image, *format, options, spec);
            } catch (const std::runtime_error& e) {
                throw std::runtime_error(path.string() + ": " + out->geterror());
            }
        } else {
            const OIIO::TypeDesc type = image.isUint             ? OIIO::TypeDesc::UINT32
                                        : options.bitDepth == 16 ? OIIO::TypeDesc::HALF
                                                                 : OIIO::TypeDesc::FLOAT;
            OIIO::ImageSpec spec(image.width, image.height, nc, type);
            spec.channelnames = image.channels;
            if (nc == 4 && image.channels[3] == "A") spec.alpha_channel = 3;
            spec.attribute("compression", "zip");
            addMetadata(spec, options);
            const OIIO::TypeDesc given = image.isUint ? OIIO::TypeDesc::UINT32 : OIIO::TypeDesc::FLOAT;
            const void* data = image.isUint ? static_cast<const void*>(image.uints.data())
                                            : static_cast<const void*>(image.floats.data());
            if (!out->open(temp.string(), spec) || !out->write_image(given, data))
                throw std::runtime_error(path.string() + ": " + out->geterror());
        }
        if (!out->close()) throw std::runtime_error(path.string() + ": " + out->geterror());
    });
}

void writeLayeredExr(OutputSet& outputs, const std::filesystem::path& path,
                     const std::vector<std::pair<std::string, Image>>& layers,
                     const ImageWriteOptions& options) {
    if (layers.empty()) throw std::runtime_error(path.string() + ": no layers");
    const int w = layers[0].second.width, h = layers[0].second.height;
    OIIO::ImageSpec spec(w, h, 0, OIIO::TypeDesc::FLOAT);
    size_t pixelBytes = 0;
    for (const auto& [name, img] : layers) {
        if (img.width != w || img.height != h)
            throw std::runtime_error(path.string() + ": layer " + name + " is not " + std::to_string(w) +
                                     "x" + std::to_string(h));
        for (const std::string& c : img.channels) {
            spec.channelnames.push_back(name + "." + c);
            spec.channelformats.push_back(img.isUint ? OIIO::TypeDesc::UINT32 : OIIO::TypeDesc::FLOAT);
            pixelBytes += 4;
        }
    }
    spec.nchannels = int(spec.channelnames.size());
    spec.attribute("compression", "zip");
    addMetadata(spec, options);
    // Native per-channel layout: each pixel's channels in order, 4 bytes each.
    std::vector<unsigned char> data(size_t(w) * size_t(h) * pixelBytes);
    size_t at = 0;
    for (size_t p = 0; p < size_t(w) * size_t(h); ++p)
        for (const auto& [name, img] : layers)
            for (size_t c = 0; c < img.channels.size(); ++c, at += 4) {
                const size_t k = p * img.channels.size() + c;
                std::memcpy(&data[at],
                            img.isUint ? static_cast<const void*>(&img.uints[k])
                                       : static_cast<const void*>(&img.floats[k]),
                            4);
            }
    outputs.stage(path, [&](const std::filesystem::path& temp) {
        auto out = OIIO::ImageOutput::create(temp.string());
        if (!out) throw std::runtime_error(path.string() + ": " + OIIO::geterror());
        if (!out->open(temp.string(), spec) || !out->write_image(OIIO::TypeDesc::UNKNOWN, data.data()) ||
            !out->close())
            throw std::runtime_error(path.string() + ": " + out->geterror());
    });
}

namespace {

// OIIO 2.4's PNG reader installs an error handler that returns to libpng instead of jumping out,
// so libpng goes on to its default handler, which prints "libpng error: ..." on stderr; the
// same text also reaches OIIO's own error message. While an image is decoded, stderr goes to
// /dev/null so a failure is the one line we throw. (Sanitizer reports of the fuzz build are
// written to log files instead, tests/fuzz/run.sh.)
class QuietStderr {
  public:
    QuietStderr() {
        std::fflush(stderr);
        saved_ = ::dup(STDERR_FILENO);
        const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
        if (saved_ >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
        if (null >= 0) ::close(null);
    }
    ~QuietStderr() {
        std::fflush(stderr);
        if (saved_ >= 0) {
            ::dup2(saved_, STDERR_FILENO);
            ::close(saved_);
        }
    }
    QuietStderr(const QuietStderr&) = delete;
    QuietStderr& operator=(const QuietStderr&) = delete;

  private:
    int saved_ = -1;
};

// OIIO's messages are several lines ("Read error: hit end of file\nPNG read error: IDAT: ...");
// ours are one, quoted at most ~200 characters.
std::string decoderMessage(const std::string& text) {
    std::string joined;
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        if (end > start) joined += (joined.empty() ? "" : "; ") + text.substr(start, end - start);
        start = end + 1;
    }
    return quoteForMessage(joined.empty() ? std::string("the decoder failed without a message") : joined,
                           200);
}

// OIIO 2.4's GIF reader decodes onto a canvas of the logical screen size while it opens the
// file, before a header size can be checked (an 851-byte GIF claiming 60395 x 60395 took 2 GB
// and 20 s in fuzz_image): read that size from the file's first 10 bytes and cap it first.
void checkGifScreen(const std::filesystem::path& path, const std::string& label, size_t maxPixels) {
    unsigned char head[10] = {};
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return; // OIIO reports why it cannot open it
    const size_t got = std::fread(head, 1, sizeof head, f);
    std::fclose(f);
    if (got < sizeof head || std::memcmp(head, "GIF", 3) != 0) return;
    const uint64_t w = head[6] | (head[7] << 8), h = head[8] | (head[9] << 8);
    if (w * h > maxPixels)
        throw std::invalid_argument(label + ": a GIF screen of " + std::to_string(w) + "x" +
                                    std::to_string(h) + " pixels, more than the limit of " +
                                    std::to_string(maxPixels) + " pixels");
}

} // namespace

Image readImage(const std::filesystem::path& path, bool straightColour, size_t maxPixels) {
    const std::string label = "image " + quoteForMessage(path.string(), 200);
    checkInputFile(path, "image", kMaxImageFileBytes);
    checkGifScreen(path, label, maxPixels);
    OIIO::ImageSpec config;
    if (straightColour) config.attribute("oiio:UnassociatedAlpha", 1);
    const QuietStderr quiet;
    auto in = OIIO::ImageInput::open(path.string(), &config);
    if (!in) throw std::invalid_argument(label + ": " + decoderMessage(OIIO::geterror()));
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw std::invalid_argument(label + ": empty image (" + std::to_string(spec.width) + "x" +
                                    std::to_string(spec.height) + ", " + std::to_string(spec.nchannels) +
                                    " channels)");
    // The header's size is what the file claims, not what it holds: refuse before allocating.
    const uint64_t pixels = uint64_t(spec.width) * uint64_t(spec.height);
    if (pixels > maxPixels)
        throw std::invalid_argument(label + ": " + std::to_string(spec.width) + "x" +
                                    std::to_string(spec.height) + " pixels, more than the limit of " +
                                    std::to_string(maxPixels) + " pixels");
    if (spec.nchannels > kMaxImageChannels)
        throw std::invalid_argument(label + ": " + std::to_string(spec.nchannels) +
                                    " channels, more than the limit of " + std::to_string(kMaxImageChannels));
    // Many channels at the full size would still be tens of GB (a tiny EXR can claim them).
    if (pixels * uint64_t(spec.nchannels) > uint64_t(maxPixels) * 4)
        throw std::invalid_argument(label + ": " + std::to_string(spec.width) + "x" +
                                    std::to_string(spec.height) + " pixels of " +
                                    std::to_string(spec.nchannels) + " channels, more than the limit of " +
                                    std::to_string(maxPixels) + " pixels of 4 channels");
    if (spec.deep) throw std::invalid_argument(label + ": deep images are not supported");
    Image img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels.resize(size_t(spec.nchannels));
    for (int c = 0; c < spec.nchannels; ++c)
        img.channels[size_t(c)] = spec.channel_name(c);
    const size_t samples = size_t(pixels) * size_t(spec.nchannels);
    bool ok = false;
    if (spec.format == OIIO::TypeDesc::UINT32) {
        img.isUint = true;
        img.uints.resize(samples);
        ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT32, img.uints.data());
    } else if (spec.channelformats.empty() && spec.format != OIIO::TypeDesc::FLOAT) {
        // Read in the file's own format and convert here: OIIO 2.4's read_image allocates a 64 MB
        // conversion buffer per call however small the image (a 16x12 PNG under ASan: 250 ms).
        img.floats.resize(samples);
        std::vector<unsigned char> native(samples * spec.format.size());
        ok = in->read_image(0, 0, 0, spec.nchannels, spec.format, native.data());
        for (size_t at = 0; ok && at < samples; at += size_t(1) << 24) { // convert takes an int count
            const size_t n = std::min(samples - at, size_t(1) << 24);
            ok = OIIO::convert_pixel_values(spec.format, native.data() + at * spec.format.size(),
                                            OIIO::TypeDesc::FLOAT, img.floats.data() + at, int(n));
        }
    } else {
        img.floats.resize(samples);
        ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.floats.data());
    }
    // A decoder may return success and leave its complaint pending (libjpeg's "Premature end of
    // JPEG file" fills the rest with grey): that image is not what the file was meant to hold.
    if (!ok || in->has_error()) throw std::invalid_argument(label + ": " + decoderMessage(in->geterror()));
    if (!in->close() || in->has_error())
        throw std::invalid_argument(label + ": " + decoderMessage(in->geterror()));
    return img;
}

std::string firstNonFinite(const Image& image) {
    if (image.isUint) return "";
    const size_t nc = size_t(std::max(image.channelCount(), 1));
    for (size_t i = 0; i < image.floats.size(); ++i) {
        const float v = image.floats[i];
        if (std::isfinite(v)) continue;
        const size_t pixel = i / nc, c = i % nc;
        const std::string channel = c < image.channels.size() && !image.channels[c].empty()
                                        ? quoteForMessage(image.channels[c], 20)
                                        : std::to_string(c);
        return "pixel (" + std::to_string(pixel % size_t(image.width)) + ", " +
               std::to_string(pixel / size_t(image.width)) + ") channel " + channel + " is " +
               (std::isnan(v) ? "nan"
                : v > 0       ? "inf"
                              : "-inf");
    }
    return "";
}

} // namespace semshade::io
