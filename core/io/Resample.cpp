// Downsampling through OpenImageIO (Resample.hpp).
#include "io/Resample.hpp"

#include "io/Srgb.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <algorithm>
#include <stdexcept>

namespace semshade::io {

Image downsample(const Image& src, int factor, SampleKind kind) {
    if (factor < 1 || src.width % factor != 0 || src.height % factor != 0)
        throw std::invalid_argument("downsample: " + std::to_string(src.width) + "x" +
                                    std::to_string(src.height) + " is not a multiple of " +
                                    std::to_string(factor));
    if (factor == 1) return src;
    if (kind == SampleKind::Nearest || src.isUint)
        return resizeNearest(src, src.width / factor, src.height / factor);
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

Image resizeNearest(const Image& src, int width, int height) {
    Image out;
    out.width = width;
    out.height = height;
    out.channels = src.channels;
    out.isUint = src.isUint;
    const size_t nc = size_t(src.channelCount());
    if (src.isUint)
        out.uints.resize(out.pixelCount() * nc);
    else
        out.floats.resize(out.pixelCount() * nc);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            // The input pixel under the output pixel's centre (exact for a whole factor f:
            // x·f + f/2, the block's centre sample).
            const int sx = std::min(src.width - 1, int((x + 0.5) * src.width / out.width));
            const int sy = std::min(src.height - 1, int((y + 0.5) * src.height / out.height));
            const size_t from = (size_t(sy) * size_t(src.width) + size_t(sx)) * nc;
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

} // namespace semshade::io
