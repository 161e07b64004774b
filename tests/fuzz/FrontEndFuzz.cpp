// The image and command-line fuzz targets (LoaderFuzz.hpp): the clutter command's image input,
// read and measured as `semshade clutter` does, and the CLI's own argument parser.
#include "CommandLine.hpp"
#include "LoaderFuzz.hpp"
#include "metrics/FeatureCongestion.hpp"

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace semshade::fuzz {
namespace fs = std::filesystem;

namespace {

// The extension a user would give a file with these first bytes. OIIO tries the plugin the
// extension names first and every other one after; without an extension it starts with DICOM,
// whose dictionary loading made each run ~10x slower than the decoding itself.
std::string extensionFor(const uint8_t* data, size_t size) {
    const auto starts = [&](const char* magic, size_t n) {
        return size >= n && std::memcmp(data, magic, n) == 0;
    };
    if (starts("\x89PNG", 4)) return ".png";
    if (starts("\xff\xd8", 2)) return ".jpg";
    if (starts("\x76\x2f\x31\x01", 4)) return ".exr";
    if (starts("II*", 3) || starts("MM\0*", 4)) return ".tif";
    if (starts("BM", 2)) return ".bmp";
    if (starts("GIF8", 4)) return ".gif";
    if (starts("#?", 2)) return ".hdr";
    if (size >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '7') return ".ppm";
    return ".tga"; // no magic number: the last guess of OIIO's own search too
}

// The decoders read files, so the bytes become one, in a folder per process (replays and
// fuzzers may run side by side), removed when the process ends normally.
struct ScratchFolder {
    fs::path path = fs::temp_directory_path() / ("semshade-fuzz-" + std::to_string(::getpid()));
    ScratchFolder() { fs::create_directories(path); }
    ~ScratchFolder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

fs::path imageScratchFile(const uint8_t* data, size_t size) {
    static const ScratchFolder folder;
    return folder.path / (labelOf(Target::Image) + extensionFor(data, size));
}

// The oracle for "the decoder complained but the reader said yes": decode the file again with
// OIIO directly and ask whether it reported an error. (libpng may print on stderr here; the
// reader under test keeps stderr quiet itself.)
std::string decoderComplaint(const fs::path& path) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path.string(), &config);
    if (!in) return "open failed: " + OIIO::geterror();
    const OIIO::ImageSpec& spec = in->spec();
    // In the file's own formats (TypeUnknown): no conversion, so no 64 MB buffer (io/Image.cpp).
    std::vector<unsigned char> pixels(size_t(spec.image_bytes(true)));
    const bool ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeUnknown, pixels.data());
    if (!ok || in->has_error()) return in->geterror();
    if (!in->close()) return in->geterror();
    return "";
}

void requireFinite(const char* what, double value) {
    if (!std::isfinite(value))
        throw std::logic_error(std::string("fuzz: clutter accepted the image but its ") + what + " is " +
                               std::to_string(value));
}

} // namespace

std::optional<std::string> loadImage(const uint8_t* data, size_t size) {
    const fs::path path = imageScratchFile(data, size);
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
        if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());
    }
    io::Image image;
    try {
        image = metrics::readClutterImage(path, kFuzzImagePixels);
    } catch (const std::invalid_argument& e) {
        return std::string(e.what());
    }
    if (const std::string complaint = decoderComplaint(path); !complaint.empty())
        throw std::logic_error("fuzz: the image reader returned success although the decoder reported: " +
                               complaint);
    const metrics::FeatureCongestion fc =
        metrics::featureCongestion(image.width, image.height, image.channelCount(), image.floats.data());
    requireFinite("score", fc.clutter);
    requireFinite("colour mean", fc.colorMean);
    requireFinite("contrast mean", fc.contrastMean);
    requireFinite("orientation mean", fc.orientationMean);
    if (fc.map.size() != image.pixelCount())
        throw std::logic_error("fuzz: the clutter map has the wrong size");
    for (size_t i = 0; i < fc.map.size(); ++i)
        if (!std::isfinite(fc.map[i]))
            throw std::logic_error("fuzz: clutter map pixel " + std::to_string(i) + " is " +
                                   std::to_string(fc.map[i]));
    return std::nullopt;
}

std::optional<std::string> parseArguments(const uint8_t* data, size_t size) {
    // argv as a shell would pass it: words split at NUL (what argv cannot hold) and newline.
    std::vector<std::string> words = {"semshade"};
    std::string word;
    for (size_t i = 0; i < size; ++i) {
        const char c = char(data[i]);
        if (c == '\0' || c == '\n') {
            words.push_back(word);
            word.clear();
        } else {
            word += c;
        }
    }
    if (size > 0) words.push_back(word);
    std::vector<char*> argv;
    for (std::string& w : words)
        argv.push_back(w.data());
    argv.push_back(nullptr);
    const auto cl = cli::makeCommandLine();
    try {
        cl->app.parse(int(words.size()), argv.data());
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return std::nullopt; // --help, --version
        return cli::usageErrorLine(cl->app, e);
    }
    return std::nullopt;
}

} // namespace semshade::fuzz
