// Render until converged, output naming, statistics JSON and the all-or-nothing write (FrameOutput.hpp).
#include "workspace/FrameOutput.hpp"

#include "io/Image.hpp"
#include "io/OutputSet.hpp"
#include "io/Srgb.hpp"
#include "preset/Settings.hpp"

#include <algorithm>
#include <chrono>
#include <sys/resource.h>

namespace semshade {

std::filesystem::path outputSibling(const std::filesystem::path& base, const std::string& suffix) {
    std::filesystem::path p = base;
    p.replace_filename(base.filename().string() + suffix);
    return p;
}

std::filesystem::path outputBase(const std::filesystem::path& imagePath) {
    std::filesystem::path p = imagePath;
    p.replace_filename(imagePath.stem());
    return p;
}

std::filesystem::path aovOutputPath(const std::filesystem::path& base, const std::string& aov) {
    return outputSibling(base, "." + aov + ".exr");
}

std::filesystem::path layeredAovPath(const std::filesystem::path& image) {
    return outputSibling(outputBase(image), ".aovs.exr");
}

std::vector<FrameFile> framePlanForImage(const std::filesystem::path& image,
                                         const std::vector<std::string>& aovs) {
    // PNG gets the display image; EXR the linear HDR composite.
    const bool exr = image.extension() == ".exr" || image.extension() == ".EXR";
    std::vector<FrameFile> files = {{image, exr ? "composite" : "final"}};
    for (const auto& a : aovs)
        files.push_back({aovOutputPath(outputBase(image), a), a});
    return files;
}

std::vector<FrameFile> framePlanForBase(const std::filesystem::path& base, bool png, bool exr,
                                        const std::vector<std::string>& aovs) {
    std::vector<FrameFile> files;
    if (png) files.push_back({outputSibling(base, ".png"), "final"});
    if (exr) files.push_back({outputSibling(base, ".exr"), "composite"});
    for (const auto& a : aovs)
        files.push_back({aovOutputPath(base, a), a});
    return files;
}

size_t peakHostBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return size_t(usage.ru_maxrss) * 1024;
}

FrameStats renderUntilConverged(Renderer& renderer, const Camera& camera, const FrameSize& size,
                                const std::vector<std::string>& aovs, const ProgressiveOptions& progressive,
                                const std::function<void(const FrameStats&)>& eachFrame) {
    if (progressive.maxFrames <= 1) {
        FrameStats stats = renderer.render(camera, size, aovs);
        if (eachFrame) eachFrame(stats);
        return stats;
    }
    FrameStats stats;
    do {
        stats = renderer.refine(camera, size, aovs, progressive);
        if (eachFrame) eachFrame(stats);
    } while (!stats.progress.converged);
    return stats;
}

nlohmann::ordered_json frameStatsJson(Renderer& renderer, const FrameStats& stats,
                                      const FrameStatsContext& c) {
    nlohmann::ordered_json j;
    j["device"] = c.deviceName;
    j["width"] = c.size.width;
    j["height"] = c.size.height;
    j["scene"] = {{"name", c.scene->name},
                  {"atoms", c.scene->atomCount()},
                  {"instances", c.scene->instances.size()},
                  {"templates", c.scene->templates.size()}};
    j["camera"] = {{"distance", c.camera.distance},
                   {"orthographic", c.camera.orthographic},
                   {"position", {c.camera.position.x, c.camera.position.y, c.camera.position.z}}};
    auto passes = nlohmann::ordered_json::array();
    double total = 0.0;
    for (const auto& p : stats.passes) {
        passes.push_back({{"name", p.pass}, {"launches", p.launches}, {"device_ms", p.deviceMs}});
        total += p.deviceMs;
    }
    j["passes_run"] = passes;
    auto culled = nlohmann::ordered_json::array();
    for (const auto& cu : stats.culled)
        culled.push_back({{"name", cu.pass}, {"reason", cu.reason}});
    j["passes_culled"] = culled;
    // The frame graph's buffers: each resource alone, and what is held after transient
    // resources with disjoint lifetimes shared a buffer (culled passes hold none).
    j["frame_graph_memory"] = {{"declared_bytes", stats.memory.declaredBytes},
                               {"held_bytes", stats.memory.heldBytes},
                               {"buffers", stats.memory.buffers}};
    const auto& lv = renderer.levels();
    j["levels"] = {{"k", lv.levelName(stats.levels.levelK)},
                   {"k_plus_1", lv.levelName(stats.levels.levelK1)},
                   {"t", stats.levels.t},
                   {"thresholds", lv.thresholds()}};
    j["shading"] = toString(renderer.settings().mode);
    j["device_ms_total"] = total;
    j["wall_ms"] = stats.wallMs;
    j["gbuffer"] = {{"visible_instances", stats.gbuffer.visibleInstances},
                    {"visible_atoms", stats.gbuffer.visibleAtoms},
                    {"bin_entries", stats.gbuffer.binEntries},
                    {"device_bytes", stats.gbuffer.deviceBytes},
                    {"lod_enabled", renderer.gbufferPass().lod().enabled},
                    {"instances_per_lod_level", stats.gbuffer.instancesAtLevel},
                    {"host_ms", stats.gbuffer.hostMs}};
    j["peak_host_bytes"] = peakHostBytes();
    return j;
}

io::SampleKind downsampleKind(const std::string& aov) {
    if (aov == "final") return io::SampleKind::SrgbEncoded;
    // Geometry and ids mean nothing between two surfaces: one sample per output pixel.
    for (const char* nearest : {"position", "normal", "depth", "id", "region", "region-next"})
        if (aov == nearest) return io::SampleKind::Nearest;
    return io::SampleKind::Linear;
}

bool needsDisplayLinear(const FrameFile& file, const io::ImageWriteOptions& options, bool transparent) {
    const std::optional<io::ImageFormat> format = io::imageFormatOf(file.path);
    if (!format) return false;
    if (file.aov == "final") return transparent || options.bitDepth > 8;
    return file.aov == "composite" && transparent;
}

io::Image displayFromLinear(const io::Image& linear, const Rgb& background, bool transparent) {
    io::Image img;
    img.width = linear.width;
    img.height = linear.height;
    img.channels =
        transparent ? std::vector<std::string>{"R", "G", "B", "A"} : std::vector<std::string>{"R", "G", "B"};
    const size_t nc = img.channels.size();
    img.floats.resize(img.pixelCount() * nc);
    for (size_t i = 0; i < img.pixelCount(); ++i) {
        const float* p = &linear.floats[i * 4];
        const double alpha = std::clamp(double(p[3]), 0.0, 1.0);
        for (size_t c = 0; c < 3; ++c) {
            double v = p[c];
            // Unmix the background the opaque colour holds: what remains is the surface's.
            if (transparent) v = alpha > 0.0 ? (v - (1.0 - alpha) * background[c]) / alpha : 0.0;
            img.floats[i * nc + c] = float(io::linearToSrgb(std::clamp(v, 0.0, 1.0)));
        }
        if (transparent) img.floats[i * nc + 3] = float(alpha);
    }
    return img;
}

io::Image compositeWithAlpha(const io::Image& composite, const io::Image& linear, const Rgb& background) {
    io::Image img = composite;
    img.channels = {"R", "G", "B", "A"};
    img.floats.assign(composite.pixelCount() * 4, 0.0f);
    for (size_t i = 0; i < img.pixelCount(); ++i) {
        const double alpha = std::clamp(double(linear.floats[i * 4 + 3]), 0.0, 1.0);
        for (size_t c = 0; c < 3; ++c)
            img.floats[i * 4 + c] = float(composite.floats[i * 3 + c] - (1.0 - alpha) * background[c]);
        img.floats[i * 4 + 3] = float(alpha);
    }
    return img;
}

FrameJobResult renderFrameToFiles(Renderer& renderer, const FrameJob& job,
                                  const std::function<void(const FrameStats&)>& eachFrame) {
    const auto start = std::chrono::steady_clock::now();
    FrameJobResult result;
    const int n = std::max(1, job.supersample);
    const Settings& settings = renderer.settings();
    std::vector<std::string> aovs = job.aovs;
    bool linearWanted = false;
    for (const FrameFile& f : job.files)
        linearWanted = linearWanted || needsDisplayLinear(f, job.write, settings.transparent);
    if (linearWanted && std::find(aovs.begin(), aovs.end(), "display-linear") == aovs.end())
        aovs.push_back("display-linear");
    const float previousScale = renderer.pixelScale();
    renderer.setPixelScale(float(n));
    try {
        const FrameSize size = n == 1 ? job.size : FrameSize::of(job.size.width * n, job.size.height * n);
        result.stats = renderUntilConverged(renderer, job.camera, size, aovs, job.progressive, eachFrame);
    } catch (...) {
        renderer.setPixelScale(previousScale);
        throw;
    }
    renderer.setPixelScale(previousScale);
    const auto read = [&](const std::string& aov) {
        return io::downsample(renderer.readAov(aov), n, downsampleKind(aov));
    };
    io::ImageWriteOptions write = job.write;
    write.metadata.emplace_back("semshade:frames", std::to_string(result.stats.progress.frames));
    write.metadata.emplace_back("semshade:supersample", std::to_string(n));
    std::vector<io::Image> images;
    for (const FrameFile& f : job.files) {
        if (needsDisplayLinear(f, job.write, settings.transparent)) {
            const io::Image linear = read("display-linear");
            images.push_back(f.aov == "final"
                                 ? displayFromLinear(linear, settings.backgroundColor, settings.transparent)
                                 : compositeWithAlpha(read("composite"), linear, settings.backgroundColor));
        } else {
            images.push_back(read(f.aov));
        }
    }
    const double jobMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    io::OutputSet staged;
    for (size_t i = 0; i < job.files.size(); ++i) {
        io::writeImage(staged, job.files[i].path, images[i], write);
        result.written.push_back(job.files[i].path);
    }
    if (!job.layersPath.empty()) {
        std::vector<std::pair<std::string, io::Image>> layers;
        for (const std::string& a : job.aovs)
            layers.emplace_back(a, read(a));
        io::writeLayeredExr(staged, job.layersPath, layers, write);
        result.written.push_back(job.layersPath);
    }
    if (!job.statsPath.empty()) {
        nlohmann::ordered_json j = frameStatsJson(renderer, result.stats, job.statsContext);
        // The whole still: every refined frame, the read-back and any downsampling, not the
        // file writes (what --refine and --supersample cost).
        j["job_wall_ms"] = jobMs;
        j["frames"] = result.stats.progress.frames;
        j["supersample"] = n;
        staged.stageText(job.statsPath, j.dump(2) + "\n");
        result.written.push_back(job.statsPath);
    }
    staged.commit();
    return result;
}

} // namespace semshade
