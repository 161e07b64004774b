// Host images for output: tightly packed, interleaved channels, float or uint32 (ids), and
// writing them through OpenImageIO atomically (temporary file + rename).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace semshade::io {

class OutputSet;

struct Image {
    int width = 0, height = 0;
    std::vector<std::string> channels; ///< e.g. {"R","G","B"} or {"instance","atom"}
    std::vector<float> floats;         ///< used when !isUint
    std::vector<uint32_t> uints;       ///< used when isUint
    bool isUint = false;

    int channelCount() const { return static_cast<int>(channels.size()); }
    size_t pixelCount() const { return size_t(width) * size_t(height); }
};

/// True for the extensions semshade writes: .png (8-bit sRGB display image) and .exr (float).
bool isSupportedImagePath(const std::filesystem::path& path);

/// Writes an image: EXR keeps floats / uint32 as they are; PNG takes a float image in [0, 1]
/// (already display-encoded) and quantises to 8 bits. Atomic; throws naming the path.
void writeImage(const std::filesystem::path& path, const Image& image);
/// The same, staged in `outputs`: `path` is written when the set commits (OutputSet.hpp).
void writeImage(OutputSet& outputs, const std::filesystem::path& path, const Image& image);

/// Reads any image OIIO knows, as float channels (tests and tools). OIIO premultiplies colour
/// by alpha when it reads PNG/TIFF; `straightColour` asks for the colour as stored instead
/// (what image metrics such as Feature Congestion, which ignore alpha, must see).
Image readImage(const std::filesystem::path& path, bool straightColour = false);

} // namespace semshade::io
