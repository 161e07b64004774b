// The AOV table (Aovs.hpp) and the generic read-back of a graph resource into an io::Image.
#include "render/Aovs.hpp"

#include "io/Srgb.hpp"

#include <stdexcept>

namespace semshade {

const std::vector<AovSpec>& aovTable() {
    using D = AovSpec::Decode;
    static const std::vector<std::string> xyz = {"X", "Y", "Z"}, rgb = {"R", "G", "B"},
                                          rgbv = {"R", "G", "B", "visibility"};
    static const std::vector<AovSpec> table = {
        {"position", "position", nullptr, 0, 3, xyz},
        {"normal", "normal", nullptr, 0, 3, xyz},
        {"depth", "depth", nullptr, 0, 1, {"Z"}},
        {"id", "instance-id", "atom-id", 0, 1, {"instance", "atom"}},
        {"albedo", "albedo", nullptr, 0, 1, rgb, D::SrgbToLinear},
        {"region", "region", nullptr, 0, 1, {"region"}},
        {"region-next", "region-next", nullptr, 0, 1, {"region-next"}},
        {"occlusion", "occlusion", nullptr, 0, 4, rgbv},
        {"visibility", "occlusion", nullptr, 3, 1, {"Y"}},
        {"bounce", "bounce", nullptr, 0, 3, rgb},
        {"shadow", "shadow", nullptr, 0, 1, {"Y"}},
        {"occlusion-blurred", "occlusion-blurred", nullptr, 0, 4, rgbv},
        {"bounce-blurred", "bounce-blurred", nullptr, 0, 3, rgb},
        {"shadow-blurred", "shadow-blurred", nullptr, 0, 1, {"Y"}},
        {"composite", "composite", nullptr, 0, 3, rgb},
        {"final", "display", nullptr, 0, 1, rgb, D::SrgbCodes},
        {"display-linear", "display-linear", nullptr, 0, 4, {"R", "G", "B", "A"}},
    };
    return table;
}

const AovSpec* findAov(const std::string& name) {
    for (const AovSpec& a : aovTable())
        if (name == a.name) return &a;
    return nullptr;
}

const std::vector<std::string>& aovNameList() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const AovSpec& a : aovTable())
            n.push_back(a.name);
        return n;
    }();
    return names;
}

namespace {

// Planes [first, first + count) of a padded planar buffer, interleaved and unpadded.
template <typename T>
void unpad(const std::vector<T>& raw, const FrameSize& fs, int count, std::vector<T>& dst, int dstChannels,
           int dstOffset) {
    const size_t plane = fs.plane();
    dst.resize(size_t(fs.width) * size_t(fs.height) * size_t(dstChannels));
    for (int y = 0; y < fs.height; ++y)
        for (int x = 0; x < fs.width; ++x)
            for (int c = 0; c < count; ++c)
                dst[(size_t(y) * size_t(fs.width) + size_t(x)) * size_t(dstChannels) +
                    size_t(dstOffset + c)] =
                    raw[size_t(c) * plane + size_t(y) * size_t(fs.pitch) + size_t(x)];
}

const cl::Buffer& produced(const FrameGraph& graph, const AovSpec& aov, const char* resource,
                           ImageDesc& desc) {
    const cl::Buffer* b = graph.find(resource, &desc);
    if (!b)
        throw std::logic_error(std::string("buffer '") + aov.name +
                               "' was not rendered in the last frame (request it in render())");
    return *b;
}

} // namespace

io::Image readAov(cl::Context& ctx, const FrameGraph& graph, const AovSpec& aov) {
    ImageDesc desc;
    const cl::Buffer& buffer = produced(graph, aov, aov.resource, desc);
    const FrameSize& fs = graph.frame();
    const size_t plane = fs.plane();
    io::Image img;
    img.width = fs.width;
    img.height = fs.height;
    img.channels = aov.channels;
    const int channels = int(aov.channels.size());
    const size_t offset = size_t(aov.firstPlane) * plane * elementBytes(desc.element);
    if (desc.element == Element::Float) {
        std::vector<float> raw(plane * size_t(aov.planes));
        ctx.read(buffer, raw.data(), raw.size() * sizeof(float), offset);
        unpad(raw, fs, aov.planes, img.floats, channels, 0);
        return img;
    }
    std::vector<uint32_t> raw(plane * size_t(aov.planes));
    ctx.read(buffer, raw.data(), raw.size() * sizeof(uint32_t), offset);
    if (aov.decode == AovSpec::Decode::None) {
        img.isUint = true;
        unpad(raw, fs, aov.planes, img.uints, channels, 0);
        if (aov.secondResource) {
            const cl::Buffer& second = produced(graph, aov, aov.secondResource, desc);
            unpad(ctx.read<uint32_t>(second, plane), fs, 1, img.uints, channels, aov.planes);
        }
        return img;
    }
    // Packed 8-bit sRGB: albedo is returned linear, the display image as encoded values.
    std::vector<uint32_t> packed;
    unpad(raw, fs, 1, packed, 1, 0);
    img.floats.resize(img.pixelCount() * 3);
    for (size_t i = 0; i < img.pixelCount(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = float(packed[i] >> (8 * c) & 255u) / 255.0f;
            img.floats[i * 3 + size_t(c)] =
                aov.decode == AovSpec::Decode::SrgbToLinear ? io::srgbToLinear(v) : v;
        }
    return img;
}

} // namespace semshade
