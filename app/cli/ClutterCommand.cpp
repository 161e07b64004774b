// semshade clutter: Feature Congestion visual clutter (Rosenholtz et al. 2007) of images, on the
// host (see core/metrics/FeatureCongestion.hpp for the conventions and deviations).
//
// `clutter --json` prints one array with an object per image, keys in this order:
//   image, width, height, clutter, color, contrast, orientation, seconds
// where color / contrast / orientation are the means of the collapsed component maps (before
// the weights 1/0.2088, 1/0.0660, 1/0.0269) and seconds is the measurement time.
// `--map FILE` writes the clutter map (.exr: values; .png: map / max). With several images the
// image's file stem is appended to FILE's stem (map.png → map_<stem>.png). Maps are written all
// or none: staged while the images are measured, committed after the last (io/OutputSet.hpp).
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "io/AtomicFile.hpp"
#include "io/Image.hpp"
#include "io/OutputSet.hpp"
#include "metrics/FeatureCongestion.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <malloc.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace semshade::cli {
namespace {

struct ClutterOptions {
    std::vector<std::string> images;
    bool json = false;
    std::string map;
};

std::filesystem::path mapPathFor(const std::filesystem::path& map, const std::filesystem::path& image,
                                 bool several) {
    if (!several) return map;
    return map.parent_path() / (map.stem().string() + "_" + image.stem().string() + map.extension().string());
}

int runClutter(const ClutterOptions& o) {
    // The measurement allocates and frees many image-sized planes; keeping freed memory in the
    // heap (instead of glibc returning each mmap'ed block) halves its time (page faults).
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    const bool several = o.images.size() > 1;
    if (!o.map.empty()) {
        if (!io::isSupportedImagePath(o.map))
            throw std::runtime_error(o.map + ": --map must end in .png or .exr");
        // Two images of one file name (a/x.png, b/x.png) would write one map; a map onto an
        // input would replace the image being measured.
        std::vector<io::NamedOutput> maps, inputs;
        for (const std::string& path : o.images) {
            maps.push_back({"--map of " + path, mapPathFor(o.map, path, several)});
            inputs.push_back({"input image", path});
        }
        refuseCollidingOutputs(maps, inputs);
        for (const io::NamedOutput& m : maps)
            io::checkWritableTarget(m.path);
    }
    io::OutputSet staged;
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const std::string& path : o.images) {
        const io::Image img = metrics::readClutterImage(path);
        const auto t0 = std::chrono::steady_clock::now();
        const metrics::FeatureCongestion fc =
            metrics::featureCongestion(img.width, img.height, img.channelCount(), img.floats.data());
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!o.map.empty()) metrics::writeClutterMap(staged, mapPathFor(o.map, path, several), fc);
        if (o.json) {
            nlohmann::ordered_json j;
            j["image"] = path;
            j["width"] = fc.width;
            j["height"] = fc.height;
            j["clutter"] = fc.clutter;
            j["color"] = fc.colorMean;
            j["contrast"] = fc.contrastMean;
            j["orientation"] = fc.orientationMean;
            j["seconds"] = seconds;
            all.push_back(j);
        } else {
            std::printf("%s  clutter %.6f  (colour %.5f, contrast %.5f, orientation %.5f; %dx%d, %.2f s)\n",
                        path.c_str(), fc.clutter, fc.colorMean, fc.contrastMean, fc.orientationMean, fc.width,
                        fc.height, seconds);
        }
    }
    staged.commit();
    if (o.json) std::printf("%s\n", all.dump(2).c_str());
    return 0;
}

} // namespace

Action addClutterCommand(CLI::App& app) {
    auto o = std::make_shared<ClutterOptions>();
    CLI::App* cmd =
        app.add_subcommand("clutter", "Feature Congestion visual clutter of images (Rosenholtz et al. 2007)");
    cmd->add_option("images", o->images, "Images (RGB, display-encoded; PNG, EXR, anything OIIO reads)")
        ->required();
    cmd->add_flag("--json", o->json, "Print one JSON array instead of text lines");
    cmd->add_option("--map", o->map,
                    "Write the clutter map (.png: map/max, .exr: values); several images: FILE_<stem>");
    return [o] { return runClutter(*o); };
}

} // namespace semshade::cli
