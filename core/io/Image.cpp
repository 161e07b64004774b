// Reading and writing host images through OpenImageIO (Image.hpp); writes are atomic.
#include "io/Image.hpp"

#include "io/OutputSet.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semshade::io {

namespace {
std::string lowerExtension(const std::filesystem::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}
} // namespace

bool isSupportedImagePath(const std::filesystem::path& path) {
    const std::string e = lowerExtension(path);
    return e == ".png" || e == ".exr";
}

void writeImage(const std::filesystem::path& path, const Image& image) {
    OutputSet one;
    writeImage(one, path, image);
    one.commit();
}

void writeImage(OutputSet& outputs, const std::filesystem::path& path, const Image& image) {
    if (!isSupportedImagePath(path))
        throw std::runtime_error(path.string() + ": unsupported image type (use .png or .exr)");
    const bool png = lowerExtension(path) == ".png";
    if (png && image.isUint) throw std::runtime_error(path.string() + ": id buffers need .exr");
    outputs.stage(path, [&](const std::filesystem::path& temp) {
        auto out = OIIO::ImageOutput::create(temp.string());
        if (!out) throw std::runtime_error(path.string() + ": " + OIIO::geterror());
        const int nc = image.channelCount();
        if (png) {
            OIIO::ImageSpec spec(image.width, image.height, nc, OIIO::TypeDesc::UINT8);
            std::vector<uint8_t> bytes(image.floats.size());
            for (size_t i = 0; i < bytes.size(); ++i)
                bytes[i] = uint8_t(std::lround(std::clamp(image.floats[i], 0.0f, 1.0f) * 255.0f));
            if (!out->open(temp.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, bytes.data()))
                throw std::runtime_error(path.string() + ": " + out->geterror());
        } else {
            const OIIO::TypeDesc type = image.isUint ? OIIO::TypeDesc::UINT32 : OIIO::TypeDesc::FLOAT;
            OIIO::ImageSpec spec(image.width, image.height, nc, type);
            spec.channelnames = image.channels;
            spec.attribute("compression", "zip");
            const void* data = image.isUint ? static_cast<const void*>(image.uints.data())
                                            : static_cast<const void*>(image.floats.data());
            if (!out->open(temp.string(), spec) || !out->write_image(type, data))
                throw std::runtime_error(path.string() + ": " + out->geterror());
        }
        if (!out->close()) throw std::runtime_error(path.string() + ": " + out->geterror());
    });
}

Image readImage(const std::filesystem::path& path, bool straightColour) {
    OIIO::ImageSpec config;
    if (straightColour) config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path.string(), &config);
    if (!in) throw std::runtime_error(path.string() + ": " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    Image img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.channelnames;
    if (spec.format == OIIO::TypeDesc::UINT32) {
        img.isUint = true;
        img.uints.resize(size_t(spec.width) * spec.height * spec.nchannels);
        if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT32, img.uints.data()))
            throw std::runtime_error(path.string() + ": " + in->geterror());
    } else {
        img.floats.resize(size_t(spec.width) * spec.height * spec.nchannels);
        if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.floats.data()))
            throw std::runtime_error(path.string() + ": " + in->geterror());
    }
    return img;
}

} // namespace semshade::io
