// Downsampling through OpenImageIO (Resample.hpp).
#include "io/Resample.hpp"

#include "io/Srgb.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <algorithm>
#include <stdexcept>

namespace semshade::io {
namespace {

Image nearest(const Image& src, int factor) {
    Image out;
    out.width = src.width / factor;
    out.height = src.height / factor;
    out.channels = src.channels;
    out.isUint = src.isUint;
    const size_t nc = size_t(src.channelCount());
    if (src.isUint)
        out.uints.resize(out.pixelCount() * nc);
    else
        out.floats.resize(out.pixelCount() * nc);
    const int centre = factor / 2;
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const size_t from =
                (size_t(y * factor + centre) * size_t(src.width) + size_t(x * factor + centre)) * nc;
            const size_t to = (size_t(y) * size_t(out.width) + size_t(x)) * nc;
            for (size_t c = 0; c < nc; ++c) {
                if (src.isUint)
                    out.uints[to + c] = src.uints[from + c];
                else
                    out.floats[to + c] = src.floats[from + c];
            }
        }
    return out;
}

} // namespace

Image downsample(const Image& src, int factor, SampleKind kind) {
    if (factor < 1 || src.width % factor != 0 || src.height % factor != 0)
        throw std::invalid_argument("downsample: " + std::to_string(src.width) + "x" +
                                    std::to_string(src.height) + " is not a multiple of " +
                                    std::to_string(factor));
    if (factor == 1) return src;
    if (kind == SampleKind::Nearest || src.isUint) return nearest(src, factor);
    const int nc = src.channelCount();
    std::vector<float> values = src.floats;
    if (kind == SampleKind::SrgbEncoded)
        for (float& v : values)
            v = srgbToLinear(v);
    const OIIO::ImageSpec inSpec(src.width, src.height, nc, OIIO::TypeDesc::FLOAT);
    const OIIO::ImageBuf in(inSpec, values.data());
    OIIO::ImageBuf out(OIIO::ImageSpec(src.width / factor, src.height / factor, nc, OIIO::TypeDesc::FLOAT));
    if (!OIIO::ImageBufAlgo::resize(out, in, "blackman-harris", kDownsampleFilterWidth))
        throw std::runtime_error("downsample: " + out.geterror());
    Image result;
    result.width = src.width / factor;
    result.height = src.height / factor;
    result.channels = src.channels;
    result.floats.resize(result.pixelCount() * size_t(nc));
    if (!out.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, result.floats.data()))
        throw std::runtime_error("downsample: " + out.geterror());
    if (kind == SampleKind::SrgbEncoded)
        for (float& v : result.floats)
            v = linearToSrgb(std::clamp(v, 0.0f, 1.0f));
    return result;
}

} // namespace semshade::io
