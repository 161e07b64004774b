// Render until converged, output naming, statistics JSON and the all-or-nothing write (FrameOutput.hpp).
#include "workspace/FrameOutput.hpp"

#include "io/Image.hpp"
#include "io/OutputSet.hpp"
#include "preset/Settings.hpp"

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

FrameJobResult renderFrameToFiles(Renderer& renderer, const FrameJob& job,
                                  const std::function<void(const FrameStats&)>& eachFrame) {
    FrameJobResult result;
    result.stats = renderUntilConverged(renderer, job.camera, job.size, job.aovs, job.progressive, eachFrame);
    io::OutputSet staged;
    for (const FrameFile& f : job.files) {
        io::writeImage(staged, f.path, renderer.readAov(f.aov));
        result.written.push_back(f.path);
    }
    if (!job.statsPath.empty()) {
        staged.stageText(job.statsPath,
                         frameStatsJson(renderer, result.stats, job.statsContext).dump(2) + "\n");
        result.written.push_back(job.statsPath);
    }
    staged.commit();
    return result;
}

} // namespace semshade
