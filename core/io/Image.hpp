// Host images for output: tightly packed, interleaved channels, float or uint32 (ids), and
// writing them through OpenImageIO atomically (temporary file + rename). Reading what a user
// hands us goes through the limits of io/InputFile first (regular files only, size cap), then
// caps the pixel count the header claims, and treats a decoder that complained as a failure.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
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

/// The file formats semshade writes, chosen by extension (case-insensitive).
enum class ImageFormat { Png, Tiff, Jpeg, Exr, Webp };
/// .png, .tif/.tiff, .jpg/.jpeg, .exr, .webp; nullopt for anything else.
std::optional<ImageFormat> imageFormatOf(const std::filesystem::path& path);
/// True for the extensions semshade writes (imageFormatOf has a value).
bool isSupportedImagePath(const std::filesystem::path& path);
/// "the extension must be one of .png, ..." for the usage messages.
std::string supportedImageExtensionsText();
/// Bits per channel a format stores: PNG 8, 16; TIFF 8, 16, 32 (float); JPEG and WebP 8;
/// EXR 16 (half), 32 (float). 0 is every format's default (8; EXR 32).
bool formatHasBitDepth(ImageFormat format, int bits);
/// "PNG: 8, 16" etc. for the usage message of a refused --bit-depth.
std::string formatBitDepthsText(ImageFormat format);
/// Whether the format is for display images (quantised, encoded values) rather than floats.
bool isDisplayFormat(ImageFormat format);

/// How an image is written besides its pixels.
struct ImageWriteOptions {
    int bitDepth = 0; ///< 0: the format's default; else one formatHasBitDepth accepts
    int quality = 0;  ///< JPEG and WebP, 1..100; 0: 95
    /// Written as string attributes (PNG text chunks, EXR and TIFF attributes), each also
    /// collected as "key: value" lines into ImageDescription, which every format keeps.
    std::vector<std::pair<std::string, std::string>> metadata;
};

/// Writes an image: EXR keeps floats / uint32 as they are (half with bitDepth 16); PNG, TIFF,
/// JPEG and WebP take a float image in [0, 1] (already display-encoded, straight alpha in a
/// fourth channel "A") and quantise to bitDepth (TIFF 32 stores the floats). Atomic; throws
/// std::runtime_error naming the path for an unsupported type or bit depth.
void writeImage(const std::filesystem::path& path, const Image& image, const ImageWriteOptions& options = {});
/// The same, staged in `outputs`: `path` is written when the set commits (OutputSet.hpp).
void writeImage(OutputSet& outputs, const std::filesystem::path& path, const Image& image,
                const ImageWriteOptions& options = {});

/// One EXR holding several images of the same size as named channels, "LAYER.CHANNEL"
/// (e.g. "depth.Z", "id.instance"), each channel in its image's own type (float or uint32).
/// Staged in `outputs`; throws std::runtime_error naming the path on a size mismatch or an
/// OIIO failure.
void writeLayeredExr(OutputSet& outputs, const std::filesystem::path& path,
                     const std::vector<std::pair<std::string, Image>>& layers,
                     const ImageWriteOptions& options = {});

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
