// Host images for output: tightly packed, interleaved channels, float or uint32 (ids), and
// writing them through OpenImageIO atomically (temporary file + rename). Reading what a user
// hands us goes through the limits of io/InputFile first (regular files only, size cap), then
// caps the pixel count the header claims, and treats a decoder that complained as a failure.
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

/// Limits of readImage: the file (1 GiB) and the decoded image (8192 x 8192 pixels, the
/// largest render; at most kMaxImageChannels channels, and at most 4 x the pixel limit samples,
/// so 1 GiB of floats), checked before anything is allocated.
constexpr uint64_t kMaxImageFileBytes = uint64_t(1) << 30;
constexpr size_t kMaxImagePixels = size_t(8192) * 8192;
constexpr int kMaxImageChannels = 64;

/// Reads any image OIIO knows, as float channels (or uint32 for id buffers). OIIO premultiplies
/// colour by alpha when it reads PNG/TIFF; `straightColour` asks for the colour as stored
/// instead (what image metrics such as Feature Congestion, which ignore alpha, must see).
/// Throws std::invalid_argument("image <path>: ...", one line): not a regular file or too
/// large (io::checkInputFile, before the decoder opens it), more than `maxPixels` pixels, or
/// the decoder failed or reported an error (a truncated JPEG decodes "successfully" with a
/// pending "Premature end of JPEG file").
Image readImage(const std::filesystem::path& path, bool straightColour = false,
                size_t maxPixels = kMaxImagePixels);

/// "pixel (x, y) channel C is nan" for the first NaN or infinite float sample in row-major
/// order, or "" when every sample is finite (or the image holds uint32 ids).
std::string firstNonFinite(const Image& image);

} // namespace semshade::io
